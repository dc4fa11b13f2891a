// dogm_sim: writes a simulated radar scenario as a RadarScenes-layout dataset plus exact ground
// truth. Output is written into a temporary sibling directory and renamed into place, so a failed
// run leaves nothing half-written.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "rdogm/sim/sim_config.hpp"
#include "rdogm/sim/simulator.hpp"

namespace fs = std::filesystem;

namespace {

int fail(const std::string& msg) {
  std::cerr << "dogm_sim: " << msg << std::endl;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dogm_sim: simulate a radar scenario (config/sim/<NAME>.yaml) and write it as a "
      "RadarScenes-layout dataset (sensors.json, sequences.json, "
      "sequence_1/{radar_data.h5,scenes.json,objects_gt.csv})."};
  std::string scenario_name, out_dir, sensor_set, config_file, sensors_config_file;
  std::string radar_model = rdogm::sim::kOutlineModel;
  std::uint64_t seed = 1;
  double duration_s = 0.0;
  app.add_option("--scenario", scenario_name,
                 "a scenario of config/sim/<NAME>.yaml (crossing_vehicle, crossing_pedestrian, "
                 "urban, slow_pedestrian, ...)")
      ->required();
  app.add_option("--out", out_dir, "dataset directory to write (replaced if it exists)")
      ->required();
  app.add_option("--seed", seed, "random seed (same seed: byte-identical output)");
  app.add_option("--duration", duration_s, "simulated seconds (default: the scenario's)");
  app.add_option("--sensors", sensor_set,
                 "sensor set of the sensors config: paper | radarscenes | ars408 | "
                 "ars408_keyframes (default: the "
                 "scenario's)");
  app.add_option("--radar-model", radar_model,
                 "radar measurement model: outline (default) | scattering (section "
                 "scattering_model of the sensors config; docs/simulator.md)");
  app.add_option("--config", config_file, "scenario YAML (default: config/sim/<scenario>.yaml)");
  app.add_option("--sensors-config", sensors_config_file,
                 "sensor sets / radar model YAML (default: config/sim/sensors.yaml)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    return fail(msg + " (see --help)");
  }
  if (duration_s < 0.0) return fail("--duration must be > 0");
  const std::vector<std::string> models = rdogm::sim::radarModelNames();
  if (std::find(models.begin(), models.end(), radar_model) == models.end()) {
    std::string list;
    for (const std::string& k : models) list += (list.empty() ? "" : ", ") + k;
    return fail("--radar-model: unknown model '" + radar_model + "' (" + list + ")");
  }

  const auto t0 = std::chrono::steady_clock::now();
  const std::string config_dir = rdogm::sim::defaultConfigDir();
  if (config_file.empty()) {
    const std::vector<std::string> known = rdogm::sim::shippedScenarios(config_dir);
    if (std::find(known.begin(), known.end(), scenario_name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      return fail("unknown scenario '" + scenario_name + "' (" + list + ", or --config FILE)");
    }
    config_file = config_dir + "/sim/" + scenario_name + ".yaml";
  }
  if (sensors_config_file.empty()) sensors_config_file = config_dir + "/sim/sensors.yaml";
  rdogm::sim::SensorsConfig sensors;
  try {
    sensors = rdogm::sim::loadSensorsConfig(sensors_config_file);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    return fail(msg);
  }
  if (!sensor_set.empty() && sensors.sensor_sets.count(sensor_set) == 0) {
    std::string list;
    for (const auto& [name, set] : sensors.sensor_sets) list += (list.empty() ? "" : ", ") + name;
    return fail("--sensors: no sensor set '" + sensor_set + "' in " + sensors_config_file + " (" +
                list + ")");
  }
  if (radar_model == rdogm::sim::kScatteringModel && !sensors.has_scattering) {
    return fail("--radar-model scattering: no scattering_model section in " + sensors_config_file);
  }

  const fs::path out = fs::absolute(fs::path(out_dir)).lexically_normal();
  const fs::path parent = out.parent_path();
  const std::string name = out.filename().string();
  std::error_code ec;
  if (name.empty() || name == "." || name == "..") return fail("bad --out '" + out_dir + "'");
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    return fail("--out " + out.string() + " exists and is not a directory");
  }
  // Only a previous dataset (or an empty directory) is replaced, never an unrelated directory.
  if (fs::is_directory(out, ec) && !fs::is_empty(out, ec) &&
      !fs::exists(out / "sensors.json", ec)) {
    return fail("--out " + out.string() +
                " exists, is not empty and holds no sensors.json; refusing to replace it");
  }
  fs::create_directories(parent, ec);
  if (ec) return fail("cannot create " + parent.string() + ": " + ec.message());
  const fs::path tmp = parent / ("." + name + ".tmp-" + std::to_string(::getpid()));
  const fs::path old = parent / ("." + name + ".old-" + std::to_string(::getpid()));

  rdogm::sim::SimSummary summary;
  std::string set_used;
  try {
    const auto scenario = rdogm::sim::loadScenarioConfig(config_file);
    if (scenario.name != scenario_name) {
      throw std::runtime_error(config_file + ": scenario is '" + scenario.name + "', not '" +
                               scenario_name + "'");
    }
    set_used = sensor_set.empty() ? scenario.sensor_set : sensor_set;
    fs::remove_all(tmp, ec);
    fs::create_directory(tmp, ec);
    if (ec) throw std::runtime_error("cannot create " + tmp.string() + ": " + ec.message());
    rdogm::sim::SimOptions opt;
    opt.sensor_set = sensor_set;
    opt.seed = seed;
    opt.duration_s = duration_s;
    opt.radar_model = radar_model;
    summary = rdogm::sim::simulateDataset(scenario, sensors, opt, tmp.string());
    if (fs::exists(out)) fs::rename(out, old);
    fs::rename(tmp, out);
    fs::remove_all(old, ec);
  } catch (const std::exception& e) {
    fs::remove_all(tmp, ec);
    if (!fs::exists(out, ec) && fs::exists(old, ec)) fs::rename(old, out, ec);
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    return fail(msg);
  }
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "dogm_sim: %s, sensors %s, seed %llu: %.1f s, %zu scans, %zu detections, %zu moving + %zu "
      "static objects, %zu ground-truth rows -> %s (%.2f s)\n",
      scenario_name.c_str(), set_used.c_str(), static_cast<unsigned long long>(seed),
      summary.duration_s, summary.scans, summary.detections, summary.moving_objects,
      summary.static_objects, summary.gt_rows, out.string().c_str(), run_s);
  if (radar_model != rdogm::sim::kOutlineModel) {
    std::printf("dogm_sim: radar model %s\n", radar_model.c_str());
  }
  std::printf("dogm_sim: detections per label_id:");
  for (const auto& [label, n] : summary.detections_per_label) std::printf(" %d:%zu", label, n);
  std::printf("; scans per sensor:");
  for (const auto& [id, n] : summary.scans_per_sensor) std::printf(" %d:%zu", id, n);
  std::printf("\n");
  return 0;
}
