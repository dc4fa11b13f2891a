// dogm_eval end to end on a simulated crossing_vehicle dataset (paper sensors): metrics.json schema
// and ranges, Table I numbers of both modes, --predictions with perfect and corrupt input, bad
// arguments, --render. dogm_eval --scene and dogm_convert on a synthetic nuScenes root
// (tests/common/nuscenes_root.hpp) and their refusals, and dogm_eval on the real scene-0916 where
// it is present.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "../common/nuscenes_root.hpp"
#include "../common/process.hpp"
#include "rdogm/eval/objects_csv.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/objects_gt.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm/render/render.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = RDOGM_BIN_DIR;

struct RunResult {
  int exit_code = -1;
  std::string err;
};

/// Runs the built `tool` (dogm_eval, dogm_convert) with `args`; its stderr goes to `err_file`.
RunResult runTool(const std::string& tool, const std::string& args, const fs::path& err_file) {
  const std::string cmd =
      kBin + "/" + tool + " " + args + " 2>" + err_file.string() + " >/dev/null";
  const int rc = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

RunResult run(const std::string& args, const fs::path& err_file) {
  return runTool("dogm_eval", args, err_file);
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

class DogmEvalTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("rdogm_eval_tool_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dataset_ = root_ / "ds";
    const std::string sim =
        kBin + "/dogm_sim --scenario crossing_vehicle --sensors paper --seed 1 --out " +
        dataset_.string() + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(sim.c_str()), 0);
    const RunResult rc = run("--dataset " + dataset_.string() + " --mode radar_centric --out " +
                                 (root_ / "rc").string() + " --render --render-every 150",
                             root_ / "rc.err");
    ASSERT_EQ(rc.exit_code, 0) << rc.err;
    const RunResult hs = run("--dataset " + dataset_.string() + " --mode hsbof_rs --out " +
                                 (root_ / "hs").string() + " --quiet",
                             root_ / "hs.err");
    ASSERT_EQ(hs.exit_code, 0) << hs.err;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  static fs::path root_, dataset_;
};
fs::path DogmEvalTool::root_, DogmEvalTool::dataset_;

TEST_F(DogmEvalTool, MetricsJsonHasExactlyTheSchemaKeysAndFractionsInUnitRange) {
  const nlohmann::json j = readJson(root_ / "rc" / "metrics.json");
  EXPECT_EQ(keys(j), (std::set<std::string>{"mode", "sequences", "frames", "table1", "table2",
                                            "timing_ms", "input"}));
  EXPECT_EQ(j["mode"], "radar_centric");
  EXPECT_EQ(j["sequences"], nlohmann::json::array({"sequence_1"}));
  EXPECT_GT(j["frames"].get<int>(), 1000);
  EXPECT_EQ(keys(j["table1"]),
            (std::set<std::string>{"dx_m", "dv_mps", "recall", "precision", "mean_particles"}));
  const std::set<std::string> five{"car", "large_vehicle", "two_wheeler", "pedestrian",
                                   "pedestrian_group"};
  std::set<std::string> six = five;
  six.insert("all");
  EXPECT_EQ(keys(j["table2"]), (std::set<std::string>{"ap", "map", "recall", "precision"}));
  EXPECT_EQ(keys(j["table2"]["ap"]), five);
  EXPECT_EQ(keys(j["table2"]["recall"]), six);
  EXPECT_EQ(keys(j["table2"]["precision"]), six);
  EXPECT_EQ(keys(j["timing_ms"]), (std::set<std::string>{"cycle_median", "cycle_p99"}));
  EXPECT_EQ(keys(j["input"]), (std::set<std::string>{"scans", "detections", "skipped"}));
  EXPECT_EQ(keys(j["input"]["skipped"]),
            (std::set<std::string>{"nonfinite", "unknown_sensor", "empty_scan", "time_backwards",
                                   "decimated"}));
  auto unit = [](const nlohmann::json& v) {
    EXPECT_TRUE(v.is_number());
    EXPECT_GE(v.get<double>(), 0.0);
    EXPECT_LE(v.get<double>(), 1.0);
  };
  unit(j["table1"]["recall"]);
  unit(j["table1"]["precision"]);
  unit(j["table2"]["map"]);
  for (const auto& k : five) unit(j["table2"]["ap"][k]);
  for (const auto& k : six) {
    unit(j["table2"]["recall"][k]);
    unit(j["table2"]["precision"][k]);
  }
  EXPECT_GT(j["timing_ms"]["cycle_median"].get<double>(), 0.0);
  EXPECT_GE(j["timing_ms"]["cycle_p99"].get<double>(),
            j["timing_ms"]["cycle_median"].get<double>());
  EXPECT_GT(j["input"]["scans"].get<long>(), 1000);
  EXPECT_GT(j["input"]["detections"].get<long>(), 10000);
  // The other outputs, and no staging leftovers.
  EXPECT_TRUE(fs::is_regular_file(root_ / "rc" / "report.md"));
  // In process the cycle is measured: the runs table shows it.
  EXPECT_NE(rdogm::test::readFile(root_ / "rc" / "report.md").find("cycle median (ms)"),
            std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(root_ / "rc" / "objects.csv"));
  EXPECT_NO_THROW(rdogm::eval::readObjectsCsv((root_ / "rc" / "objects.csv").string()));
  for (const auto& e : fs::directory_iterator(root_ / "rc")) {
    EXPECT_NE(e.path().filename().string().rfind(".dogm_eval.tmp", 0), 0u) << e.path();
  }
}

// Measured on this seed with the shipped configs (docs/evaluation.md): recall 0.967, precision
// 0.934, Δx 0.79 m, Δv 0.485 m/s, 3 760 particles. Recall and precision are asserted with margin
// below that; Δx and Δv at the targets of docs/evaluation.md (the Doppler proof's young tracks
// raise Δv: 0.45 with the proof off, 0.52 with 8 frames).
TEST_F(DogmEvalTool, CrossingVehicleRadarCentricTableOne) {
  const nlohmann::json t1 = readJson(root_ / "rc" / "metrics.json")["table1"];
  EXPECT_GE(t1["recall"].get<double>(), 0.90);
  EXPECT_GE(t1["precision"].get<double>(), 0.85);
  EXPECT_LE(t1["dx_m"].get<double>(), 1.0);
  EXPECT_LE(t1["dv_mps"].get<double>(), 0.5);
  EXPECT_LE(t1["mean_particles"].get<double>(), 10000.0);
  EXPECT_GT(t1["mean_particles"].get<double>(), 0.0);
}

TEST_F(DogmEvalTool, HsbofRsBaselineHasClearlyLowerRecall) {
  const double rc = readJson(root_ / "rc" / "metrics.json")["table1"]["recall"].get<double>();
  const nlohmann::json hs = readJson(root_ / "hs" / "metrics.json");
  EXPECT_EQ(hs["mode"], "hsbof_rs");
  EXPECT_LT(hs["table1"]["recall"].get<double>(), rc - 0.3);
}

TEST_F(DogmEvalTool, RenderWritesDecodablePngs) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(root_ / "rc" / "frames")) {
    const rdogm::render::Image img = rdogm::render::readPng(e.path().string());
    EXPECT_EQ(img.width, 1000);  // 500 cells x 2 px
    EXPECT_EQ(img.height, 1000);
    ++n;
  }
  EXPECT_GE(n, 5u);
}

// --trace-cell X Y: a row per scan with the measurement of that cell (when the scan measured it)
// and its state after the update. A cell on the car's path: measured free before the car, then
// occupied and dynamic with particles while it passes; states and masses are distributions.
TEST_F(DogmEvalTool, TraceCellWritesTheCellsMeasurementAndStateEveryScan) {
  namespace rs = rdogm::radarscenes;
  const auto gt = rs::readObjectsGt((dataset_ / "sequence_1" / "objects_gt.csv").string());
  ASSERT_FALSE(gt.empty());
  const rs::GtObject& mid = gt[gt.size() / 2];
  std::ostringstream xy;
  xy.precision(10);
  xy << mid.x_seq_m << ' ' << mid.y_seq_m;
  const fs::path out = root_ / "trace";
  const RunResult r = run("--dataset " + dataset_.string() + " --mode radar_centric --quiet " +
                              "--trace-cell " + xy.str() + " --out " + out.string(),
                          root_ / "trace.err");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t scans = 0;
  {
    const rs::Dataset ds = rs::Dataset::open(dataset_.string());
    rs::SequenceReader reader = rs::SequenceReader::open(ds, "sequence_1");
    rs::ScanRecord rec;
    while (reader.next(rec)) ++scans;
  }
  std::ifstream in(out / "cell_trace.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line,
            "sequence,timestamp_us,sensor_id,status,measured,detection,distance_m,m_unknown,m_free,"
            "m_static,m_dynamic,p_unknown,p_free,p_static,p_dynamic,particles");
  std::size_t rows = 0, free_before = 0, dynamic_occupied = 0;
  std::int64_t t_first_dynamic = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    ASSERT_EQ(f.size(), 16u) << line;
    ++rows;
    const std::int64_t t = std::stoll(f[1]);
    const double p = std::stod(f[11]) + std::stod(f[12]) + std::stod(f[13]) + std::stod(f[14]);
    EXPECT_NEAR(p, 1.0, 1e-3) << line;
    if (f[4] != "none") {
      const double m = std::stod(f[7]) + std::stod(f[8]) + std::stod(f[9]) + std::stod(f[10]);
      EXPECT_NEAR(m, 1.0, 1e-3) << line;
    }
    if (f[4] == "free" && t < mid.timestamp_us - 1'000'000) ++free_before;
    if (f[4] == "occupied" && std::stod(f[14]) > 0.5 && std::stoi(f[15]) > 0) {
      if (dynamic_occupied++ == 0) t_first_dynamic = t;
    }
  }
  EXPECT_EQ(rows, scans);  // the cell is inside the grid from the first scan on
  EXPECT_GT(free_before, 20u);
  EXPECT_GE(dynamic_occupied, 3u);
  EXPECT_NEAR(static_cast<double>(t_first_dynamic - mid.timestamp_us) * 1e-6, 0.0, 0.5);
}

TEST_F(DogmEvalTool, PerfectPredictionsFromObjectsGtScoreOne) {
  // The counting rule, re-implemented here: a track counts at t when it has a labelled detection
  // in (t − 0.5 s, t] and its centre is inside the 100 m grid centred on the ego.
  namespace rs = rdogm::radarscenes;
  const rs::Dataset ds = rs::Dataset::open(dataset_.string());
  rs::SequenceReader reader = rs::SequenceReader::open(ds, "sequence_1");
  std::map<std::int64_t, std::vector<rs::GtObject>> gt;
  for (const auto& g : rs::readObjectsGt((dataset_ / "sequence_1" / "objects_gt.csv").string())) {
    gt[g.timestamp_us].push_back(g);
  }
  std::map<std::string, std::int64_t> last_seen;
  std::vector<rdogm::eval::ObjectRow> rows;
  rs::ScanRecord rec;
  std::uint32_t id = 0;
  while (reader.next(rec)) {
    const std::int64_t t = rec.scan.timestamp_us;
    for (const auto& l : rec.labels) {
      if (!l.track_id.empty() && l.label_id <= 8) last_seen[l.track_id] = t;
    }
    for (const auto& g : gt[t]) {
      const auto it = last_seen.find(g.track_id);
      if (it == last_seen.end() || t - it->second >= 500'000) continue;
      const double hx = 50.0, ex = rec.scan.ego.x_m, ey = rec.scan.ego.y_m;
      if (!(g.x_seq_m >= ex - hx && g.x_seq_m < ex + hx && g.y_seq_m >= ey - hx &&
            g.y_seq_m < ey + hx)) {
        continue;
      }
      rdogm::eval::ObjectRow r;
      r.sequence = "sequence_1";
      r.timestamp_us = t;
      r.object.id = ++id;
      r.object.cls = rdogm::ObjectClass::kCar;
      r.object.score = 1.0;
      r.object.x_m = g.x_seq_m;
      r.object.y_m = g.y_seq_m;
      r.object.vx_mps = g.vx_seq_mps;
      r.object.vy_mps = g.vy_seq_mps;
      r.object.length_m = g.length_m;
      r.object.width_m = g.width_m;
      r.object.yaw_rad = g.yaw_seq_rad;
      rows.push_back(r);
    }
  }
  ASSERT_GT(rows.size(), 500u);
  const fs::path pred = root_ / "perfect.csv";
  rdogm::eval::writeObjectsCsv(pred.string(), rows);
  const fs::path out = root_ / "perfect";
  const RunResult r = run("--dataset " + dataset_.string() + " --predictions " + pred.string() +
                              " --out " + out.string() + " --quiet",
                          root_ / "perfect.err");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = readJson(out / "metrics.json");
  EXPECT_EQ(j["mode"], "predictions");
  EXPECT_DOUBLE_EQ(j["table1"]["recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["table1"]["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["table1"]["dx_m"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["table1"]["dv_mps"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["table1"]["mean_particles"].get<double>(), 0.0);
  EXPECT_NEAR(j["table2"]["ap"]["car"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["table2"]["recall"]["car"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["table2"]["precision"]["car"].get<double>(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["table2"]["ap"]["pedestrian"].get<double>(), 0.0);
}

TEST_F(DogmEvalTool, CorruptPredictionsAreRefusedWithOneLineAndNoMetrics) {
  const fs::path pred = root_ / "corrupt.csv";
  {
    std::ofstream o(pred);
    o << rdogm::eval::kObjectsCsvHeader << "\n"
      << "sequence_1,100000000694,1,abc,-152.4,0,0,4.5,1.8,0,car,1\n";
  }
  const fs::path out = root_ / "corrupt";
  const RunResult r = run("--dataset " + dataset_.string() + " --predictions " + pred.string() +
                              " --out " + out.string(),
                          root_ / "corrupt.err");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("x_seq"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  EXPECT_FALSE(fs::exists(out / "objects.csv"));
}

TEST_F(DogmEvalTool, ModeOverAnAblationConfigWarnsNamingTheResetSwitches) {
  // --mode sets all five switches to its preset; a config that changed some (an ablation) would
  // silently run the preset instead. Scored from an empty predictions file: only the config is
  // read.
  const fs::path cfg = root_ / "ablation.yaml";
  {
    std::ofstream out(cfg);
    out << "mode: radar_centric\nmodifications: {false_static_detection: false}\n";
  }
  const fs::path pred = root_ / "empty.csv";
  rdogm::eval::writeObjectsCsv(pred.string(), {});
  const std::string common = "--dataset " + dataset_.string() + " --predictions " + pred.string() +
                             " --config " + cfg.string() + " --quiet --out ";
  const RunResult with_mode =
      run(common + (root_ / "abl_mode").string() + " --mode radar_centric", root_ / "abl.err");
  ASSERT_EQ(with_mode.exit_code, 0) << with_mode.err;
  EXPECT_NE(with_mode.err.find("warning: --mode radar_centric resets"), std::string::npos)
      << with_mode.err;
  EXPECT_NE(with_mode.err.find("(false_static_detection)"), std::string::npos) << with_mode.err;
  const RunResult without = run(common + (root_ / "abl").string(), root_ / "abl2.err");
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(without.err.find("warning"), std::string::npos) << without.err;
}

TEST_F(DogmEvalTool, BadArgumentsExitTwoWithOneLine) {
  const std::vector<std::string> bad = {
      "--dataset " + dataset_.string() + " --mode fast --out " + (root_ / "b1").string(),
      "--dataset " + (root_ / "nope").string() + " --out " + (root_ / "b2").string(),
      "--dataset " + dataset_.string() + " --sequence sequence_9 --out " + (root_ / "b3").string(),
      "--dataset " + dataset_.string(),
      "--dataset " + dataset_.string() + " --objects-config " + (root_ / "none.yaml").string() +
          " --out " + (root_ / "b5").string(),
      "--dataset " + dataset_.string() + " --trace-cell 1 --out " + (root_ / "b6").string(),
      "--dataset " + dataset_.string() + " --trace-cell nan 1 --out " + (root_ / "b7").string(),
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const RunResult r = run(bad[k], root_ / "bad.err");
    EXPECT_EQ(r.exit_code, 2) << bad[k];
    EXPECT_EQ(lines(r.err), 1u) << bad[k] << ": " << r.err;
  }
  for (const char* d : {"b1", "b2", "b3", "b5", "b6", "b7"}) {
    EXPECT_FALSE(fs::exists(root_ / d / "metrics.json")) << d;
  }
}

TEST_F(DogmEvalTool, SceneOnARadarScenesLayoutDatasetIsRefusedWithOneLine) {
  const fs::path out = root_ / "scene_on_radarscenes";
  const RunResult r = run("--dataset " + dataset_.string() + " --scene " + rdogm::test::kSceneName +
                              " --out " + out.string(),
                          root_ / "scene_on_radarscenes.err");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("--scene needs a nuScenes root"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
}

/// The synthetic nuScenes root's key frames (no sweeps): 6 scans of two radars, the moving car's
/// radar points inside its box in every RADAR_FRONT scan.
const rdogm::test::MiniNuScenes& keyFramesOnly() {
  static const rdogm::test::MiniNuScenes mini(false);
  return mini;
}

/// Detections the devkit filter keeps over every key frame.
std::size_t keptDetections(const rdogm::test::MiniNuScenes& mini) {
  std::size_t n = 0;
  for (const rdogm::test::ScanSpec& s : mini.keyFrames()) n += mini.keptPoints(s).size();
  return n;
}

// dogm_eval and dogm_convert on synthetic nuScenes roots written once: complete, without
// sample_annotation.json, and without the last key frame's PCD file.
class DogmEvalNuScenes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("rdogm_eval_nuscenes_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    nuscenes_ = root_ / "nuscenes";
    keyFramesOnly().write(nuscenes_);
    no_annotations_ = root_ / "nuscenes_no_annotations";
    keyFramesOnly().write(no_annotations_);
    fs::remove(no_annotations_ / rdogm::test::kVersion / "sample_annotation.json");
    no_pcd_ = root_ / "nuscenes_no_pcd";
    keyFramesOnly().write(no_pcd_);
    missing_pcd_ = keyFramesOnly().keyFrames().back().filename;
    fs::remove(no_pcd_ / missing_pcd_);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  static fs::path root_, nuscenes_, no_annotations_, no_pcd_;
  static std::string missing_pcd_;  // relative to no_pcd_
};
fs::path DogmEvalNuScenes::root_, DogmEvalNuScenes::nuscenes_, DogmEvalNuScenes::no_annotations_,
    DogmEvalNuScenes::no_pcd_;
std::string DogmEvalNuScenes::missing_pcd_;

TEST_F(DogmEvalNuScenes, SceneIsEvaluatedAsOneSequenceNamedAfterIt) {
  const std::string scene = rdogm::test::kSceneName;
  const fs::path out = root_ / "eval";
  const RunResult r = run("--dataset " + nuscenes_.string() + " --scene " + scene + " --out " +
                              out.string() + " --quiet",
                          root_ / "eval.err");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t scans = keyFramesOnly().keyFrames().size();
  ASSERT_EQ(scans, 6u);
  const nlohmann::json j = readJson(out / "metrics.json");
  EXPECT_EQ(j["frames"].get<std::size_t>(), scans);  // one frame per radar scan
  EXPECT_EQ(j["sequences"], nlohmann::json::array({scene}));
  EXPECT_EQ(j["input"]["scans"].get<std::size_t>(), scans);
  EXPECT_EQ(j["input"]["detections"].get<std::size_t>(), keptDetections(keyFramesOnly()));
  for (const rdogm::eval::ObjectRow& row :
       rdogm::eval::readObjectsCsv((out / "objects.csv").string())) {
    EXPECT_EQ(row.sequence, scene);
  }
  EXPECT_NE(rdogm::test::readFile(out / "report.md").find("nuScenes"), std::string::npos);

  const fs::path boxes = root_ / "eval_boxes";
  const RunResult b = run("--dataset " + nuscenes_.string() + " --scene " + scene +
                              " --boxes-gt --out " + boxes.string() + " --quiet",
                          root_ / "eval_boxes.err");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(readJson(boxes / "metrics.json")["frames"].get<std::size_t>(), scans);
}

TEST_F(DogmEvalNuScenes, RefusalsExitTwoWithOneLineNamingTheProblem) {
  const std::string scene = rdogm::test::kSceneName;
  struct Case {
    std::string args;    // without --out
    std::string needle;  // the line names the problem
  };
  const std::vector<Case> cases = {
      {"--dataset " + nuscenes_.string() + " --scene scene-9999", "scene-9999"},
      {"--dataset " + nuscenes_.string() + " --sequence " + scene, "--sequence"},
      {"--dataset " + no_annotations_.string() + " --scene " + scene, "sample_annotation.json"},
      {"--dataset " + no_pcd_.string() + " --scene " + scene,
       fs::path(missing_pcd_).filename().string()},
      {"--dataset " + nuscenes_.string() + " --scene " + scene + " --format bogus", "bogus"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(cases[k].args);
    const fs::path out = root_ / ("refused_" + std::to_string(k));
    const RunResult r = run(cases[k].args + " --out " + out.string(),
                            root_ / ("refused_" + std::to_string(k) + ".err"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("dogm_eval: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(cases[k].needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "metrics.json"));
  }
}

TEST_F(DogmEvalNuScenes, ConvertWritesTheSceneAsARadarScenesLayoutDataset) {
  const std::string scene = rdogm::test::kSceneName;
  const fs::path out = root_ / "converted";
  const RunResult r =
      runTool("dogm_convert",
              "--nuscenes " + nuscenes_.string() + " --scene " + scene + " --out " + out.string(),
              root_ / "converted.err");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const fs::path& f : {out / "sensors.json", out / "sequences.json",
                            out / scene / "radar_data.h5", out / scene / "scenes.json"}) {
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / scene / "objects_gt.csv"));
  // The written dataset reads back with the scene's scans.
  namespace rs = rdogm::radarscenes;
  const rs::Dataset ds = rs::Dataset::open(out.string());
  rs::SequenceReader reader = rs::SequenceReader::open(ds, scene);
  EXPECT_EQ(reader.scanTimestamps().size(), keyFramesOnly().keyFrames().size());

  const fs::path boxes = root_ / "converted_boxes";
  const RunResult b = runTool("dogm_convert",
                              "--nuscenes " + nuscenes_.string() + " --scene " + scene +
                                  " --boxes-gt --out " + boxes.string(),
                              root_ / "converted_boxes.err");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const fs::path& f :
       {boxes / "sensors.json", boxes / "sequences.json", boxes / scene / "radar_data.h5",
        boxes / scene / "scenes.json", boxes / scene / "objects_gt.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
  }
}

TEST_F(DogmEvalNuScenes, ConvertRefusalsExitTwoWithOneLineNamingTheProblem) {
  const std::string scene = rdogm::test::kSceneName;
  const fs::path not_a_root = root_ / "not_a_root";
  fs::create_directories(not_a_root);
  struct Case {
    fs::path nuscenes;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {not_a_root, "not a nuScenes root"},
      {no_pcd_, fs::path(missing_pcd_).filename().string()},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(cases[k].nuscenes.string());
    const fs::path out = root_ / ("convert_refused_" + std::to_string(k));
    const RunResult r = runTool(
        "dogm_convert",
        "--nuscenes " + cases[k].nuscenes.string() + " --scene " + scene + " --out " + out.string(),
        root_ / ("convert_refused_" + std::to_string(k) + ".err"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("dogm_convert: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(cases[k].needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "sequences.json"));
  }
}

// The real nuScenes scene-0916 (../shared/data, CC BY-NC-SA: read only here): key frames only.
TEST(DogmEvalNuScenesScene0916, EvaluatesTheSharedScene) {
  const fs::path root = fs::path(RDOGM_SHARED_DIR) / "data" / "nuscenes-scene-0916";
  if (!fs::is_directory(root / "v1.0-mini")) {
    GTEST_SKIP() << "nuScenes scene-0916 not found at " << root.string()
                 << " (shared test data, not in the repository)";
  }
  const rdogm::test::TempDir tmp("rdogm_eval_scene0916");
  const fs::path out = tmp.path() / "eval";
  const RunResult r =
      run("--dataset " + root.string() + " --scene scene-0916 --out " + out.string() + " --quiet",
          tmp.path() / "eval.err");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = readJson(out / "metrics.json");
  EXPECT_EQ(j["sequences"], nlohmann::json::array({"scene-0916"}));
  EXPECT_EQ(j["frames"].get<long>(), 205);
  EXPECT_EQ(j["input"]["scans"].get<long>(), 205);
  EXPECT_EQ(j["input"]["detections"].get<long>(), 6993);  // the devkit filter's points
}

}  // namespace
