// dogm_sim: every shipped scenario is written in the RadarScenes layout with every sensor set and
// read back consistently; the radar model behaves physically; same seed → identical bytes; CLI
// refuses bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/geometry.hpp"
#include "rdogm/radarscenes/objects_gt.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm/sim/radar_model.hpp"
#include "rdogm/sim/rng.hpp"
#include "rdogm/sim/sim_config.hpp"
#include "rdogm/sim/simulator.hpp"

namespace fs = std::filesystem;
namespace rs = rdogm::radarscenes;

namespace {

const fs::path& tempRoot() {
  static const fs::path root = [] {
    std::string tmpl = (fs::temp_directory_path() / "rdogm_sim_XXXXXX").string();
    return fs::path(mkdtemp(tmpl.data()));
  }();
  return root;
}

struct RunResult {
  int exit_code;
  std::string stderr_text;
};

RunResult runSim(const std::string& args) {
  const fs::path err = tempRoot() / "stderr.txt";
  const std::string cmd =
      std::string(RDOGM_BIN_DIR) + "/dogm_sim " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text};
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Three runs of `args` (seeds 3, 3 and 4) into tempRoot()/<name>_{a,b,c}: the two with seed 3
// give identical files, the other seed other detections. Returns the first run's folder.
fs::path expectSameSeedSameBytes(const std::string& args, const std::string& name) {
  const fs::path a = tempRoot() / (name + "_a"), b = tempRoot() / (name + "_b"),
                 c = tempRoot() / (name + "_c");
  for (const auto& [dir, seed] : {std::pair{a, 3}, std::pair{b, 3}, std::pair{c, 4}}) {
    const auto r = runSim(args + " --seed " + std::to_string(seed) + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  }
  for (const char* f : {"sensors.json", "sequences.json", "sequence_1/radar_data.h5",
                        "sequence_1/scenes.json", "sequence_1/objects_gt.csv"}) {
    const std::string sa = readBytes(a / f);
    EXPECT_FALSE(sa.empty()) << f;
    EXPECT_TRUE(sa == readBytes(b / f)) << f << " differs between two runs with the same seed";
  }
  EXPECT_FALSE(readBytes(a / "sequence_1/radar_data.h5") ==
               readBytes(c / "sequence_1/radar_data.h5"));
  return a;
}

// Everything read back from one simulated dataset.
struct Loaded {
  std::vector<rs::ScanRecord> scans;
  rs::ReadStats stats;
  std::size_t num_scenes = 0;
  std::vector<rs::GtObject> gt;
  std::map<std::pair<std::int64_t, std::string>, rs::GtObject> gt_at;  // (timestamp, track)
  std::vector<rdogm::SensorMount> sensors;
};

/// The scenario at full length, seed 7, with the default radar model or `model`.
const Loaded& dataset(const std::string& scenario, const std::string& model = "") {
  static std::map<std::string, Loaded> cache;
  const std::string key = scenario + (model.empty() ? "" : "@" + model);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const fs::path out = tempRoot() / key;
  const RunResult r = runSim("--scenario " + scenario + " --seed 7 --out " + out.string() +
                             (model.empty() ? "" : " --radar-model " + model));
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  Loaded l;
  const auto ds = rs::Dataset::open(out.string());
  l.sensors = ds.sensors();
  EXPECT_EQ(ds.sequenceNames("validation"), std::vector<std::string>{"sequence_1"});
  auto reader = rs::SequenceReader::open(ds, "sequence_1");
  l.num_scenes = reader.numScenes();
  rs::ScanRecord rec;
  while (reader.next(rec)) l.scans.push_back(rec);
  l.stats = reader.stats();
  l.gt = rs::readObjectsGt((out / "sequence_1" / "objects_gt.csv").string());
  for (const auto& g : l.gt) l.gt_at[{g.timestamp_us, g.track_id}] = g;
  return cache.emplace(key, std::move(l)).first->second;
}

double boxDistance(const rs::GtObject& g, double x, double y) {
  const double c = std::cos(g.yaw_seq_rad), s = std::sin(g.yaw_seq_rad);
  const double lx = c * (x - g.x_seq_m) + s * (y - g.y_seq_m);
  const double ly = -s * (x - g.x_seq_m) + c * (y - g.y_seq_m);
  return std::hypot(std::max(0.0, std::fabs(lx) - 0.5 * g.length_m),
                    std::max(0.0, std::fabs(ly) - 0.5 * g.width_m));
}

void checkConsistency(const std::string& scenario, const std::string& model = "") {
  SCOPED_TRACE(scenario + " " + model);
  const Loaded& l = dataset(scenario, model);
  ASSERT_GT(l.scans.size(), 100u);
  EXPECT_EQ(l.stats.nonfinite, 0u);
  EXPECT_EQ(l.stats.unknown_sensor, 0u);
  EXPECT_EQ(l.stats.time_backwards, 0u);
  EXPECT_EQ(l.stats.scans + l.stats.empty_scan, l.num_scenes);
  EXPECT_EQ(l.stats.vr_mismatch, 0u);
  EXPECT_LT(l.stats.vr_max_abs_diff_mps, 1e-4);
  std::map<int, std::int64_t> last_ts;
  std::int64_t prev = 0;
  std::vector<double> static_vr;
  std::vector<double> object_dist;
  for (const auto& rec : l.scans) {
    const auto& scan = rec.scan;
    EXPECT_GT(scan.timestamp_us, prev);
    prev = scan.timestamp_us;
    if (last_ts.count(scan.sensor.id)) {
      EXPECT_GT(scan.timestamp_us, last_ts[scan.sensor.id]);
    }
    last_ts[scan.sensor.id] = scan.timestamp_us;
    for (std::size_t i = 0; i < scan.detections.size(); ++i) {
      const auto& d = scan.detections[i];
      const auto& lab = rec.labels[i];
      double x = 0, y = 0;
      rs::sensorToCar(scan.sensor, d.range_m, d.azimuth_rad, x, y);
      EXPECT_NEAR(x, d.x_m, 1e-4);
      EXPECT_NEAR(y, d.y_m, 1e-4);
      EXPECT_NEAR(rs::compensateRangeRate(scan.sensor, scan.ego, d.range_rate_mps, d.azimuth_rad),
                  d.range_rate_compensated_mps, 1e-4);
      double xs = 0, ys = 0;
      rdogm::vehicleToWorld(scan.ego, d.x_m, d.y_m, xs, ys);
      EXPECT_NEAR(xs, lab.x_seq_m, 1e-3);
      EXPECT_NEAR(ys, lab.y_seq_m, 1e-3);
      EXPECT_LE(std::fabs(d.azimuth_rad), scan.sensor.fov_half_rad + 0.2);
      EXPECT_EQ(lab.uuid.size(), 32u);
      ASSERT_GE(lab.label_id, 0);
      ASSERT_LE(lab.label_id, 11);
      if (lab.label_id == 11) {
        EXPECT_TRUE(lab.track_id.empty());
        static_vr.push_back(std::fabs(d.range_rate_compensated_mps));
      } else if (lab.label_id != 10) {
        ASSERT_FALSE(lab.track_id.empty());
        const auto g = l.gt_at.find({scan.timestamp_us, lab.track_id});
        ASSERT_NE(g, l.gt_at.end()) << "detection of " << lab.track_id << " without ground truth";
        EXPECT_EQ(g->second.label_id, lab.label_id);
        object_dist.push_back(boxDistance(g->second, lab.x_seq_m, lab.y_seq_m));
      }
    }
  }
  // Static points compensate to about 0: range-rate noise plus azimuth error × ego speed (the
  // bound grows by 0.03 m/s per m/s of the fastest ego speed of the run).
  ASSERT_GT(static_vr.size(), 100u);
  std::sort(static_vr.begin(), static_vr.end());
  double ego_max_mps = 0.0;
  for (const auto& rec : l.scans)
    ego_max_mps = std::max(ego_max_mps, std::fabs(rec.scan.ego.vx_mps));
  EXPECT_LT(static_vr[static_vr.size() * 99 / 100], 0.3 + 0.03 * ego_max_mps);
  EXPECT_LT(static_vr.back(), 2.0);
  // Object points lie on their ground-truth outline or inside their box (scattering model), up
  // to measurement noise.
  ASSERT_GT(object_dist.size(), 50u);
  std::sort(object_dist.begin(), object_dist.end());
  EXPECT_LT(object_dist[object_dist.size() / 2], 0.3);
  EXPECT_LT(object_dist[object_dist.size() * 9 / 10], 1.5);
  // Every sensor scans at its own rate.
  std::map<int, int> scans_per_sensor;
  for (const auto& rec : l.scans) ++scans_per_sensor[rec.scan.sensor.id];
  EXPECT_EQ(scans_per_sensor.size(), l.sensors.size());
}

}  // namespace

TEST(DogmSim, CrossingVehicleReadsBackConsistently) { checkConsistency("crossing_vehicle"); }
TEST(DogmSim, CrossingPedestrianReadsBackConsistently) { checkConsistency("crossing_pedestrian"); }
TEST(DogmSim, UrbanReadsBackConsistently) { checkConsistency("urban"); }

TEST(DogmSim, SlowPedestrianReadsBackConsistently) { checkConsistency("slow_pedestrian"); }
TEST(DogmSim, PedestrianSteppingOutReadsBackConsistently) {
  checkConsistency("pedestrian_stepping_out");
}
TEST(DogmSim, CyclistDiagonalReadsBackConsistently) { checkConsistency("cyclist_diagonal"); }
TEST(DogmSim, BusCrossingReadsBackConsistently) { checkConsistency("bus_crossing"); }
TEST(DogmSim, DriveByReadsBackConsistently) { checkConsistency("drive_by"); }
TEST(DogmSim, EgoTurningReadsBackConsistently) { checkConsistency("ego_turning"); }
TEST(DogmSim, StopAndGoReadsBackConsistently) { checkConsistency("stop_and_go"); }

namespace {
// Every sensor set of config/sim/sensors.yaml: its radar count and a lower bound of each radar's
// scan rate (13-20 Hz; the key-frame set 2 Hz).
struct SensorSetSpec {
  const char* name;
  std::size_t radars;
  double min_rate_hz;
};
const SensorSetSpec kSensorSets[] = {{"paper", 5, 10.0},
                                     {"radarscenes", 4, 10.0},
                                     {"ars408", 5, 10.0},
                                     {"ars408_keyframes", 5, 1.5}};
}  // namespace

TEST(DogmSim, EveryShippedScenarioRunsWithEverySensorSet) {
  const std::vector<std::string> names = rdogm::sim::shippedScenarios(RDOGM_CONFIG_DIR);
  const std::vector<std::string> expected{
      "bus_crossing", "crossing_pedestrian",     "crossing_vehicle", "cyclist_diagonal", "drive_by",
      "ego_turning",  "pedestrian_stepping_out", "slow_pedestrian",  "stop_and_go",      "urban"};
  EXPECT_EQ(names, expected);
  for (const std::string& name : names) {
    for (const auto& [set, n, min_rate_hz] : kSensorSets) {
      SCOPED_TRACE(name + " / " + set);
      const fs::path out = tempRoot() / ("all_" + name + "_" + set);
      const RunResult r = runSim("--scenario " + name + " --sensors " + set +
                                 " --duration 1 --out " + out.string());
      ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
      const auto ds = rs::Dataset::open(out.string());
      EXPECT_EQ(ds.sensors().size(), n);
      auto reader = rs::SequenceReader::open(ds, "sequence_1");
      // every radar at its rate for 1 s (1 % of the scans missing)
      EXPECT_GT(static_cast<double>(reader.scanTimestamps().size()), min_rate_hz * n);
    }
  }
}

TEST(DogmSim, SlowPedestrianStaysBelowTheRangeRateThresholdForEveryRadar) {
  // The radial part of the pedestrian's true velocity, seen from each radar of the paper's set at
  // each scan, stays below 0.35 m/s (the moving threshold is 0.5 m/s, config/dogm.yaml).
  const Loaded& l = dataset("slow_pedestrian");
  ASSERT_FALSE(l.gt.empty());
  double max_radial = 0.0;
  std::size_t rows = 0;
  for (const auto& rec : l.scans) {
    double sx = 0.0, sy = 0.0;
    rdogm::vehicleToWorld(rec.scan.ego, rec.scan.sensor.x_m, rec.scan.sensor.y_m, sx, sy);
    for (const auto& g : l.gt) {
      if (g.timestamp_us != rec.scan.timestamp_us) continue;
      const double dx = g.x_seq_m - sx, dy = g.y_seq_m - sy, r = std::hypot(dx, dy);
      const double radial = std::fabs((g.vx_seq_mps * dx + g.vy_seq_mps * dy) / r);
      max_radial = std::max(max_radial, radial);
      EXPECT_NEAR(std::hypot(g.vx_seq_mps, g.vy_seq_mps), 0.8, 1e-6);
      ++rows;
    }
  }
  EXPECT_GT(rows, 1000u);
  EXPECT_LT(max_radial, 0.35);
  EXPECT_GT(max_radial, 0.2);  // not a standing pedestrian either
}

TEST(DogmSim, StopAndGoObjectsAreStaticWhileTheyStandThenMoveAtTheirSpeed) {
  // config/sim/stop_and_go.yaml: the car stands until 3 s, the pedestrian until 5 s. While they
  // stand there is no ground truth and their points are static (label 11, no track, compensated
  // range rate about 0); then each has a ground-truth row per scan at its speed.
  const Loaded& l = dataset("stop_and_go");
  const std::int64_t t0 = l.scans.front().scan.timestamp_us;
  std::map<int, std::int64_t> first_gt_us;  // label -> first ground-truth time
  for (const auto& g : l.gt) {
    if (!first_gt_us.count(g.label_id)) first_gt_us[g.label_id] = g.timestamp_us;
    EXPECT_NEAR(std::hypot(g.vx_seq_mps, g.vy_seq_mps), g.label_id == 0 ? 5.0 : 1.3, 1e-6);
  }
  ASSERT_EQ(first_gt_us.size(), 2u);
  EXPECT_NEAR((first_gt_us.at(0) - t0) * 1e-6, 3.0, 0.06);  // the car, from 3 s
  EXPECT_NEAR((first_gt_us.at(7) - t0) * 1e-6, 5.0, 0.06);  // the pedestrian, from 5 s
  // Before 3 s the car's outline (x 17.1..18.9 m, y -10.25..-5.75 m ahead of the ego) gives static
  // points only.
  std::size_t car_static = 0, labelled_before = 0;
  for (const auto& rec : l.scans) {
    const bool standing = rec.scan.timestamp_us - t0 < 2900000;
    for (std::size_t i = 0; i < rec.labels.size(); ++i) {
      const auto& d = rec.scan.detections[i];
      if (!standing) continue;
      labelled_before += rec.labels[i].label_id == 0 || rec.labels[i].label_id == 7;
      if (d.x_m > 16.5 && d.x_m < 19.5 && d.y_m > -10.8 && d.y_m < -5.2 &&
          rec.labels[i].label_id == rdogm::kStaticLabelId) {
        EXPECT_TRUE(rec.labels[i].track_id.empty());
        EXPECT_LT(std::fabs(d.range_rate_compensated_mps), 1.0);
        ++car_static;
      }
    }
  }
  EXPECT_EQ(labelled_before, 0u);
  EXPECT_GT(car_static, 100u);
}

TEST(DogmSim, CrossingCarDrivesAt30KmhAndReadsZeroWhenPerpendicular) {
  const Loaded& l = dataset("crossing_vehicle");
  std::set<std::string> tracks;
  for (const auto& g : l.gt) {
    tracks.insert(g.track_id);
    EXPECT_EQ(g.label_id, 0);
    EXPECT_NEAR(std::hypot(g.vx_seq_mps, g.vy_seq_mps), 30.0 / 3.6, 1e-5);
    EXPECT_NEAR(g.length_m, 4.5, 1e-9);
  }
  EXPECT_EQ(tracks.size(), 1u);
  // One GT row per radar scan timestamp.
  EXPECT_EQ(l.gt.size(), l.num_scenes);
  std::vector<double> perpendicular_vr;
  int radial = 0;
  for (const auto& rec : l.scans) {
    for (std::size_t i = 0; i < rec.labels.size(); ++i) {
      if (rec.labels[i].label_id != 0) continue;
      const auto& g = l.gt_at.at({rec.scan.timestamp_us, rec.labels[i].track_id});
      const auto& d = rec.scan.detections[i];
      // Line of sight from the sensor to the detection, in the world frame.
      const double los = rec.scan.ego.yaw_rad + rec.scan.sensor.yaw_rad + d.azimuth_rad;
      const double v = std::hypot(g.vx_seq_mps, g.vy_seq_mps);
      const double cos_los = (std::cos(los) * g.vx_seq_mps + std::sin(los) * g.vy_seq_mps) / v;
      if (std::fabs(cos_los) < 0.02) {
        perpendicular_vr.push_back(std::fabs(d.range_rate_compensated_mps));
      } else if (std::fabs(cos_los) > 0.5) {
        ++radial;
        EXPECT_GT(std::fabs(d.range_rate_compensated_mps), 2.0);
      }
    }
  }
  // Near-perpendicular lines of sight read about 0 after compensation (up to the range-rate noise
  // and the azimuth error × 8.3 m/s, which is large at the corner radars' FOV edges).
  ASSERT_GT(perpendicular_vr.size(), 5u);
  std::sort(perpendicular_vr.begin(), perpendicular_vr.end());
  EXPECT_LT(perpendicular_vr[perpendicular_vr.size() / 2], 0.25);
  EXPECT_LT(perpendicular_vr[perpendicular_vr.size() * 9 / 10], 0.5);
  EXPECT_LT(perpendicular_vr.back(), 1.0);
  EXPECT_GT(radial, 20);
}

TEST(DogmSim, CrossingPedestrianWalksAndIsPartlyAtZeroRangeRate) {
  const Loaded& l = dataset("crossing_pedestrian");
  for (const auto& g : l.gt) {
    EXPECT_EQ(g.label_id, 7);
    const double v = std::hypot(g.vx_seq_mps, g.vy_seq_mps);
    EXPECT_GE(v, 1.2);
    EXPECT_LE(v, 1.5);
  }
  int near_zero = 0, moving = 0;
  for (const auto& rec : l.scans) {
    EXPECT_EQ(rec.scan.ego.vx_mps, 0.0);  // ego standing
    for (std::size_t i = 0; i < rec.labels.size(); ++i) {
      if (rec.labels[i].label_id != 7) continue;
      const double vr = std::fabs(rec.scan.detections[i].range_rate_compensated_mps);
      if (vr < 0.3) ++near_zero;
      if (vr > 0.8) ++moving;
    }
  }
  EXPECT_GT(near_zero, 10);
  EXPECT_GT(moving, 10);
}

TEST(DogmSim, UrbanHasAllFiveClassesStaticStructureAndAMovingEgo) {
  const Loaded& l = dataset("urban");
  std::set<rdogm::ObjectClass> gt_classes, det_classes;
  for (const auto& g : l.gt) {
    rdogm::ObjectClass c;
    if (rdogm::objectClassFromLabelId(g.label_id, c)) gt_classes.insert(c);
  }
  std::size_t statics = 0, total = 0;
  double max_speed = 0, min_speed = 1e9;
  for (const auto& rec : l.scans) {
    max_speed = std::max(max_speed, rec.scan.ego.vx_mps);
    min_speed = std::min(min_speed, rec.scan.ego.vx_mps);
    for (const auto& lab : rec.labels) {
      rdogm::ObjectClass c;
      if (rdogm::objectClassFromLabelId(lab.label_id, c)) det_classes.insert(c);
      statics += lab.label_id == 11;
      ++total;
    }
  }
  EXPECT_EQ(gt_classes.size(), 5u);
  EXPECT_EQ(det_classes.size(), 5u);
  EXPECT_GT(statics, total / 3);
  EXPECT_GT(max_speed, 6.0);
  EXPECT_LT(min_speed, 4.0);
  EXPECT_GT(l.scans.size() / 5 / 30.0, 15.0);  // five sensors, 30 s, 18–20 Hz each
}

TEST(DogmSim, SameSeedGivesIdenticalBytesOtherSeedDiffers) {
  expectSameSeedSameBytes("--scenario urban --duration 4", "det");
}

TEST(DogmSim, RadarScenesSensorSetUsesTheRealMountingsAt13Hz) {
  const fs::path out = tempRoot() / "rs_set";
  const auto r = runSim("--scenario crossing_vehicle --sensors radarscenes --duration 4 --out " +
                        out.string());
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto ds = rs::Dataset::open(out.string());
  ASSERT_EQ(ds.sensors().size(), 4u);
  EXPECT_DOUBLE_EQ(ds.sensors()[0].x_m, 3.663);
  EXPECT_DOUBLE_EQ(ds.sensors()[0].yaw_rad, -1.48418552);
  EXPECT_DOUBLE_EQ(ds.sensors()[1].yaw_rad, -0.436185662);
  EXPECT_DOUBLE_EQ(ds.sensors()[3].y_m, 0.873);
  EXPECT_NEAR(ds.sensors()[0].fov_half_rad, 70.0 * M_PI / 180.0, 1e-9);
  // Scans per sensor from scenes.json (includes scans that saw nothing): about 13.5 Hz each.
  std::ifstream in(out / "sequence_1" / "scenes.json");
  const auto scenes = nlohmann::json::parse(in);
  std::map<int, int> per_sensor;
  for (const auto& [ts, scene] : scenes["scenes"].items())
    ++per_sensor[scene["sensor_id"].get<int>()];
  ASSERT_EQ(per_sensor.size(), 4u);
  for (const auto& [id, n] : per_sensor) EXPECT_NEAR(n / 4.0, 13.5, 0.6) << "sensor " << id;
}

TEST(DogmSim, BadArgumentsExit2WithOneLineAndWriteNothing) {
  const fs::path out = tempRoot() / "refused";
  for (const std::string& args :
       {std::string("--scenario nope --out ") + out.string(), std::string("--out ") + out.string(),
        std::string("--scenario urban --sensors lidar --out ") + out.string(),
        std::string("--scenario urban --duration abc --out ") + out.string(),
        std::string("--scenario urban --config /nonexistent.yaml --out ") + out.string()}) {
    const auto r = runSim(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
    EXPECT_EQ(r.stderr_text.rfind("dogm_sim: ", 0), 0u) << r.stderr_text;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const auto r = runSim("--scenario urban --duration 1 --out /proc/forbidden/dataset");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  // Nothing half-written next to the target either.
  for (const auto& e : fs::directory_iterator(tempRoot())) {
    EXPECT_EQ(e.path().filename().string().find(".refused"), std::string::npos);
  }
  EXPECT_EQ(runSim("--help").exit_code, 0);
}

// ---- The scattering model (--radar-model scattering) ----

namespace {

const char* kScattering = "scattering";

/// 64-bit FNV-1a over everything a dataset delivers: the text files and every detection, label
/// and ego value read back (independent of the HDF5 library's byte layout).
class Fnv {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ c[i]) * 1099511628211ull;
  }
  void str(const std::string& v) { bytes(v.data(), v.size()); }
  template <typename T>
  void num(T v) {
    bytes(&v, sizeof v);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

std::uint64_t datasetHash(const fs::path& dir) {
  Fnv f;
  for (const char* name :
       {"sensors.json", "sequences.json", "sequence_1/scenes.json", "sequence_1/objects_gt.csv"}) {
    f.str(readBytes(dir / name));
  }
  const auto ds = rs::Dataset::open(dir.string());
  auto reader = rs::SequenceReader::open(ds, "sequence_1");
  rs::ScanRecord rec;
  while (reader.next(rec)) {
    f.num(rec.scan.timestamp_us);
    f.num(rec.scan.sensor.id);
    for (const double v : {rec.scan.ego.x_m, rec.scan.ego.y_m, rec.scan.ego.yaw_rad,
                           rec.scan.ego.vx_mps, rec.scan.ego.yaw_rate_rps}) {
      f.num(v);
    }
    for (std::size_t i = 0; i < rec.scan.detections.size(); ++i) {
      const auto& d = rec.scan.detections[i];
      for (const double v :
           {d.x_m, d.y_m, d.range_m, d.azimuth_rad, d.range_rate_mps, d.range_rate_compensated_mps,
            d.rcs_dbsm, rec.labels[i].x_seq_m, rec.labels[i].y_seq_m}) {
        f.num(v);
      }
      f.num(rec.labels[i].label_id);
      f.str(rec.labels[i].uuid);
      f.str(rec.labels[i].track_id);
    }
  }
  return f.value();
}

rdogm::sim::SensorsConfig shippedSensors() {
  return rdogm::sim::loadSensorsConfig(std::string(RDOGM_CONFIG_DIR) + "/sim/sensors.yaml");
}

/// A radar at the world origin looking along +x (the ego standing at the origin): ±60°, 100 m,
/// noise-free unless `noisy`.
rdogm::sim::SimSensor testSensor(bool noisy = false) {
  rdogm::sim::SimSensor s;
  s.mount.id = 1;
  s.mount.fov_half_rad = 60.0 * M_PI / 180.0;
  s.mount.min_range_m = 0.3;
  s.mount.max_range_m = 100.0;
  s.mount.range_std_m = noisy ? 0.15 : 0.0;
  s.mount.azimuth_std_rad = noisy ? 1.0 * M_PI / 180.0 : 0.0;
  s.mount.range_rate_std_mps = noisy ? 0.1 : 0.0;
  return s;
}

rdogm::sim::Target boxTarget(const rdogm::sim::ObjectProfile& p, double x, double y, double yaw,
                             double speed, const std::string& track = "") {
  rdogm::sim::Target t;
  t.profile = &p;
  t.state.box = {x, y, yaw, p.length_m, p.width_m};
  t.state.vx_mps = speed * std::cos(yaw);
  t.state.vy_mps = speed * std::sin(yaw);
  t.track_id = track;
  return t;
}

/// Signed depth of a point inside a box (> 0 inside, 0 on the outline, < 0 outside).
double insideDepth(const rdogm::sim::Box& b, double x, double y) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const double lx = c * (x - b.cx_m) + s * (y - b.cy_m);
  const double ly = -s * (x - b.cx_m) + c * (y - b.cy_m);
  return std::min(0.5 * b.length_m - std::fabs(lx), 0.5 * b.width_m - std::fabs(ly));
}

}  // namespace

TEST(DogmSimScattering, CrossingVehicleReadsBackConsistently) {
  checkConsistency("crossing_vehicle", kScattering);
}
TEST(DogmSimScattering, CrossingPedestrianReadsBackConsistently) {
  checkConsistency("crossing_pedestrian", kScattering);
}
TEST(DogmSimScattering, UrbanReadsBackConsistently) { checkConsistency("urban", kScattering); }
TEST(DogmSimScattering, SlowPedestrianReadsBackConsistently) {
  checkConsistency("slow_pedestrian", kScattering);
}
TEST(DogmSimScattering, PedestrianSteppingOutReadsBackConsistently) {
  checkConsistency("pedestrian_stepping_out", kScattering);
}
TEST(DogmSimScattering, CyclistDiagonalReadsBackConsistently) {
  checkConsistency("cyclist_diagonal", kScattering);
}
TEST(DogmSimScattering, BusCrossingReadsBackConsistently) {
  checkConsistency("bus_crossing", kScattering);
}
TEST(DogmSimScattering, DriveByReadsBackConsistently) { checkConsistency("drive_by", kScattering); }
TEST(DogmSimScattering, EgoTurningReadsBackConsistently) {
  checkConsistency("ego_turning", kScattering);
}
TEST(DogmSimScattering, StopAndGoReadsBackConsistently) {
  checkConsistency("stop_and_go", kScattering);
}

TEST(DogmSimScattering, EveryShippedScenarioRunsWithEverySensorSetAndNamesTheModel) {
  for (const std::string& name : rdogm::sim::shippedScenarios(RDOGM_CONFIG_DIR)) {
    for (const auto& [set, n, min_rate_hz] : kSensorSets) {
      SCOPED_TRACE(name + " / " + set);
      const fs::path out = tempRoot() / ("scat_" + name + "_" + set);
      const RunResult r = runSim("--scenario " + name + " --sensors " + set +
                                 " --radar-model scattering --duration 1 --out " + out.string());
      ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
      const auto ds = rs::Dataset::open(out.string());
      EXPECT_EQ(ds.sensors().size(), n);
      auto reader = rs::SequenceReader::open(ds, "sequence_1");
      // Every radar at its rate for 1 s; without the outline model's uniform clutter a radar that
      // looks at nothing has empty scans (about half of them: no clutter clump, e^−0.7).
      EXPECT_GT(static_cast<double>(reader.numScenes()), min_rate_hz * n);
      EXPECT_GT(static_cast<double>(reader.scanTimestamps().size()), 0.4 * min_rate_hz * n);
      std::ifstream in(out / "sensors.json");
      const auto j = nlohmann::json::parse(in);
      for (const auto& [key, sensor] : j.items())
        EXPECT_EQ(sensor.value("radar_model", ""), kScattering);
    }
  }
}

TEST(DogmSimScattering, AShareOfAVehiclesCentresLiesInsideItsBoxAndWheelsSpreadTheDoppler) {
  // A car 15 m ahead driving straight away at 8 m/s, a noise-free radar: outline points lie on
  // the box (depth 0), inside_fraction (0.3) of the centres inside it, wheel_fraction (0.6) of
  // those at the sensor-side wheel houses (centre 0.765 m off the axis with σ 0.15 m in a 0.9 m
  // half width: about 18 % are clamped onto the outline). So about 0.3 · (1 − 0.6 · 0.18) ≈ 0.27
  // of the detections lie strictly inside. Wheel points move at U(0, 2) × 8 m/s along the
  // heading: 0.18 · (1 − 1/8) ≈ 0.16 of the detections are more than 1 m/s off the body's range
  // rate, the others (micro-Doppler σ 0.15 m/s) practically never.
  const auto cfg = shippedSensors();
  const auto& car = cfg.profile("car");
  auto no_clutter = cfg;
  no_clutter.scattering.clutter.clumps_per_scan = 0.0;
  const rdogm::sim::ScatteringRadarModel quiet(no_clutter);
  const rdogm::sim::RadarModel outline(cfg.radar);
  const auto sensor = testSensor();
  const rdogm::EgoState ego;
  const std::vector<rdogm::sim::Target> targets{
      boxTarget(car, 15.0, 0.5, 0.0, 8.0, std::string(32, 'a'))};
  rdogm::sim::Rng rng(5);
  std::size_t n = 0, inside = 0, off_doppler = 0, outline_inside = 0, outline_n = 0;
  double spread_sum = 0.0;
  int spread_scans = 0;
  for (int k = 0; k < 3000; ++k) {
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    int in_scan = 0;
    for (const auto& r : quiet.scan(sensor, ego, targets, rng)) {
      ASSERT_EQ(r.label_id, 0);
      const double depth = insideDepth(targets[0].state.box, r.x_seq_m, r.y_seq_m);
      EXPECT_GT(depth, -1e-6);
      ++n;
      inside += depth > 1e-6;
      const double radial = 8.0 * std::cos(r.azimuth_sc_rad);
      off_doppler += std::fabs(r.vr_mps - radial) > 1.0;
      xmin = std::min(xmin, r.x_seq_m);
      xmax = std::max(xmax, r.x_seq_m);
      ymin = std::min(ymin, r.y_seq_m);
      ymax = std::max(ymax, r.y_seq_m);
      ++in_scan;
    }
    if (in_scan >= 3) {
      spread_sum += std::hypot(xmax - xmin, ymax - ymin);
      ++spread_scans;
    }
    for (const auto& r : outline.scan(sensor, ego, targets, rng)) {
      if (r.label_id != 0) continue;
      ++outline_n;
      outline_inside += insideDepth(targets[0].state.box, r.x_seq_m, r.y_seq_m) > 1e-6;
    }
  }
  ASSERT_GT(n, 10000u);
  const double inside_share = static_cast<double>(inside) / n;
  EXPECT_GT(inside_share, 0.22);
  EXPECT_LT(inside_share, 0.32);
  const double off_share = static_cast<double>(off_doppler) / n;
  EXPECT_GT(off_share, 0.12);
  EXPECT_LT(off_share, 0.20);
  // Several centres per scan, spread over the car (its rear face is 1.8 m wide).
  ASSERT_GT(spread_scans, 1500);
  EXPECT_GT(spread_sum / spread_scans, 1.0);
  // The outline model puts every point on the outline.
  ASSERT_GT(outline_n, 5000u);
  EXPECT_EQ(outline_inside, 0u);
}

TEST(DogmSimScattering, DetectionProbabilityFallsWithRangeAsSwerlingI) {
  // A pole (one scattering centre per scan, 5 dBsm from every aspect) ahead of a 100 m radar:
  // detections per scan = P_fa^(1/(1+SNR)) with SNR = SNR_ref · 10^((5 − 10)/10) · (100 m / R)⁴
  // and SNR_ref = ln P_fa / ln P_ref − 1 (P_fa 1e-6, P_ref 0.5 at the reference 10 dBsm, 100 m).
  auto cfg = shippedSensors();
  cfg.scattering.clutter.clumps_per_scan = 0.0;
  const rdogm::sim::ScatteringRadarModel model(cfg);
  const auto& pole = cfg.profile("pole");
  const auto& sc = cfg.scattering;
  const double snr_ref =
      std::log(sc.false_alarm_probability) / std::log(sc.reference_detection_probability) - 1.0;
  const auto sensor = testSensor();
  const rdogm::EgoState ego;
  rdogm::sim::Rng rng(9);
  std::vector<double> measured;
  for (const double range : {20.0, 50.0, 70.0, 85.0, 95.0}) {
    const std::vector<rdogm::sim::Target> targets{boxTarget(pole, range + 0.1, 0.0, 0.0, 0.0)};
    const int scans = 4000;
    std::size_t count = 0;
    for (int k = 0; k < scans; ++k) count += model.scan(sensor, ego, targets, rng).size();
    const double mean = static_cast<double>(count) / scans;
    const double snr = snr_ref * std::pow(10.0, (5.0 - sc.reference_rcs_dbsm) / 10.0) *
                       std::pow(sensor.mount.max_range_m / range, 4.0);
    const double pd = std::pow(sc.false_alarm_probability, 1.0 / (1.0 + snr));
    SCOPED_TRACE(range);
    EXPECT_NEAR(mean, pd, 4.0 * std::sqrt(pd / scans) + 0.01);  // Poisson(1) thinned by P_d
    measured.push_back(mean);
  }
  // Smooth, monotone fall: near ≈ 1, far well below, nothing beyond the range.
  EXPECT_GT(measured.front(), 0.95);
  EXPECT_LT(measured.back(), 0.25);
  for (std::size_t i = 1; i < measured.size(); ++i) EXPECT_LT(measured[i], measured[i - 1]);
  const std::vector<rdogm::sim::Target> beyond{boxTarget(pole, 101.0, 0.0, 0.0, 0.0)};
  for (int k = 0; k < 200; ++k) EXPECT_TRUE(model.scan(sensor, ego, beyond, rng).empty());
}

TEST(DogmSimScattering, VehicleRcsHasFrontRearAndSideLobes) {
  const auto cfg = shippedSensors();
  const auto& k = cfg.scattering.classes.at("car");
  EXPECT_NEAR(rdogm::sim::scatteringRcsDbsm(k, 0.0), k.rcs_front_dbsm, 1e-9);
  EXPECT_NEAR(rdogm::sim::scatteringRcsDbsm(k, M_PI), k.rcs_rear_dbsm, 1e-9);
  EXPECT_NEAR(rdogm::sim::scatteringRcsDbsm(k, 0.5 * M_PI), k.rcs_side_dbsm, 1e-9);
  EXPECT_NEAR(rdogm::sim::scatteringRcsDbsm(k, -0.5 * M_PI), k.rcs_side_dbsm, 1e-9);
  EXPECT_NEAR(rdogm::sim::scatteringRcsDbsm(k, 0.25 * M_PI), k.rcs_oblique_dbsm, 0.1);
  EXPECT_GT(k.rcs_side_dbsm, k.rcs_oblique_dbsm + 5.0);
  // A car seen obliquely (45°) is detected less often than broadside at the same range.
  auto quiet = cfg;
  quiet.scattering.clutter.clumps_per_scan = 0.0;
  const rdogm::sim::ScatteringRadarModel model(quiet);
  const auto sensor = testSensor();
  const rdogm::EgoState ego;
  rdogm::sim::Rng rng(3);
  std::map<double, double> per_scan;
  for (const double yaw : {0.5 * M_PI, 0.25 * M_PI}) {
    const std::vector<rdogm::sim::Target> t{boxTarget(cfg.profile("car"), 80.0, 0.0, yaw, 0.0)};
    std::size_t count = 0;
    for (int s = 0; s < 3000; ++s) count += model.scan(sensor, ego, t, rng).size();
    per_scan[yaw] = count / 3000.0;
  }
  EXPECT_GT(per_scan[0.5 * M_PI], 1.5 * per_scan[0.25 * M_PI]);
}

TEST(DogmSimScattering, MultipathGhostsSitAtTheMirrorImageWithItsRangeRate) {
  // A facade along y at x = 30 m (face at 29.85 m), a car at (15, 5) driving at 8 m/s with heading
  // 30°, the radar at the origin: ghosts (label 10, no track) lie on the car's mirror image
  // across the face (x → 59.7 − x) and read the range rate of the mirror image, whose velocity is
  // (−vx, vy) — about 2 · 0.99 · 6.9 m/s away from the car's own.
  auto cfg = shippedSensors();
  cfg.scattering.clutter.clumps_per_scan = 0.0;
  const rdogm::sim::ScatteringRadarModel model(cfg);
  const auto sensor = testSensor();
  const rdogm::EgoState ego;
  const auto& wall_p = cfg.profile("wall");
  rdogm::sim::Target wall = boxTarget(wall_p, 30.0, 0.0, 0.5 * M_PI, 0.0);
  wall.state.box.length_m = 60.0;
  wall.state.box.width_m = 0.3;
  const double yaw = 30.0 * M_PI / 180.0, speed = 8.0;
  const auto car = boxTarget(cfg.profile("car"), 15.0, 5.0, yaw, speed, std::string(32, 'b'));
  const double vx = speed * std::cos(yaw), vy = speed * std::sin(yaw);
  rdogm::sim::Box mirror = car.state.box;
  mirror.cx_m = 2.0 * 29.85 - mirror.cx_m;
  mirror.yaw_rad = M_PI - yaw;
  rdogm::sim::Rng rng(17);
  std::size_t ghosts = 0, scans_with_ghost = 0, on_mirror = 0, mirrored_vr = 0, direct_vr = 0;
  const int scans = 2000;
  for (int k = 0; k < scans; ++k) {
    bool any = false;
    for (const auto& r : model.scan(sensor, ego, {wall, car}, rng)) {
      if (r.label_id != cfg.scattering.multipath.label_id) continue;
      EXPECT_TRUE(r.track_id.empty());
      any = true;
      ++ghosts;
      EXPECT_GT(r.x_seq_m, 29.85);  // behind the face
      on_mirror += insideDepth(mirror, r.x_seq_m, r.y_seq_m) > -1e-6;
      const double ux = std::cos(r.azimuth_sc_rad), uy = std::sin(r.azimuth_sc_rad);
      mirrored_vr += std::fabs(r.vr_mps - (ux * -vx + uy * vy)) < 0.6;
      direct_vr += std::fabs(r.vr_mps - (ux * vx + uy * vy)) < 0.6;
    }
    scans_with_ghost += any;
  }
  ASSERT_GT(ghosts, 100u);
  EXPECT_EQ(on_mirror, ghosts);
  EXPECT_GT(mirrored_vr, ghosts * 99 / 100);  // micro-Doppler σ 0.15 m/s: 4σ
  EXPECT_EQ(direct_vr, 0u);
  // With probability_per_scan per scan (0.3) a ghost is attempted; each attempted centre then
  // passes the detection: the share of scans with a ghost is at most that probability.
  const double share = static_cast<double>(scans_with_ghost) / scans;
  EXPECT_LT(share, cfg.scattering.multipath.probability_per_scan + 0.03);
  EXPECT_GT(share, 0.5 * cfg.scattering.multipath.probability_per_scan);
  // No mirror without the reflector, none when the car is behind the facade or standing.
  auto behind = car;
  behind.state.box.cx_m = 45.0;
  auto standing = car;
  standing.track_id.clear();
  const std::vector<std::vector<rdogm::sim::Target>> sets{{car}, {wall, behind}, {wall, standing}};
  for (const auto& set : sets) {
    for (int k = 0; k < 300; ++k) {
      for (const auto& r : model.scan(sensor, ego, set, rng)) EXPECT_NE(r.label_id, 10);
    }
  }
}

TEST(DogmSimScattering, CrossingVehicleGhostsMirrorTheCarAtAFacade) {
  // config/sim/crossing_vehicle.yaml: facades (0.3 m thick) at x = 42 m on both sides of the road
  // and along y = −12 m (ego start frame), the car crossing at x = 22 m. Every ghost lies near
  // the car's mirror image across the face of one of them that looks towards the ego.
  const Loaded& l = dataset("crossing_vehicle", kScattering);
  const auto sc =
      rdogm::sim::loadScenarioConfig(std::string(RDOGM_CONFIG_DIR) + "/sim/crossing_vehicle.yaml");
  const double c = std::cos(sc.world_origin.yaw_rad), s = std::sin(sc.world_origin.yaw_rad);
  const auto toStart = [&](double xs, double ys, double& x, double& y) {
    const double dx = xs - sc.world_origin.x_m, dy = ys - sc.world_origin.y_m;
    x = c * dx + s * dy;
    y = -s * dx + c * dy;
  };
  struct Face {
    double fx, fy, nx, ny;  // a point of the face and its unit normal towards the ego start
  };
  std::vector<Face> faces;
  for (const auto& st : sc.statics) {
    if (st.profile != "wall") continue;
    const double w = st.width_m > 0.0 ? st.width_m : 0.3;
    double nx = -std::sin(st.heading_rad), ny = std::cos(st.heading_rad);
    if (-st.x_m * nx - st.y_m * ny < 0.0) {
      nx = -nx;
      ny = -ny;
    }
    faces.push_back({st.x_m + 0.5 * w * nx, st.y_m + 0.5 * w * ny, nx, ny});
  }
  ASSERT_EQ(faces.size(), 3u);
  std::vector<double> dist;
  for (const auto& rec : l.scans) {
    for (std::size_t i = 0; i < rec.labels.size(); ++i) {
      const auto& lab = rec.labels[i];
      if (lab.label_id != 10) continue;
      EXPECT_TRUE(lab.track_id.empty());
      double x = 0.0, y = 0.0;
      toStart(lab.x_seq_m, lab.y_seq_m, x, y);
      double best = 1e9;
      for (const auto& [key, gt] : l.gt_at) {
        if (key.first != rec.scan.timestamp_us) continue;
        double gx = 0.0, gy = 0.0;
        toStart(gt.x_seq_m, gt.y_seq_m, gx, gy);
        const double yaw = gt.yaw_seq_rad - sc.world_origin.yaw_rad;
        for (const Face& f : faces) {
          const double d = (gx - f.fx) * f.nx + (gy - f.fy) * f.ny;
          double hx = std::cos(yaw), hy = std::sin(yaw);
          const double dh = hx * f.nx + hy * f.ny;
          hx -= 2.0 * dh * f.nx;
          hy -= 2.0 * dh * f.ny;
          rs::GtObject m = gt;
          m.x_seq_m = gx - 2.0 * d * f.nx;
          m.y_seq_m = gy - 2.0 * d * f.ny;
          m.yaw_seq_rad = std::atan2(hy, hx);
          // Behind that face, near the mirror image.
          if ((x - f.fx) * f.nx + (y - f.fy) * f.ny < 1.0)
            best = std::min(best, boxDistance(m, x, y));
        }
      }
      dist.push_back(best);
    }
  }
  ASSERT_GT(dist.size(), 20u);
  std::sort(dist.begin(), dist.end());
  EXPECT_LT(dist[dist.size() / 2], 0.5);
  EXPECT_LT(dist[dist.size() * 9 / 10], 2.0);
}

TEST(DogmSimScattering, ClutterComesInClumps) {
  // Only clutter (no targets): the median nearest-neighbour distance of a scan's clutter points is
  // of the order of the clump spread (σ 0.4 m), far below that of the outline model's uniform
  // clutter over the same sector.
  const auto cfg = shippedSensors();
  const rdogm::sim::ScatteringRadarModel model(cfg);
  const rdogm::sim::RadarModel outline(cfg.radar);
  const auto sensor = testSensor();
  const rdogm::EgoState ego;
  rdogm::sim::Rng rng(23);
  const auto medianNn = [&](auto& m) {
    std::vector<double> nn;
    std::size_t points = 0;
    for (int k = 0; k < 3000; ++k) {
      const auto rows = m.scan(sensor, ego, {}, rng);
      points += rows.size();
      if (rows.size() < 2) continue;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        double best = 1e9;
        for (std::size_t j = 0; j < rows.size(); ++j) {
          if (i != j) {
            best = std::min(best, std::hypot(rows[i].x_seq_m - rows[j].x_seq_m,
                                             rows[i].y_seq_m - rows[j].y_seq_m));
          }
        }
        nn.push_back(best);
      }
    }
    EXPECT_GT(points, 4000u);  // about 2 points per scan in both models
    if (nn.empty()) return 0.0;
    std::sort(nn.begin(), nn.end());
    return nn[nn.size() / 2];
  };
  const double clumped = medianNn(model), uniform = medianNn(outline);
  EXPECT_LT(clumped, 1.0);
  EXPECT_GT(uniform, 10.0);
  EXPECT_LT(clumped, 0.1 * uniform);
  // All clumped clutter is static.
  for (int k = 0; k < 500; ++k) {
    for (const auto& r : model.scan(sensor, ego, {}, rng)) {
      EXPECT_EQ(r.label_id, 11);
      EXPECT_NEAR(r.vr_mps, 0.0, 1e-9);
    }
  }
}

TEST(DogmSimScattering, SameSeedIdenticalBytesOtherSeedAndModelDiffer) {
  const fs::path a =
      expectSameSeedSameBytes("--scenario urban --radar-model scattering --duration 4", "sdet");
  // The same world and ground truth as the outline model, other detections.
  const fs::path o = tempRoot() / "sdet_outline";
  ASSERT_EQ(runSim("--scenario urban --duration 4 --seed 3 --out " + o.string()).exit_code, 0);
  EXPECT_TRUE(readBytes(a / "sequence_1/objects_gt.csv") ==
              readBytes(o / "sequence_1/objects_gt.csv"));
  EXPECT_FALSE(readBytes(a / "sequence_1/radar_data.h5") ==
               readBytes(o / "sequence_1/radar_data.h5"));
}

TEST(DogmSimScattering, DefaultModelIsTheOutlineModelUnchanged) {
  // The default run, the explicit --radar-model outline run and the checksum of the outline
  // model's output as it was before the scattering model existed (crossing_vehicle, 3 s, seed 5,
  // paper set: every text file and every value read back) all agree; sensors.json names no model.
  const fs::path d = tempRoot() / "default_model", o = tempRoot() / "outline_model";
  ASSERT_EQ(
      runSim("--scenario crossing_vehicle --duration 3 --seed 5 --out " + d.string()).exit_code, 0);
  ASSERT_EQ(
      runSim("--scenario crossing_vehicle --duration 3 --seed 5 --radar-model outline --out " +
             o.string())
          .exit_code,
      0);
  for (const char* f : {"sensors.json", "sequences.json", "sequence_1/radar_data.h5",
                        "sequence_1/scenes.json", "sequence_1/objects_gt.csv"}) {
    EXPECT_TRUE(readBytes(d / f) == readBytes(o / f)) << f;
  }
  EXPECT_EQ(readBytes(d / "sensors.json").find("radar_model"), std::string::npos);
  EXPECT_EQ(datasetHash(d), 0xfebd0de79c184db3ull) << std::hex << datasetHash(d);
}

TEST(DogmSimScattering, ModelNameAndConfigAreCheckedStrictly) {
  const fs::path out = tempRoot() / "refused_model";
  // An unknown model: exit 2, one line naming it, nothing written.
  auto r = runSim("--scenario urban --radar-model raytrace --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.rfind("dogm_sim: ", 0), 0u) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("'raytrace'"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(out));
  // A sensors config without the scattering_model section runs the outline model only.
  const std::string shipped = readBytes(fs::path(RDOGM_CONFIG_DIR) / "sim" / "sensors.yaml");
  const std::size_t cut = shipped.find("\nscattering_model:");
  ASSERT_NE(cut, std::string::npos);
  const fs::path bare = tempRoot() / "sensors_without_scattering.yaml";
  std::ofstream(bare) << shipped.substr(0, cut + 1);
  r = runSim("--scenario urban --sensors-config " + bare.string() +
             " --radar-model scattering --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("scattering_model"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(runSim("--scenario urban --duration 1 --sensors-config " + bare.string() + " --out " +
                   out.string())
                .exit_code,
            0);
  // Unknown keys, bad values and a profile without a class are refused naming the key.
  const auto refused = [&](const std::string& from, const std::string& to) {
    std::string text = shipped;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path p = tempRoot() / "sensors_bad.yaml";
    std::ofstream(p) << text;
    try {
      rdogm::sim::loadSensorsConfig(p.string());
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(
      refused("  false_alarm_probability: 1.0e-6", "  false_alarm_probability: 1.0e-6\n  bogus: 1")
          .find("scattering_model.bogus"),
      std::string::npos);
  EXPECT_NE(refused("  false_alarm_probability: 1.0e-6", "  false_alarm_probability: 1.5")
                .find("scattering_model.false_alarm_probability"),
            std::string::npos);
  EXPECT_NE(refused("reflection_loss_db: 6.0", "reflection_loss_db: -1")
                .find("scattering_model.multipath.reflection_loss_db"),
            std::string::npos);
  EXPECT_NE(refused("reflector_profiles: [wall]", "reflector_profiles: [glass]")
                .find("scattering_model.multipath.reflector_profiles"),
            std::string::npos);
  EXPECT_NE(refused("    pole:             {rcs_front_dbsm: 5.0",
                    "    polex:            {rcs_front_dbsm: 5.0")
                .find("scattering_model.classes"),
            std::string::npos);
  EXPECT_NE(refused("inside_fraction: 0.3,", "inside_fraction: 1.5,")
                .find("scattering_model.classes.car.inside_fraction"),
            std::string::npos);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  std::error_code ec;
  fs::remove_all(tempRoot(), ec);
  return rc;
}
