// Regression floors of the scenario matrix (CTest label `eval`): every shipped dogm_sim scenario
// with the paper's sensors, and the car scenes with the ARS 408 set at nuScenes' 2 Hz key frames
// (ars408_keyframes), on two validation seeds, simulated and scored by dogm_eval with the
// shipped configs (Table I, class-agnostic, 2 m gate), two runs at a time. A scenario's recall and
// precision must stay at or above a floor a little below what the shipped filter gives on these
// seeds (docs/evaluation.md, "The scenario matrix"), so that a change that loses a scene shows in
// CI. The baseline HSBOF-RS must stay the published method's behaviour on the crossing car: recall
// in a band around the paper's 61 %, precision below the radar-centric filter's.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kBin = RDOGM_BIN_DIR;
const char* const kSeeds[] = {"21", "22"};

struct Floor {
  const char* scenario;
  const char* mode;
  double min_recall, min_precision;
  double max_recall = 1.0;
  const char* sensors = "paper";  ///< dogm_sim --sensors
};

// Floors: about 0.1 below the lower of the two seeds' values (docs/evaluation.md), rounded down.
// The slow pedestrian and the pedestrian stepping out are not listed: the shipped filter finds
// neither (Radar-Dynablox's neighbour rule, docs/algorithm.md choice 9), so a floor would be 0.
const Floor kFloors[] = {
    // scenario, mode, recall >=, precision >= [, recall <=]   (seeds 21 / 22: recall, precision)
    {"bus_crossing", "radar_centric", 0.70, 0.65},         // 0.89 / 0.80, 0.91 / 0.79
    {"crossing_pedestrian", "radar_centric", 0.65, 0.90},  // 0.79 / 0.85, 1.00 / 1.00
    {"crossing_vehicle", "radar_centric", 0.80, 0.75},     // 0.94 / 0.95, 0.96 / 0.88
    {"cyclist_diagonal", "radar_centric", 0.75, 0.80},     // 0.96 / 0.88, 0.94 / 0.95
    {"drive_by", "radar_centric", 0.55, 0.20},             // 0.72 / 0.65, 0.31 / 0.37
    {"ego_turning", "radar_centric", 0.50, 0.45},          // 0.60 / 0.63, 0.59 / 0.57
    {"stop_and_go", "radar_centric", 0.70, 0.85},          // 0.85 / 0.81, 0.98 / 0.97
    // The ARS 408 set at nuScenes' 2 Hz key frames (docs/algorithm.md 7 and docs/objects.md 6, slow
    // radars; without those two rules the crossing car gives 0.24 / 0.59, the cyclist nothing)
    {"bus_crossing", "radar_centric", 0.40, 0.30, 1.0,
     "ars408_keyframes"},  // 0.55 / 0.56, 0.51 / 0.40
    {"crossing_vehicle", "radar_centric", 0.55, 0.55, 1.0,
     "ars408_keyframes"},  // 0.65 / 0.68, 0.73 / 0.72
    {"cyclist_diagonal", "radar_centric", 0.25, 0.80, 1.0,
     "ars408_keyframes"},  // 0.39 / 1.00, 0.65 / 0.90
    {"stop_and_go", "radar_centric", 0.25, 0.70, 1.0,
     "ars408_keyframes"},  // 0.37 / 0.83, 0.42 / 0.90
    // HSBOF-RS (docs/algorithm.md, section HSBOF-RS): the paper's 61 % / 12 % and 3.2 % / 1 %
    {"crossing_vehicle", "hsbof_rs", 0.25, 0.10, 0.80},     // HSBOF
    {"crossing_pedestrian", "hsbof_rs", 0.05, 0.03, 0.30},  // HSBOF
};

struct Outcome {
  std::string scenario, sensors, mode, seed;
  double recall = -1.0, precision = -1.0;
  std::string error;
};

class ScenarioFloors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("rdogm_floors_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // (scenario, sensor set) -> modes
    std::map<std::pair<std::string, std::string>, std::vector<std::string>> modes;
    for (const Floor& f : kFloors) modes[{f.scenario, f.sensors}].push_back(f.mode);
    std::vector<std::pair<std::pair<std::string, std::string>, std::string>> jobs;  // (.., seed)
    for (const auto& [key, m] : modes) {
      for (const char* seed : kSeeds) jobs.emplace_back(key, seed);
    }
    std::atomic<std::size_t> next{0};
    std::mutex mu;
    auto work = [&] {
      for (std::size_t j = next++; j < jobs.size(); j = next++) {
        const auto& [key, seed] = jobs[j];
        const auto& [sc, set] = key;
        const fs::path data = root_ / (sc + "_" + set + "_" + seed);
        const std::string sim = kBin + "/dogm_sim --scenario " + sc + " --sensors " + set +
                                " --seed " + seed + " --out " + data.string() + " >/dev/null 2>&1";
        const bool sim_ok = std::system(sim.c_str()) == 0;
        for (const std::string& m : modes.at(key)) {
          Outcome r;
          r.scenario = sc;
          r.sensors = set;
          r.mode = m;
          r.seed = seed;
          const fs::path out = root_ / (sc + "_" + set + "_" + m + "_" + seed);
          const std::string eval = kBin + "/dogm_eval --dataset " + data.string() + " --mode " +
                                   m + " --seed " + seed + " --out " + out.string() +
                                   " --quiet >/dev/null 2>&1";
          if (!sim_ok) {
            r.error = "dogm_sim failed";
          } else if (std::system(eval.c_str()) != 0) {
            r.error = "dogm_eval failed";
          } else {
            std::ifstream in(out / "metrics.json");
            const nlohmann::json t = nlohmann::json::parse(in)["table1"];
            r.recall = t["recall"].get<double>();
            r.precision = t["precision"].get<double>();
          }
          std::lock_guard<std::mutex> lock(mu);
          runs_.push_back(r);
        }
        fs::remove_all(data);
      }
    };
    std::thread a(work), b(work);
    a.join();
    b.join();
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  static const Outcome* find(const Floor& f, const std::string& seed) {
    for (const Outcome& r : runs_) {
      if (r.scenario == f.scenario && r.sensors == f.sensors && r.mode == f.mode &&
          r.seed == seed) {
        return &r;
      }
    }
    return nullptr;
  }
  static fs::path root_;
  static std::vector<Outcome> runs_;
};
fs::path ScenarioFloors::root_;
std::vector<Outcome> ScenarioFloors::runs_;

TEST_F(ScenarioFloors, EveryScenarioStaysAtOrAboveItsFloorOnBothSeeds) {
  for (const Floor& f : kFloors) {
    for (const char* seed : kSeeds) {
      const Outcome* r = find(f, seed);
      const std::string what =
          std::string(f.scenario) + " " + f.sensors + " " + f.mode + " seed " + seed;
      ASSERT_NE(r, nullptr) << what;
      ASSERT_EQ(r->error, "") << what;
      std::printf("%-24s %-16s %-13s seed %s: recall %.2f precision %.2f\n", f.scenario, f.sensors,
                  f.mode, seed, r->recall, r->precision);
      EXPECT_GE(r->recall, f.min_recall) << what;
      EXPECT_LE(r->recall, f.max_recall) << what;
      EXPECT_GE(r->precision, f.min_precision) << what;
    }
  }
}

TEST_F(ScenarioFloors, HsbofRsStaysBelowTheRadarCentricFilterOnTheCrossingScenes) {
  for (const char* sc : {"crossing_vehicle", "crossing_pedestrian"}) {
    for (const char* seed : kSeeds) {
      const Outcome* rc = find(Floor{sc, "radar_centric", 0.0, 0.0}, seed);
      const Outcome* hs = find(Floor{sc, "hsbof_rs", 0.0, 0.0}, seed);
      ASSERT_TRUE(rc && hs) << sc << " seed " << seed;
      EXPECT_LT(hs->recall, rc->recall - 0.2) << sc << " seed " << seed;
      EXPECT_LT(hs->precision, rc->precision - 0.2) << sc << " seed " << seed;
    }
  }
}

}  // namespace
