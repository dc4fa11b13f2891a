// dogm_recorder: subscribes rt/dogm/grid and rt/dogm/objects (lossless), scores them against the
// sequence's ground truth with the same code as dogm_eval, and writes objects.csv, metrics.json,
// report.md and PNG frames. Prints "ready" once both readers matched dogm_node; stops when the
// objects of the sequence's last scan arrived, or on SIGINT/SIGTERM (after draining).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/recorder/recorder_core.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/DynamicObjectArrayPubSubTypes.h"

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif

namespace {
int fail(const std::string& message) {
  std::fprintf(stderr, "dogm_recorder: %s\n", message.c_str());
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dogm_recorder: scores the grids and objects of dogm_node against ground truth"};
  rdogm::recorder::RecorderOptions opt;
  opt.reader_config = std::string(RDOGM_CONFIG_DIR) + "/sim/radarscenes_reader.yaml";
  std::optional<int> domain;
  std::string profiles, secure_dir;
  double match_timeout_s = 60.0;
  app.add_option("--dataset", opt.dataset_dir, "RadarScenes-layout dataset folder")->required();
  app.add_option("--sequence", opt.sequence, "sequence name")->required();
  app.add_option("--out", opt.out_dir, "output folder")->required();
  app.add_option("--mode", opt.mode, "mode label of the run")
      ->check(CLI::IsMember({"radar_centric", "hsbof_rs"}));
  app.add_option("--gt-window", opt.gt_window_s, "ground-truth window in seconds")
      ->check(CLI::Range(0.01, 60.0));
  app.add_flag("--render", opt.render, "write frames/*.png");
  app.add_option("--render-every", opt.render_every, "one PNG every N frames")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--render-crop", opt.render_options.crop_half_size_m,
                 "half size in metres of the rendered square around the ego (0: whole grid)")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--reader-config", opt.reader_config, "dataset reader options (YAML)");
  app.add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles file");
  app.add_option("--secure", secure_dir, rdogm::dds::kSecureOptionHelp);
  app.add_option("--match-timeout", match_timeout_s, "seconds to wait for dogm_node")
      ->check(CLI::Range(0.0, 3600.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }

  std::optional<rdogm::recorder::RecorderCore> core;
  try {
    core.emplace(opt);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  rdogm::dds::installShutdownHandlers();
  try {
    namespace topics = rdogm::dds::topics;
    rdogm::dds::ParticipantOptions popts;
    popts.domain_id = rdogm::dds::resolveDomainId(domain);
    popts.name = "dogm_recorder";
    popts.profiles_file = profiles;
    popts.security_dir = secure_dir;
    rdogm::dds::Participant participant(popts);
    rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> grids(participant, topics::kGrid,
                                                                     topics::gridReaderAllQos());
    rdogm::dds::Reader<rdogm_msgs::msg::DynamicObjectArrayPubSubType> objects(
        participant, topics::kObjects, topics::objectsLosslessQos());
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(match_timeout_s));
    if (!grids.waitForMatch(1, timeout) || !objects.waitForMatch(1, timeout)) {
      return fail("dogm_node not found on rt/dogm/grid and rt/dogm/objects within " +
                  std::to_string(match_timeout_s) + " s");
    }
    std::fprintf(stderr, "dogm_recorder: ready (%zu scans expected)\n", core->framesExpected());

    rdogm_msgs::msg::DynamicGrid grid_msg;
    rdogm_msgs::msg::DynamicObjectArray objects_msg;
    rdogm::GridSnapshot grid;
    std::vector<rdogm::ObjectState> objs;
    std::int64_t objects_t = 0;
    std::uint64_t refused = 0;
    auto next_log = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    // dogm_node writes the grid of a timestamp before its objects; the core keeps a few grids
    // until their objects arrive, so grids are taken first, then objects.
    auto drain = [&]() {
      bool any = false;
      while (grids.take(grid_msg)) {
        any = true;
        const std::string why = rdogm::convert::fromMsg(grid_msg, grid);
        if (why.empty()) {
          core->addGrid(grid);
        } else if (++refused == 1) {
          std::fprintf(stderr, "dogm_recorder: grid refused: %s\n", why.c_str());
        }
      }
      while (objects.take(objects_msg)) {
        any = true;
        const std::string why = rdogm::convert::fromMsg(objects_msg, objs, objects_t);
        if (why.empty()) {
          core->addObjects(objects_t, objs);
        } else if (++refused == 1) {
          std::fprintf(stderr, "dogm_recorder: objects refused: %s\n", why.c_str());
        }
      }
      return any;
    };
    while (!rdogm::dds::shutdownRequested() && !core->complete()) {
      if (!drain()) {
        grids.get()->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000));
      }
      if (std::chrono::steady_clock::now() >= next_log) {
        std::fprintf(stderr, "dogm_recorder: frames %zu/%zu\n", core->framesSeen(),
                     core->framesExpected());
        next_log += std::chrono::seconds(1);
      }
    }
    drain();
    core->finish();
    std::fprintf(stderr, "dogm_recorder: wrote %s (%zu of %zu frames)\n", opt.out_dir.c_str(),
                 core->framesSeen(), core->framesExpected());
    return 0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
