// dogm_node's command line: reads the options, builds the node (rdogm::node::DogmNode), spins it
// until SIGINT / SIGTERM. Bad arguments or a refused parameter: one line on stderr, exit 2.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "dogm_node.hpp"
#include "rdogm/dds/participant.hpp"
#include "rdogm/dds/shutdown.hpp"

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif

int main(int argc, char** argv) {
  CLI::App app{"dogm_node: radar-centric dynamic occupancy grid map over Fast DDS"};
  rdogm::node::DogmNodeOptions o;
  o.config = std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml";
  o.objects_config = std::string(RDOGM_CONFIG_DIR) + "/objects.yaml";
  app.add_option("--config", o.config, "DOGM parameters (YAML)");
  app.add_option("--objects-config", o.objects_config, "object extraction parameters (YAML)");
  app.add_option("--mode", o.mode, "override the config's mode")
      ->check(CLI::IsMember({"radar_centric", "hsbof_rs"}));
  app.add_option("--threads", o.threads,
                 "override the config's compute.threads: 2 runs the prediction beside the ISM "
                 "(same results)")
      ->check(CLI::Range(1, 2));
  app.add_option("--domain", o.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  app.add_option("--profiles", o.profiles, "Fast DDS XML profiles file");
  app.add_option("--secure", o.secure_dir, rdogm::dds::kSecureOptionHelp);
  app.add_option("--grid-rate", o.grid_rate_hz,
                 "override the config's output.grid_rate_hz: rt/dogm/grid at most this often in "
                 "scan time (0: after every update)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--objects", o.objects,
                 "override the config's output.objects: objects and markers with each published "
                 "grid or after every scan")
      ->check(CLI::IsMember({"with_grid", "every_scan"}));
  app.add_option("--occupancy-rate", o.occupancy_rate_hz,
                 "override the config's output.occupancy_rate_hz: rt/dogm/occupancy at most this "
                 "often, from published grids (0: with every grid)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_flag("--no-occupancy", o.no_occupancy,
               "do not compute or publish rt/dogm/occupancy (measuring the view's cost)");
  app.add_option("--timing-csv", o.timing_csv,
                 "write the stage times of every processed scan to this CSV file");
  app.add_option("--log-period", o.log_period_s, "seconds between status lines")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--seed", o.seed, "random seed of the particle filter");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dogm_node: %s\n", e.what());
    return 2;
  }
  rdogm::dds::installShutdownHandlers();
  try {
    rdogm::node::DogmNode node(o);
    node.spin();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dogm_node: %s\n", e.what());
    return 2;
  }
}
