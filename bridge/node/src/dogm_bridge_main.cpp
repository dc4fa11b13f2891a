// dogm_bridge: the sensor bridge. Publishes one rdogm_msgs/RadarScan per radar scan of a
// RadarScenes-layout sequence (real or simulated) or of a nuScenes scene on rt/radar/scan, paced in
// real time × --rate (0: as fast as the subscribers keep up, lossless), with the ego pose and
// velocities filled. Exits 0 at the end of the sequence once every sample is acknowledged.
// --ros2-input: instead, converts ROS 2 radar topics (rt/radar/points sensor_msgs/PointCloud2,
// rt/radar/returns radar_msgs/RadarScan) with rt/odom (nav_msgs/Odometry) into the same
// rt/radar/scan stream until SIGINT/SIGTERM (ros2_input_node.cpp; docs/ros2.md).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "rdogm/bridge/ros2_input_node.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dataset/nuscenes.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/lossless_write.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/format_error.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "dogm_bridge: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dogm_bridge: publishes rdogm_msgs/RadarScan on rt/radar/scan, from a "
      "RadarScenes-layout sequence (--dataset, --sequence), a nuScenes scene (--dataset, "
      "--scene) or from ROS 2 radar topics and odometry (--ros2-input, docs/ros2.md)"};
  std::string dataset_dir, sequence, scene_name, profiles, secure_dir;
  std::string config = std::string(RDOGM_CONFIG_DIR) + "/sim/radarscenes_reader.yaml";
  std::string nuscenes_config = std::string(RDOGM_CONFIG_DIR) + "/nuscenes_reader.yaml";
  double rate = 1.0;
  std::optional<int> domain;
  int wait_readers = 1;
  double match_timeout_s = 30.0;
  double progress_period_s = 1.0;
  rdogm::bridge::Ros2InputOptions ros2;
  ros2.sensors_file = std::string(RDOGM_CONFIG_DIR) + "/sensors.yaml";
  bool ros2_input = false;
  auto* dataset_opt = app.add_option("--dataset", dataset_dir,
                                     "RadarScenes-layout dataset folder, or a nuScenes root");
  auto* sequence_opt = app.add_option("--sequence", sequence, "sequence name, e.g. sequence_1");
  auto* scene_opt =
      app.add_option("--scene", scene_name, "nuScenes scene name (with a nuScenes root)");
  scene_opt->excludes(sequence_opt);
  auto* ros2_flag = app.add_flag("--ros2-input", ros2_input,
                                 "convert ROS 2 radar topics (rt/radar/points, rt/radar/returns) "
                                 "and rt/odom instead of replaying a dataset");
  ros2_flag->excludes(dataset_opt)->excludes(sequence_opt)->excludes(scene_opt);
  app.add_option("--sensors", ros2.sensors_file,
                 "--ros2-input: mountings by frame_id and timing bounds (YAML)");
  app.add_option("--inputs", ros2.inputs, "--ros2-input: radar topics to subscribe")
      ->check(CLI::IsMember({"points", "returns", "both"}));
  app.add_option("--range-rate", ros2.range_rate_override,
                 "--ros2-input: override the config: the drivers' range rate is raw or "
                 "already ego-compensated")
      ->check(CLI::IsMember({"raw", "compensated"}));
  app.add_option("--duration", ros2.duration_s,
                 "--ros2-input: stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--rate", rate,
                 "replay speed: 1 = real time, 2 = twice as fast, 0 = as fast as "
                 "the subscribers keep up (nothing dropped)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--config", config, "RadarScenes-layout reader options (YAML)");
  app.add_option("--nuscenes-config", nuscenes_config, "nuScenes reader options (YAML)");
  app.add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles file");
  app.add_option("--secure", secure_dir, rdogm::dds::kSecureOptionHelp);
  app.add_option("--wait-readers", wait_readers, "subscribers to wait for before the first scan")
      ->check(CLI::Range(0, 100));
  app.add_option("--match-timeout", match_timeout_s, "seconds to wait for them")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--progress-period", progress_period_s, "seconds between progress lines")
      ->check(CLI::Range(0.1, 3600.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }
  if (ros2_input) {
    ros2.domain = domain;
    ros2.profiles_file = profiles;
    ros2.security_dir = secure_dir;
    ros2.log_period_s = progress_period_s;
    ros2.wait_readers = wait_readers;
    ros2.match_timeout_s = match_timeout_s;
    return rdogm::bridge::runRos2Input(ros2);
  }
  // The scans to replay: a RadarScenes-layout sequence or a nuScenes scene, read the same way.
  std::optional<rdogm::radarscenes::SequenceReader> reader;
  std::optional<rdogm::dataset::NuScenesScene> scene;
  try {
    if (!scene_name.empty()) {
      if (dataset_dir.empty()) return fail("--scene needs --dataset NUSCENES_ROOT");
      if (rdogm::dataset::nuScenesVersionDir(dataset_dir).empty()) {
        return fail("--scene: " + dataset_dir + " is not a nuScenes root (no v1.0-*/scene.json)");
      }
      scene.emplace(rdogm::dataset::NuScenesScene::open(
          dataset_dir, scene_name, rdogm::dataset::NuScenesOptions::fromYaml(nuscenes_config)));
      sequence = scene_name;
    } else {
      if (dataset_dir.empty() || sequence.empty()) {
        return fail(
            "--dataset and --sequence (or --scene for a nuScenes root) are required, or "
            "--ros2-input");
      }
      const auto options = rdogm::radarscenes::ReaderOptions::fromYaml(config);
      const auto dataset = rdogm::radarscenes::Dataset::open(dataset_dir, options);
      reader.emplace(rdogm::radarscenes::SequenceReader::open(dataset, sequence));
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  const std::function<bool(rdogm::radarscenes::ScanRecord&)> next_scan =
      [&](rdogm::radarscenes::ScanRecord& r) { return scene ? scene->next(r) : reader->next(r); };
  const std::size_t total =
      scene ? scene->scanTimestamps().size() : reader->scanTimestamps().size();
  const auto summary = [&] { return scene ? scene->stats().summary() : reader->stats().summary(); };

  rdogm::dds::installShutdownHandlers();
  try {
    rdogm::dds::ParticipantOptions popts;
    popts.domain_id = rdogm::dds::resolveDomainId(domain);
    popts.name = "dogm_bridge";
    popts.profiles_file = profiles;
    popts.security_dir = secure_dir;
    using ScanWriter = rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType>;
    std::unique_ptr<rdogm::dds::Participant> participant;
    std::unique_ptr<ScanWriter> writer_ptr;
    const auto match_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(match_timeout_s));
    // With --secure a participant whose authentication handshake with a subscriber did not
    // complete (Fast DDS 2.9 gives a handshake up after its last resend, and a loaded machine can
    // miss them all) never matches it: one new participant, with a new handshake, is tried.
    const int attempts = secure_dir.empty() ? 1 : 2;
    for (int attempt = 1; attempt <= attempts; ++attempt) {
      writer_ptr.reset();
      participant = std::make_unique<rdogm::dds::Participant>(popts);
      writer_ptr = std::make_unique<ScanWriter>(*participant, rdogm::dds::topics::kRadarScan,
                                                rdogm::dds::topics::radarScanLosslessQos());
      if (wait_readers <= 0 || writer_ptr->waitForMatch(wait_readers, match_timeout)) break;
      if (attempt == attempts) {
        return fail("no subscriber on " + std::string(rdogm::dds::topics::kRadarScan) + " within " +
                    std::to_string(match_timeout_s) + " s (domain " +
                    std::to_string(popts.domain_id) + ")");
      }
      if (rdogm::dds::shutdownRequested()) return 130;
      std::fprintf(stderr,
                   "dogm_bridge: no subscriber on %s within %g s with --secure; a new "
                   "participant (new authentication handshake), waiting %g s more\n",
                   rdogm::dds::topics::kRadarScan, match_timeout_s, match_timeout_s);
    }
    ScanWriter& writer = *writer_ptr;

    std::fprintf(stderr, "dogm_bridge: %s: %zu scans, rate %g, domain %d\n", sequence.c_str(),
                 total, rate, popts.domain_id);
    rdogm::radarscenes::ScanRecord record;
    rdogm_msgs::msg::RadarScan msg;
    const auto wall_start = std::chrono::steady_clock::now();
    auto next_progress = wall_start;
    std::int64_t first_us = 0;
    std::size_t sent = 0;
    bool first = true;
    rdogm::dds::LosslessWriteState scan_writes(rdogm::dds::LosslessPolicy{"dogm_bridge"});
    while (!rdogm::dds::shutdownRequested() && next_scan(record)) {
      if (first) {
        first_us = record.scan.timestamp_us;
        first = false;
      }
      if (rate > 0.0) {
        const double offset_s =
            static_cast<double>(record.scan.timestamp_us - first_us) * 1e-6 / rate;
        const auto due =
            wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(offset_s));
        const auto now = std::chrono::steady_clock::now();
        if (due > now && rdogm::dds::waitForShutdown(due - now)) break;
      }
      rdogm::convert::toMsg(record.scan, msg);
      // A bounded KEEP_ALL writer blocks while the subscribers are behind: retried until they
      // catch up (or we are asked to stop), so no scan is ever dropped; a write blocked for more
      // than 5 s is reported every 5 s (rdogm/dds/lossless_write.hpp).
      const rdogm::dds::WriteOutcome w =
          scan_writes.write(writer, msg, "scan " + std::to_string(sent));
      if (w == rdogm::dds::WriteOutcome::kNoReaders) {
        return fail("subscriber lost while publishing scan " + std::to_string(sent));
      }
      if (w == rdogm::dds::WriteOutcome::kGivenUp) break;
      ++sent;
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_progress) {
        const double elapsed = std::chrono::duration<double>(now - wall_start).count();
        std::fprintf(stderr, "dogm_bridge: scans %zu/%zu (%.1f %%), %.1f scans/s\n", sent, total,
                     total ? 100.0 * static_cast<double>(sent) / static_cast<double>(total) : 100.0,
                     elapsed > 0 ? static_cast<double>(sent) / elapsed : 0.0);
        next_progress = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(progress_period_s));
      }
    }
    if (!writer.waitForAcknowledgments(std::chrono::seconds(30))) {
      return fail("not every scan was acknowledged within 30 s");
    }
    std::fprintf(stderr, "dogm_bridge: done: %zu scans published; reader %s\n", sent,
                 summary().c_str());
    return rdogm::dds::shutdownRequested() && sent < total ? 130 : 0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
