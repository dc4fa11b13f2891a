// The nuScenes scene reader: a small nuScenes root written by the test (two radars, three samples,
// with and without sweeps, a moving and a parked car) checked value by value, every refusal, the
// category mapping, the conversion to the RadarScenes layout, and the real scene-0916 where it is
// present.
#include "rdogm/dataset/nuscenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "../common/nuscenes_root.hpp"
#include "../common/process.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/format_error.hpp"
#include "rdogm/radarscenes/geometry.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"

namespace fs = std::filesystem;
namespace ds = rdogm::dataset;
namespace rs = rdogm::radarscenes;

namespace {

using namespace rdogm::test;  // the synthetic root: tests/common/nuscenes_root.hpp
using WrittenRoot = rdogm::test::WrittenNuScenesRoot;

constexpr double kTol = 1e-4;

/// Sensor id of a channel: its position in nuScenesRadarChannels(), from 1.
int sensorIdOf(const std::string& channel) {
  const auto& all = ds::nuScenesRadarChannels();
  const auto it = std::find(all.begin(), all.end(), channel);
  EXPECT_NE(it, all.end()) << channel;
  return static_cast<int>(it - all.begin()) + 1;
}

std::vector<rs::ScanRecord> readAll(ds::NuScenesScene& scene) {
  std::vector<rs::ScanRecord> out;
  rs::ScanRecord rec;
  while (scene.next(rec)) out.push_back(rec);
  return out;
}

std::vector<std::int64_t> timestampsOf(const std::vector<ScanSpec>& scans) {
  std::vector<std::int64_t> out;
  for (const ScanSpec& s : scans) out.push_back(s.t_us);
  return out;
}

/// One delivered scan against what the test wrote: mounting, ego state, then every detection
/// (range, azimuth, vehicle-frame position, raw and compensated radial speed, rcs) and its label.
void expectScan(const rs::ScanRecord& rec, const ScanSpec& spec,
                const std::vector<PointSpec>& points) {
  SCOPED_TRACE(spec.token);
  const Radar& r = radars()[spec.radar];
  const rdogm::RadarScanData& scan = rec.scan;
  EXPECT_EQ(scan.timestamp_us, spec.t_us);
  EXPECT_EQ(scan.sensor.id, sensorIdOf(r.channel));
  EXPECT_NEAR(scan.sensor.x_m, r.x_m, 1e-9);
  EXPECT_NEAR(scan.sensor.y_m, r.y_m, 1e-9);
  EXPECT_NEAR(scan.sensor.yaw_rad, r.yaw_rad, 1e-9);
  EXPECT_NEAR(scan.ego.x_m, egoX(spec.t_us), kTol);
  EXPECT_NEAR(scan.ego.y_m, kEgoY, kTol);
  EXPECT_NEAR(scan.ego.yaw_rad, 0.0, kTol);
  EXPECT_NEAR(scan.ego.vx_mps, kEgoSpeed, kTol);
  EXPECT_NEAR(scan.ego.yaw_rate_rps, 0.0, kTol);
  ASSERT_EQ(scan.detections.size(), points.size());
  ASSERT_EQ(rec.labels.size(), points.size());
  const double c = std::cos(r.yaw_rad);
  const double s = std::sin(r.yaw_rad);
  for (std::size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const PointSpec& p = points[i];
    const double x = p.x_m;
    const double y = p.y_m;
    const double range = std::hypot(x, y);
    const rdogm::Detection& d = scan.detections[i];
    EXPECT_NEAR(d.range_m, range, kTol);
    EXPECT_NEAR(d.azimuth_rad, std::atan2(y, x), kTol);
    EXPECT_NEAR(d.x_m, r.x_m + c * x - s * y, kTol);
    EXPECT_NEAR(d.y_m, r.y_m + s * x + c * y, kTol);
    EXPECT_NEAR(d.range_rate_mps, (x * p.vx_mps + y * p.vy_mps) / range, kTol);
    EXPECT_NEAR(d.range_rate_compensated_mps, (x * p.vx_comp_mps + y * p.vy_comp_mps) / range,
                kTol);
    EXPECT_NEAR(d.rcs_dbsm, p.rcs_dbsm, kTol);
    EXPECT_EQ(rec.labels[i].track_id, p.track_id);
    EXPECT_EQ(rec.labels[i].label_id, p.label_id);
  }
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const rs::FormatError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(NuScenesScene, ChannelsAreTheFiveRadars) {
  const auto& channels = ds::nuScenesRadarChannels();
  EXPECT_EQ(channels.size(), 5u);
  for (const char* c : {"RADAR_FRONT", "RADAR_FRONT_LEFT", "RADAR_FRONT_RIGHT", "RADAR_BACK_LEFT",
                        "RADAR_BACK_RIGHT"}) {
    EXPECT_NE(std::find(channels.begin(), channels.end(), c), channels.end()) << c;
  }
}

TEST(NuScenesScene, KeyFramesOfBothRadarsAreListedInTimeOrder) {
  WrittenRoot w(false);
  w.write();
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  EXPECT_EQ(scene.name(), kSceneName);
  EXPECT_FALSE(scene.sweeps());
  const std::vector<std::int64_t> expected = {kT0Us + 200000, kT0Us + 250000,  kT0Us + 700000,
                                              kT0Us + 750000, kT0Us + 1200000, kT0Us + 1250000};
  EXPECT_EQ(scene.scanTimestamps(), expected);  // exact: no precision lost in the JSON numbers
  EXPECT_EQ(scene.scanTimestamps(), timestampsOf(w.mini.keyFrames()));

  // One mount per channel present, from calibrated_sensor (translation, yaw of the quaternion).
  ASSERT_EQ(scene.sensors().size(), 2u);
  for (const Radar& r : radars()) {
    SCOPED_TRACE(r.channel);
    const int id = sensorIdOf(r.channel);
    EXPECT_EQ(scene.channelOf(id), r.channel);
    const auto it = std::find_if(scene.sensors().begin(), scene.sensors().end(),
                                 [&](const rdogm::SensorMount& m) { return m.id == id; });
    ASSERT_NE(it, scene.sensors().end());
    EXPECT_NEAR(it->x_m, r.x_m, 1e-9);
    EXPECT_NEAR(it->y_m, r.y_m, 1e-9);
    EXPECT_NEAR(it->yaw_rad, r.yaw_rad, 1e-9);
  }
  EXPECT_EQ(scene.channelOf(99), "");

  // Odometry: the ego poses (global frame) over the scans' span, 5 m/s from the pose sequence.
  const auto& odo = scene.odometry();
  ASSERT_FALSE(odo.empty());
  EXPECT_LE(odo.front().timestamp_us, expected.front());
  EXPECT_GE(odo.back().timestamp_us, expected.back());
  for (std::size_t k = 0; k < odo.size(); ++k) {
    SCOPED_TRACE("pose at " + std::to_string(odo[k].timestamp_us));
    if (k > 0) {
      EXPECT_GT(odo[k].timestamp_us, odo[k - 1].timestamp_us);
    }
    EXPECT_EQ((odo[k].timestamp_us - kT0Us) % kPoseStepUs, 0);  // a written pose's time
    EXPECT_NEAR(odo[k].x_seq_m, egoX(odo[k].timestamp_us), 1e-9);
    EXPECT_NEAR(odo[k].y_seq_m, kEgoY, 1e-9);
    EXPECT_NEAR(odo[k].yaw_seq_rad, 0.0, 1e-9);
    EXPECT_NEAR(odo[k].vx_mps, kEgoSpeed, 1e-6);
    EXPECT_NEAR(odo[k].yaw_rate_rps, 0.0, 1e-6);
  }
}

TEST(NuScenesScene, DetectionsEgoAndLabelsMatchTheFilesValueByValue) {
  WrittenRoot w(false);
  w.write();
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  const std::vector<rs::ScanRecord> records = readAll(scene);
  const std::vector<ScanSpec> keys = w.mini.keyFrames();
  ASSERT_EQ(records.size(), keys.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    expectScan(records[k], keys[k], w.mini.keptPoints(keys[k]));
  }
  const ds::NuScenesStats& st = scene.stats();
  EXPECT_EQ(st.scans, 6u);
  EXPECT_EQ(st.detections, 3u * 4u + 3u * 2u);
  EXPECT_EQ(st.labelled_points, 3u * 2u);  // two points in the moving box per front scan
  EXPECT_EQ(st.empty_scans, 0u);
  EXPECT_EQ(st.pose_not_covered, 0u);
  EXPECT_EQ(st.time_backwards, 0u);
}

TEST(NuScenesScene, MarginDecidesWhetherAPointBesideTheMovingBoxBelongsToIt) {
  WrittenRoot w(false);
  w.write();
  // The point 0.15 m beside the box (index 1) and the one 1 m beside it (index 2): with no margin
  // neither belongs to the car; with a 1.1 m margin both do.
  ds::NuScenesOptions tight;
  tight.box_margin_m = 0.0;
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName, tight);
  for (const rs::ScanRecord& rec : readAll(scene)) {
    if (rec.scan.sensor.id != sensorIdOf("RADAR_FRONT")) continue;
    ASSERT_EQ(rec.labels.size(), 4u);
    EXPECT_EQ(rec.labels[0].track_id, kMovingToken);
    EXPECT_EQ(rec.labels[1].track_id, "");
    EXPECT_EQ(rec.labels[1].label_id, 11);
    EXPECT_EQ(rec.labels[2].track_id, "");
  }
  EXPECT_EQ(scene.stats().labelled_points, 3u);

  ds::NuScenesOptions wide;
  wide.box_margin_m = 1.1;
  ds::NuScenesScene wide_scene = ds::NuScenesScene::open(w.str(), kSceneName, wide);
  for (const rs::ScanRecord& rec : readAll(wide_scene)) {
    if (rec.scan.sensor.id != sensorIdOf("RADAR_FRONT")) continue;
    ASSERT_EQ(rec.labels.size(), 4u);
    EXPECT_EQ(rec.labels[1].track_id, kMovingToken);
    EXPECT_EQ(rec.labels[2].track_id, kMovingToken);
    EXPECT_EQ(rec.labels[2].label_id, 0);
    EXPECT_EQ(rec.labels[3].track_id, "");
  }
  EXPECT_EQ(wide_scene.stats().labelled_points, 9u);
}

TEST(NuScenesScene, MovingBoxesAreInterpolatedBetweenAnnotations) {
  WrittenRoot w(false);
  w.write();
  const ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);

  // Halfway between the first two samples: the centre is halfway too; the parked car is absent.
  const std::vector<ds::NuScenesBox> boxes = scene.movingBoxesAt(kSample0Us + 250000);
  ASSERT_EQ(boxes.size(), 1u);
  const ds::NuScenesBox& b = boxes[0];
  EXPECT_EQ(b.instance, kMovingToken);
  EXPECT_EQ(b.category, "vehicle.car");
  EXPECT_EQ(b.label_id, 0);
  EXPECT_NEAR(b.x_m, 122.0, 1e-6);
  EXPECT_NEAR(b.y_m, kCarY, 1e-6);
  EXPECT_NEAR(b.z_m, kBoxZ, 1e-6);
  EXPECT_NEAR(b.length_m, kBoxLength, 1e-9);  // nuScenes size is [width, length, height]
  EXPECT_NEAR(b.width_m, kBoxWidth, 1e-9);
  EXPECT_NEAR(b.height_m, kBoxHeight, 1e-9);
  EXPECT_NEAR(b.yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(b.vx_mps, kCarSpeed, 1e-3);
  EXPECT_NEAR(b.vy_mps, 0.0, 1e-3);

  // 0.1 s after the second sample.
  const std::vector<ds::NuScenesBox> later = scene.movingBoxesAt(sampleUs(1) + 100000);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_NEAR(later[0].x_m, 124.8, 1e-6);

  // Exactly at the last annotation: there; after it or before the first: nothing.
  const std::vector<ds::NuScenesBox> last = scene.movingBoxesAt(sampleUs(2));
  ASSERT_EQ(last.size(), 1u);
  EXPECT_NEAR(last[0].x_m, 128.0, 1e-6);
  EXPECT_TRUE(scene.movingBoxesAt(sampleUs(2) + 100000).empty());
  EXPECT_TRUE(scene.movingBoxesAt(kSample0Us - 100000).empty());
}

TEST(NuScenesScene, ABoxLabelledMovingThatStandsIsStatic) {
  // The parked car labelled vehicle.moving (as nuScenes annotators label a vehicle standing in
  // traffic): its centre does not move, so it is static by default, and moving with the attribute
  // alone (standing_speed_mps 0).
  WrittenRoot w(false);
  for (auto& a : w.mini.tables["sample_annotation"]) {
    if (a["instance_token"] == kParkedToken) a["attribute_tokens"] = {"attr_moving"};
  }
  w.write();
  const auto parkedLabels = [](ds::NuScenesScene& scene) {
    std::size_t n = 0;
    for (const rs::ScanRecord& rec : readAll(scene)) {
      for (const auto& l : rec.labels) n += l.track_id == kParkedToken ? 1 : 0;
    }
    return n;
  };

  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  const std::vector<ds::NuScenesBox> boxes = scene.movingBoxesAt(kSample0Us + 250000);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].instance, kMovingToken);
  EXPECT_EQ(parkedLabels(scene), 0u);
  EXPECT_EQ(scene.stats().standing_annotations, 3u);
  EXPECT_EQ(scene.stats().labelled_points, 3u * 2u);

  ds::NuScenesOptions attribute_alone;
  attribute_alone.standing_speed_mps = 0.0;
  ds::NuScenesScene by_attribute = ds::NuScenesScene::open(w.str(), kSceneName, attribute_alone);
  EXPECT_EQ(by_attribute.movingBoxesAt(kSample0Us + 250000).size(), 2u);
  // Its point in the RADAR_BACK_LEFT scans 50 ms after the first two samples (the third is after
  // the last annotation).
  EXPECT_EQ(parkedLabels(by_attribute), 2u);
  EXPECT_EQ(by_attribute.stats().standing_annotations, 0u);

  // The threshold is a speed: above the moving car's 8 m/s, it stands too.
  ds::NuScenesOptions fast;
  fast.standing_speed_mps = kCarSpeed + 0.5;
  const ds::NuScenesScene none = ds::NuScenesScene::open(w.str(), kSceneName, fast);
  EXPECT_TRUE(none.movingBoxesAt(kSample0Us + 250000).empty());
  fast.standing_speed_mps = kCarSpeed - 0.5;
  const ds::NuScenesScene car = ds::NuScenesScene::open(w.str(), kSceneName, fast);
  EXPECT_EQ(car.movingBoxesAt(kSample0Us + 250000).size(), 1u);
}

TEST(NuScenesScene, SweepsAreDeliveredWithTheKeyFramesInTimeOrder) {
  WrittenRoot w(true);
  w.write();
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  EXPECT_TRUE(scene.sweeps());
  const std::vector<std::int64_t> expected = {kT0Us + 200000,  kT0Us + 250000,  kT0Us + 350000,
                                              kT0Us + 400000,  kT0Us + 500000,  kT0Us + 700000,
                                              kT0Us + 750000,  kT0Us + 850000,  kT0Us + 900000,
                                              kT0Us + 1000000, kT0Us + 1200000, kT0Us + 1250000};
  EXPECT_EQ(scene.scanTimestamps(), expected);
  const std::vector<rs::ScanRecord> records = readAll(scene);
  const std::vector<ScanSpec>& all = w.mini.scans();
  ASSERT_EQ(records.size(), all.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    expectScan(records[k], all[k], w.mini.keptPoints(all[k]));
  }
  EXPECT_EQ(scene.stats().scans, 12u);
  EXPECT_EQ(scene.stats().detections, 7u * 4u + 5u * 2u);
  EXPECT_EQ(scene.stats().labelled_points, 7u * 2u);
  EXPECT_EQ(scene.stats().pcd.files, 12u);

  // use_sweeps = false: the key frames only.
  ds::NuScenesOptions keys_only;
  keys_only.use_sweeps = false;
  ds::NuScenesScene keys = ds::NuScenesScene::open(w.str(), kSceneName, keys_only);
  EXPECT_FALSE(keys.sweeps());
  EXPECT_EQ(keys.scanTimestamps(), timestampsOf(w.mini.keyFrames()));
  const std::vector<rs::ScanRecord> key_records = readAll(keys);
  const std::vector<ScanSpec> key_specs = w.mini.keyFrames();
  ASSERT_EQ(key_records.size(), 6u);
  for (std::size_t k = 0; k < key_records.size(); ++k) {
    expectScan(key_records[k], key_specs[k], w.mini.keptPoints(key_specs[k]));
  }
}

TEST(NuScenesScene, ChannelsOptionReadsOnlyThoseRadars) {
  WrittenRoot w(true);
  w.write();
  ds::NuScenesOptions options;
  options.channels = {"RADAR_BACK_LEFT"};
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName, options);
  ASSERT_EQ(scene.sensors().size(), 1u);
  EXPECT_EQ(scene.sensors()[0].id, sensorIdOf("RADAR_BACK_LEFT"));
  EXPECT_EQ(scene.scanTimestamps(),
            (std::vector<std::int64_t>{kT0Us + 250000, kT0Us + 350000, kT0Us + 750000,
                                       kT0Us + 850000, kT0Us + 1250000}));
  const std::vector<rs::ScanRecord> records = readAll(scene);
  ASSERT_EQ(records.size(), 5u);
  for (const rs::ScanRecord& rec : records) {
    EXPECT_EQ(rec.scan.sensor.id, sensorIdOf("RADAR_BACK_LEFT"));
    EXPECT_EQ(rec.scan.detections.size(), 2u);
  }
}

TEST(NuScenesScene, InvalidClustersAreDroppedByDefaultAndKeptWithoutTheFilter) {
  WrittenRoot w(false);
  w.write();
  ds::NuScenesScene filtered = ds::NuScenesScene::open(w.str(), kSceneName);
  readAll(filtered);
  const ds::RadarPcdStats& f = filtered.stats().pcd;
  EXPECT_EQ(f.files, 6u);
  EXPECT_EQ(f.points, 3u * 5u + 3u * 2u);
  EXPECT_EQ(f.kept, 18u);
  EXPECT_EQ(f.dropped_invalid_state, 3u);
  EXPECT_EQ(f.dropped_dyn_prop + f.dropped_ambig_state + f.nonfinite, 0u);
  EXPECT_EQ(filtered.stats().detections, 18u);

  ds::NuScenesOptions options;
  options.filter = ds::RadarPcdFilter::none();
  ds::NuScenesScene all = ds::NuScenesScene::open(w.str(), kSceneName, options);
  const std::vector<rs::ScanRecord> records = readAll(all);
  const std::vector<ScanSpec> keys = w.mini.keyFrames();
  ASSERT_EQ(records.size(), keys.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    expectScan(records[k], keys[k], w.mini.points(keys[k]));  // the invalid cluster included
  }
  EXPECT_EQ(all.stats().pcd.points, 21u);
  EXPECT_EQ(all.stats().pcd.kept, 21u);
  EXPECT_EQ(all.stats().pcd.dropped_invalid_state, 0u);
  EXPECT_EQ(all.stats().detections, 21u);
}

TEST(NuScenesScene, RecomputedCompensationComesFromOdometryAndMounting) {
  WrittenRoot w(false);
  w.write();
  ds::NuScenesOptions options;
  options.recompute_compensated = true;
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName, options);
  const std::vector<rs::ScanRecord> records = readAll(scene);
  const std::vector<ScanSpec> keys = w.mini.keyFrames();
  ASSERT_EQ(records.size(), keys.size());
  double max_diff_from_file = 0.0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    SCOPED_TRACE(keys[k].token);
    const rs::ScanRecord& rec = records[k];
    const Radar& r = radars()[keys[k].radar];
    const std::vector<PointSpec> points = w.mini.keptPoints(keys[k]);
    ASSERT_EQ(rec.scan.detections.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const rdogm::Detection& d = rec.scan.detections[i];
      const double x = points[i].x_m;
      const double y = points[i].y_m;
      const double range = std::hypot(x, y);
      const double raw = (x * points[i].vx_mps + y * points[i].vy_mps) / range;
      EXPECT_NEAR(d.range_rate_mps, raw, kTol);
      EXPECT_NEAR(
          d.range_rate_compensated_mps,
          rs::compensateRangeRate(rec.scan.sensor, rec.scan.ego, d.range_rate_mps, d.azimuth_rad),
          1e-6);
      // By hand: ego at 5 m/s straight ahead, no yaw rate: vr + 5·cos(azimuth + mounting yaw).
      EXPECT_NEAR(d.range_rate_compensated_mps,
                  raw + kEgoSpeed * std::cos(std::atan2(y, x) + r.yaw_rad), kTol);
      const double file = (x * points[i].vx_comp_mps + y * points[i].vy_comp_mps) / range;
      max_diff_from_file =
          std::max(max_diff_from_file, std::abs(d.range_rate_compensated_mps - file));
    }
  }
  EXPECT_GT(max_diff_from_file, 0.5);  // the files' vx_comp / vy_comp were not used
}

TEST(NuScenesScene, VersionDirAndSceneNames) {
  WrittenRoot w(false);
  w.write();
  const std::string version = ds::nuScenesVersionDir(w.str());
  ASSERT_GE(version.size(), std::strlen(kVersion));
  EXPECT_EQ(version.substr(version.size() - std::strlen(kVersion)), kVersion) << version;
  EXPECT_EQ(ds::nuScenesSceneNames(w.str()), std::vector<std::string>{kSceneName});

  TempDir empty;
  EXPECT_EQ(ds::nuScenesVersionDir(empty.path().string()), "");
  fs::create_directories(empty.path() / "v1.0-trainval");  // a version folder without scene.json
  EXPECT_EQ(ds::nuScenesVersionDir(empty.path().string()), "");
  EXPECT_THROW(ds::nuScenesSceneNames(empty.path().string()), rs::FormatError);
}

TEST(NuScenesBadInput, MissingTableIsNamed) {
  WrittenRoot w(false);
  w.write();
  fs::remove(w.root() / kVersion / "sample_annotation.json");
  const std::string e = errorOf([&] { ds::NuScenesScene::open(w.str(), kSceneName); });
  EXPECT_NE(e.find("sample_annotation.json"), std::string::npos) << e;
}

TEST(NuScenesBadInput, UnknownSceneIsNamed) {
  WrittenRoot w(false);
  w.write();
  const std::string e = errorOf([&] { ds::NuScenesScene::open(w.str(), "scene-9999"); });
  EXPECT_NE(e.find("scene-9999"), std::string::npos) << e;
}

TEST(NuScenesBadInput, CalibratedSensorTokenPointingNowhereIsNamed) {
  WrittenRoot w(false);
  w.mini.tables["sample_data"][2]["calibrated_sensor_token"] = "calib_nowhere";
  w.write();
  const std::string e = errorOf([&] { ds::NuScenesScene::open(w.str(), kSceneName); });
  EXPECT_NE(e.find("calib_nowhere"), std::string::npos) << e;
}

TEST(NuScenesBadInput, MissingPointCloudFileIsNamedAtOpen) {
  WrittenRoot w(false);
  w.write();
  const ScanSpec last = w.mini.keyFrames().back();
  fs::remove(w.root() / last.filename);
  const std::string e = errorOf([&] { ds::NuScenesScene::open(w.str(), kSceneName); });
  EXPECT_NE(e.find(fs::path(last.filename).filename().string()), std::string::npos) << e;
}

TEST(NuScenesBadInput, TruncatedPointCloudFileIsNamedAtNext) {
  WrittenRoot w(false);
  w.write();
  const ScanSpec first = w.mini.keyFrames().front();
  const fs::path file = w.root() / first.filename;
  fs::resize_file(file, fs::file_size(file) - 20);  // the last row loses 20 of its 43 bytes
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  rs::ScanRecord rec;
  const std::string e = errorOf([&] { scene.next(rec); });
  EXPECT_NE(e.find(fs::path(first.filename).filename().string()), std::string::npos) << e;
}

TEST(NuScenesBadInput, UnknownChannelIsNamed) {
  WrittenRoot w(false);
  w.write();
  ds::NuScenesOptions options;
  options.channels = {"RADAR_FRONT", "RADAR_ROOF"};
  const std::string e = errorOf([&] { ds::NuScenesScene::open(w.str(), kSceneName, options); });
  EXPECT_NE(e.find("RADAR_ROOF"), std::string::npos) << e;
}

TEST(NuScenesLabels, CategoriesMapToRadarScenesLabels) {
  EXPECT_EQ(ds::radarScenesLabelOf("vehicle.car"), 0);
  EXPECT_EQ(ds::radarScenesLabelOf("vehicle.truck"), 2);
  EXPECT_EQ(ds::radarScenesLabelOf("vehicle.bus.rigid"), 3);
  EXPECT_EQ(ds::radarScenesLabelOf("vehicle.bicycle"), 5);
  EXPECT_EQ(ds::radarScenesLabelOf("vehicle.motorcycle"), 6);
  EXPECT_EQ(ds::radarScenesLabelOf("human.pedestrian.adult"), 7);
  EXPECT_EQ(ds::radarScenesLabelOf("movable_object.barrier"), 11);
}

TEST(NuScenesConvert, RadarScenesLayoutReadsBackTheSameScans) {
  WrittenRoot w(true);
  w.write();
  const fs::path out = w.tmp.path() / "radarscenes";
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  const ds::NuScenesConversion conv = ds::convertNuScenesScene(scene, out.string());
  EXPECT_EQ(conv.scans, 12u);
  EXPECT_EQ(conv.rows, 7u * 4u + 5u * 2u);
  EXPECT_EQ(conv.gt_rows, 0u);
  std::error_code ec;
  EXPECT_TRUE(fs::equivalent(conv.sequence_dir, out / kSceneName, ec)) << conv.sequence_dir;

  ds::NuScenesScene again = ds::NuScenesScene::open(w.str(), kSceneName);
  const std::vector<rs::ScanRecord> expected = readAll(again);
  ASSERT_EQ(expected.size(), 12u);

  const rs::Dataset dataset = rs::Dataset::open(out.string());
  EXPECT_EQ(dataset.category(kSceneName), "validation");
  ASSERT_EQ(dataset.sensors().size(), 2u);
  for (const Radar& r : radars()) {
    const rdogm::SensorMount* m = dataset.findSensor(sensorIdOf(r.channel));
    ASSERT_NE(m, nullptr) << r.channel;
    EXPECT_NEAR(m->x_m, r.x_m, 1e-6);
    EXPECT_NEAR(m->y_m, r.y_m, 1e-6);
    EXPECT_NEAR(m->yaw_rad, r.yaw_rad, 1e-6);
  }
  rs::SequenceReader reader = rs::SequenceReader::open(dataset, kSceneName);
  EXPECT_EQ(reader.scanTimestamps(), timestampsOf(w.mini.scans()));
  std::vector<rs::ScanRecord> got;
  rs::ScanRecord rec;
  while (reader.next(rec)) got.push_back(rec);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    SCOPED_TRACE("scan " + std::to_string(k));
    const rdogm::RadarScanData& a = got[k].scan;
    const rdogm::RadarScanData& b = expected[k].scan;
    EXPECT_EQ(a.timestamp_us, b.timestamp_us);
    EXPECT_EQ(a.sensor.id, b.sensor.id);
    EXPECT_NEAR(a.ego.x_m, b.ego.x_m, 1e-3);
    EXPECT_NEAR(a.ego.y_m, b.ego.y_m, 1e-3);
    EXPECT_NEAR(a.ego.vx_mps, b.ego.vx_mps, 1e-3);
    ASSERT_EQ(a.detections.size(), b.detections.size());
    ASSERT_EQ(got[k].labels.size(), expected[k].labels.size());
    for (std::size_t i = 0; i < a.detections.size(); ++i) {
      SCOPED_TRACE("detection " + std::to_string(i));
      EXPECT_NEAR(a.detections[i].x_m, b.detections[i].x_m, 1e-3);
      EXPECT_NEAR(a.detections[i].y_m, b.detections[i].y_m, 1e-3);
      EXPECT_NEAR(a.detections[i].range_m, b.detections[i].range_m, 1e-3);
      EXPECT_NEAR(a.detections[i].azimuth_rad, b.detections[i].azimuth_rad, 1e-3);
      EXPECT_NEAR(a.detections[i].range_rate_mps, b.detections[i].range_rate_mps, 1e-3);
      EXPECT_NEAR(a.detections[i].range_rate_compensated_mps,
                  b.detections[i].range_rate_compensated_mps, 1e-3);
      EXPECT_NEAR(a.detections[i].rcs_dbsm, b.detections[i].rcs_dbsm, 1e-3);
      EXPECT_EQ(got[k].labels[i].track_id, expected[k].labels[i].track_id);
      EXPECT_EQ(got[k].labels[i].label_id, expected[k].labels[i].label_id);
    }
  }
}

TEST(NuScenesConvert, BoxesGroundTruthHasEveryMovingBoxAtEveryScanTime) {
  WrittenRoot w(true);
  w.write();
  const fs::path out = w.tmp.path() / "radarscenes";
  ds::NuScenesScene scene = ds::NuScenesScene::open(w.str(), kSceneName);
  const ds::NuScenesConversion conv = ds::convertNuScenesScene(scene, out.string(), true);
  EXPECT_EQ(conv.scans, 12u);
  // The moving car is annotated from the first to the last sample: every scan but the last
  // RADAR_BACK_LEFT one (50 ms after the last annotation) has its box.
  EXPECT_EQ(conv.gt_rows, 11u);
  EXPECT_TRUE(fs::is_regular_file(out / kSceneName / "objects_gt.csv"));
}

// The real nuScenes scene-0916 (../shared/data, CC BY-NC-SA: read only here): key frames only.
TEST(NuScenesScene0916, ReadsTheSharedScene) {
  const fs::path root = fs::path(RDOGM_SHARED_DIR) / "data" / "nuscenes-scene-0916";
  if (!fs::is_directory(root / kVersion)) {
    GTEST_SKIP() << "nuScenes scene-0916 not found at " << root.string()
                 << " (shared test data, not in the repository)";
  }
  EXPECT_EQ(ds::nuScenesSceneNames(root.string()), std::vector<std::string>{"scene-0916"});
  ds::NuScenesScene scene = ds::NuScenesScene::open(root.string(), "scene-0916");
  EXPECT_FALSE(scene.sweeps());
  EXPECT_EQ(scene.scanTimestamps().size(), 205u);
  ASSERT_EQ(scene.sensors().size(), 5u);
  const int front = sensorIdOf("RADAR_FRONT");
  EXPECT_EQ(scene.channelOf(front), "RADAR_FRONT");
  const auto it = std::find_if(scene.sensors().begin(), scene.sensors().end(),
                               [&](const rdogm::SensorMount& m) { return m.id == front; });
  ASSERT_NE(it, scene.sensors().end());
  EXPECT_NEAR(it->x_m, 3.412, 1e-9);
  EXPECT_NEAR(it->y_m, 0.0, 1e-9);

  constexpr const char* kBus = "8a26f7d33ff04b1a8c8679f8c4a7da91";  // vehicle.bus.rigid, moving
  std::int64_t previous = 0;
  std::uint64_t detections = 0, labelled = 0, bus = 0;
  std::int64_t last_bus_us = 0;
  double max_speed = 0.0;
  rs::ScanRecord rec;
  while (scene.next(rec)) {
    EXPECT_GT(rec.scan.timestamp_us, previous);
    previous = rec.scan.timestamp_us;
    max_speed = std::max(max_speed, std::abs(rec.scan.ego.vx_mps));
    detections += rec.scan.detections.size();
    ASSERT_EQ(rec.labels.size(), rec.scan.detections.size());
    for (const rs::DetectionLabel& l : rec.labels) {
      if (l.track_id.empty()) continue;
      ++labelled;
      if (l.track_id == kBus) {
        ++bus;
        last_bus_us = rec.scan.timestamp_us;
        EXPECT_EQ(l.label_id, 3);
      }
    }
  }
  const ds::NuScenesStats& st = scene.stats();
  std::cout << "[ nuScenes ] scene-0916: " << st.summary() << "\n";
  EXPECT_EQ(st.pcd.files, 205u);
  EXPECT_EQ(st.pcd.points, 15691u);
  EXPECT_EQ(st.pcd.kept, 6993u);  // the devkit filter (docs/nuscenes_io.md)
  EXPECT_EQ(st.detections, detections);
  EXPECT_EQ(st.labelled_points, labelled);
  EXPECT_GE(labelled, 100u);
  EXPECT_GT(bus, 0u);
  // The bus is annotated vehicle.moving to the end, but its box stands (0.04 m/s) from the
  // annotation at 1538984245447 ms on: its points from then on are static (standing_speed_mps).
  std::cout << "[ nuScenes ] bus points " << bus << ", the last at " << last_bus_us << " us\n";
  EXPECT_LT(last_bus_us, 1538984245447000);
  EXPECT_GT(last_bus_us, 1538984244000000);
  EXPECT_GT(st.standing_annotations, 0u);
  EXPECT_LE(max_speed, 8.0);
  EXPECT_GT(max_speed, 1.0);
  for (const rs::OdometrySample& o : scene.odometry()) EXPECT_LE(std::abs(o.vx_mps), 8.0);
  EXPECT_LT(st.comp_diff_median_mps, 0.5);
  EXPECT_GE(st.comp_diff_p95_mps, st.comp_diff_median_mps);
}
