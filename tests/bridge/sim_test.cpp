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
#include "rdogm/sim/sim_config.hpp"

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

// Everything read back from one simulated dataset.
struct Loaded {
  std::vector<rs::ScanRecord> scans;
  rs::ReadStats stats;
  std::size_t num_scenes = 0;
  std::vector<rs::GtObject> gt;
  std::map<std::pair<std::int64_t, std::string>, rs::GtObject> gt_at;  // (timestamp, track)
  std::vector<rdogm::SensorMount> sensors;
};

const Loaded& dataset(const std::string& scenario) {
  static std::map<std::string, Loaded> cache;
  auto it = cache.find(scenario);
  if (it != cache.end()) return it->second;
  const fs::path out = tempRoot() / scenario;
  const RunResult r = runSim("--scenario " + scenario + " --seed 7 --out " + out.string());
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
  return cache.emplace(scenario, std::move(l)).first->second;
}

double boxDistance(const rs::GtObject& g, double x, double y) {
  const double c = std::cos(g.yaw_seq_rad), s = std::sin(g.yaw_seq_rad);
  const double lx = c * (x - g.x_seq_m) + s * (y - g.y_seq_m);
  const double ly = -s * (x - g.x_seq_m) + c * (y - g.y_seq_m);
  return std::hypot(std::max(0.0, std::fabs(lx) - 0.5 * g.length_m),
                    std::max(0.0, std::fabs(ly) - 0.5 * g.width_m));
}

void checkConsistency(const std::string& scenario) {
  SCOPED_TRACE(scenario);
  const Loaded& l = dataset(scenario);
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
  // Object points lie on their ground-truth outline (up to measurement noise).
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

TEST(DogmSim, EveryShippedScenarioRunsWithEverySensorSet) {
  const std::vector<std::string> names = rdogm::sim::shippedScenarios(RDOGM_CONFIG_DIR);
  const std::vector<std::string> expected{
      "bus_crossing", "crossing_pedestrian",     "crossing_vehicle", "cyclist_diagonal", "drive_by",
      "ego_turning",  "pedestrian_stepping_out", "slow_pedestrian",  "stop_and_go",      "urban"};
  EXPECT_EQ(names, expected);
  const std::map<std::string, std::size_t> sensors_of{
      {"paper", 5}, {"radarscenes", 4}, {"ars408", 5}};
  for (const std::string& name : names) {
    for (const auto& [set, n] : sensors_of) {
      SCOPED_TRACE(name + " / " + set);
      const fs::path out = tempRoot() / ("all_" + name + "_" + set);
      const RunResult r = runSim("--scenario " + name + " --sensors " + set +
                                 " --duration 1 --out " + out.string());
      ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
      const auto ds = rs::Dataset::open(out.string());
      EXPECT_EQ(ds.sensors().size(), n);
      auto reader = rs::SequenceReader::open(ds, "sequence_1");
      EXPECT_GT(reader.scanTimestamps().size(), 10u * n);  // every radar at 13-20 Hz for 1 s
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
  const fs::path a = tempRoot() / "det_a", b = tempRoot() / "det_b", c = tempRoot() / "det_c";
  for (const auto& [dir, seed] : {std::pair{a, 3}, std::pair{b, 3}, std::pair{c, 4}}) {
    const auto r = runSim("--scenario urban --duration 4 --seed " + std::to_string(seed) +
                          " --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  }
  for (const char* f : {"sensors.json", "sequences.json", "sequence_1/radar_data.h5",
                        "sequence_1/scenes.json", "sequence_1/objects_gt.csv"}) {
    const std::string sa = readBytes(a / f);
    EXPECT_FALSE(sa.empty()) << f;
    EXPECT_TRUE(sa == readBytes(b / f)) << f << " differs between two runs with the same seed";
  }
  EXPECT_FALSE(readBytes(a / "sequence_1/radar_data.h5") ==
               readBytes(c / "sequence_1/radar_data.h5"));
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

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  std::error_code ec;
  fs::remove_all(tempRoot(), ec);
  return rc;
}
