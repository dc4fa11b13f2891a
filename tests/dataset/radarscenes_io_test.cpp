// Write → read round trip of the RadarScenes layout, objects_gt.csv, and every bad-input case.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/process.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/format_error.hpp"
#include "rdogm/radarscenes/objects_gt.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm/radarscenes/writer.hpp"

namespace fs = std::filesystem;
namespace rs = rdogm::radarscenes;

namespace {

using rdogm::test::TempDir;

std::vector<rdogm::SensorMount> testSensors() {
  rdogm::SensorMount a;
  a.id = 1;
  a.x_m = 3.663;
  a.y_m = -0.873;
  a.yaw_rad = -1.48418552;
  a.fov_half_rad = 1.2;
  a.max_range_m = 80.0;
  rdogm::SensorMount b = a;
  b.id = 2;
  b.x_m = 3.86;
  b.y_m = -0.70;
  b.yaw_rad = -0.436185662;
  b.fov_half_rad = 0.9;
  b.max_range_m = 150.0;
  return {a, b};
}

// Odometry whose yaw crosses ±π, 100 Hz from t = 1e9 µs.
std::vector<rs::OdometrySample> testOdometry() {
  std::vector<rs::OdometrySample> odo;
  for (int i = 0; i < 50; ++i) {
    rs::OdometrySample s;
    s.timestamp_us = 1000000000 + i * 10000;
    s.x_seq_m = -172.0 + 0.1 * i;
    s.y_seq_m = 226.0 - 0.05 * i;
    s.yaw_seq_rad = rdogm::wrapPi(3.0 + 0.02 * i);
    s.vx_mps = 10.0 + 0.01 * i;
    s.yaw_rate_rps = 2.0;
    odo.push_back(s);
  }
  return odo;
}

rs::RadarRow makeRow(int k, int label_id, const std::string& track_id) {
  rs::RadarRow r;
  r.range_sc_m = 2.5 + k;
  r.azimuth_sc_rad = -0.12 + 0.1 * k;
  r.rcs_dbsm = -28.3 + k;
  r.vr_mps = 0.3 * k - 1.0;
  r.vr_compensated_mps = 0.1 * k;
  r.x_cc_m = 3.5 + k;
  r.y_cc_m = -3.4 + 0.5 * k;
  r.x_seq_m = -172.275452 + k;
  r.y_seq_m = 226.578384 - k;
  char uuid[40];
  std::snprintf(uuid, sizeof(uuid), "%032x", 0xdaf7becf + k);
  r.uuid = uuid;
  r.track_id = track_id;
  r.label_id = label_id;
  return r;
}

struct Written {
  std::vector<std::int64_t> ts;
  std::vector<int> sensor;
  std::vector<std::vector<rs::RadarRow>> rows;
};

// A dataset with one sequence of four scans (one of them empty).
Written writeDataset(const fs::path& root) {
  rs::writeSensorsJson((root / "sensors.json").string(), testSensors());
  rs::writeSequencesJson((root / "sequences.json").string(), {{"sequence_1", "validation"}}, {4});
  rs::SequenceWriter w((root / "sequence_1").string(), "sequence_1", "validation");
  w.setOdometry(testOdometry());
  Written out;
  out.ts = {1000012345, 1000100000, 1000150000, 1000200001};
  out.sensor = {1, 2, 1, 2};
  out.rows = {
      {makeRow(0, 11, ""), makeRow(1, 0, "0123456789abcdef0123456789abcdef"), makeRow(2, 7, "ped")},
      {makeRow(3, 8, "grp"), makeRow(4, 11, "")},
      {},
      {makeRow(5, 5, "bike")}};
  for (std::size_t i = 0; i < out.ts.size(); ++i) {
    w.appendScan(out.ts[i], out.sensor[i], out.rows[i], i == 0 ? "img.jpg" : "");
  }
  w.finish();
  return out;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const rs::FormatError& e) {
    return e.what();
  }
  return "";
}

std::vector<rs::ScanRecord> readAll(const fs::path& root, rs::ReadStats* stats = nullptr,
                                    const rs::ReaderOptions& opt = {}) {
  auto ds = rs::Dataset::open(root.string(), opt);
  auto reader = rs::SequenceReader::open(ds, "sequence_1");
  std::vector<rs::ScanRecord> scans;
  rs::ScanRecord rec;
  while (reader.next(rec)) scans.push_back(rec);
  if (stats) *stats = reader.stats();
  return scans;
}

nlohmann::ordered_json loadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::ordered_json::parse(in);
}
void saveJson(const fs::path& p, const nlohmann::ordered_json& j) {
  std::ofstream out(p);
  out << j.dump();
}

double f32(double v) { return static_cast<double>(static_cast<float>(v)); }

}  // namespace

TEST(RadarScenesIo, RoundTripPreservesEveryField) {
  TempDir tmp;
  const Written w = writeDataset(tmp.path());
  rs::ReadStats stats;
  const auto scans = readAll(tmp.path(), &stats);
  ASSERT_EQ(scans.size(), 3u);  // the empty scan is skipped and counted
  EXPECT_EQ(stats.empty_scan, 1u);
  EXPECT_EQ(stats.nonfinite + stats.unknown_sensor + stats.time_backwards + stats.decimated, 0u);
  const std::size_t src[3] = {0, 1, 3};
  const auto odo = testOdometry();
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& rec = scans[k];
    const std::size_t i = src[k];
    EXPECT_EQ(rec.scan.timestamp_us, w.ts[i]);
    EXPECT_EQ(rec.scan.sensor.id, w.sensor[i]);
    EXPECT_EQ(rec.scene_index, i);
    const auto mount = testSensors()[static_cast<std::size_t>(w.sensor[i] - 1)];
    EXPECT_DOUBLE_EQ(rec.scan.sensor.x_m, mount.x_m);
    EXPECT_DOUBLE_EQ(rec.scan.sensor.yaw_rad, mount.yaw_rad);
    EXPECT_DOUBLE_EQ(rec.scan.sensor.fov_half_rad, mount.fov_half_rad);
    EXPECT_DOUBLE_EQ(rec.scan.sensor.max_range_m, mount.max_range_m);
    const auto ego = rs::interpolateEgo(odo, w.ts[i]);
    EXPECT_DOUBLE_EQ(rec.scan.ego.x_m, ego.x_m);
    EXPECT_DOUBLE_EQ(rec.scan.ego.yaw_rad, ego.yaw_rad);
    EXPECT_DOUBLE_EQ(rec.scan.ego.vx_mps, ego.vx_mps);
    EXPECT_DOUBLE_EQ(rec.scan.ego.yaw_rate_rps, ego.yaw_rate_rps);
    EXPECT_EQ(rec.odometry_index,
              static_cast<std::int64_t>(rs::closestOdometryIndex(odo, w.ts[i])));
    EXPECT_EQ(rec.image_name, i == 0 ? "img.jpg" : "");
    ASSERT_EQ(rec.scan.detections.size(), w.rows[i].size());
    ASSERT_EQ(rec.labels.size(), w.rows[i].size());
    for (std::size_t j = 0; j < w.rows[i].size(); ++j) {
      const auto& r = w.rows[i][j];
      const auto& d = rec.scan.detections[j];
      const auto& l = rec.labels[j];
      EXPECT_EQ(d.range_m, f32(r.range_sc_m));
      EXPECT_EQ(d.azimuth_rad, f32(r.azimuth_sc_rad));
      EXPECT_EQ(d.rcs_dbsm, f32(r.rcs_dbsm));
      EXPECT_EQ(d.range_rate_mps, f32(r.vr_mps));
      EXPECT_EQ(d.range_rate_compensated_mps, f32(r.vr_compensated_mps));
      EXPECT_EQ(d.x_m, f32(r.x_cc_m));
      EXPECT_EQ(d.y_m, f32(r.y_cc_m));
      EXPECT_EQ(l.x_seq_m, f32(r.x_seq_m));
      EXPECT_EQ(l.y_seq_m, f32(r.y_seq_m));
      EXPECT_EQ(l.uuid, r.uuid);
      EXPECT_EQ(l.track_id, r.track_id);
      EXPECT_EQ(l.label_id, r.label_id);
    }
  }
  // Timestamps list and scenes.json links.
  auto ds = rs::Dataset::open(tmp.path().string());
  ASSERT_EQ(ds.sequences().size(), 1u);
  EXPECT_EQ(ds.sequences()[0].category, "validation");
  EXPECT_EQ(ds.sequenceNames("validation").size(), 1u);
  EXPECT_EQ(ds.sequenceNames("train").size(), 0u);
  auto reader = rs::SequenceReader::open(ds, "sequence_1");
  EXPECT_EQ(reader.scanTimestamps(), (std::vector<std::int64_t>{w.ts[0], w.ts[1], w.ts[3]}));
  EXPECT_EQ(reader.numScenes(), 4u);
  EXPECT_EQ(reader.numRows(), 6u);
  EXPECT_EQ(reader.category(), "validation");
  const auto scenes = loadJson(tmp.path() / "sequence_1" / "scenes.json");
  EXPECT_EQ(scenes["sequence_name"], "sequence_1");
  EXPECT_EQ(scenes["first_timestamp"], w.ts.front());
  EXPECT_EQ(scenes["last_timestamp"], w.ts.back());
  const auto& s0 = scenes["scenes"][std::to_string(w.ts[0])];
  EXPECT_TRUE(s0["prev_timestamp"].is_null());
  EXPECT_EQ(s0["next_timestamp"], w.ts[1]);
  EXPECT_EQ(s0["next_timestamp_same_sensor"], w.ts[2]);
  EXPECT_TRUE(s0["prev_timestamp_same_sensor"].is_null());
  EXPECT_EQ(s0["radar_indices"], nlohmann::ordered_json::array({0, 3}));
  const auto& s2 = scenes["scenes"][std::to_string(w.ts[2])];
  EXPECT_EQ(s2["radar_indices"], nlohmann::ordered_json::array({5, 5}));
  EXPECT_EQ(s2["prev_timestamp_same_sensor"], w.ts[0]);
  for (const char* key : {"sensor_id", "prev_timestamp", "next_timestamp",
                          "prev_timestamp_same_sensor", "next_timestamp_same_sensor",
                          "odometry_timestamp", "odometry_index", "image_name", "radar_indices"}) {
    EXPECT_TRUE(s0.contains(key)) << key;
  }
  // Rewind delivers the same scans again.
  rs::ScanRecord rec;
  std::size_t n = 0;
  while (reader.next(rec)) ++n;
  reader.rewind();
  std::size_t n2 = 0;
  while (reader.next(rec)) ++n2;
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(n2, 3u);
  EXPECT_EQ(reader.stats().scans, 3u);
}

TEST(RadarScenesIo, WrittenDtypesAreTheRadarScenesOnes) {
  TempDir tmp;
  writeDataset(tmp.path());
  const std::string path = (tmp.path() / "sequence_1" / "radar_data.h5").string();
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, "/radar_data", H5P_DEFAULT);
  hid_t t = H5Dget_type(d);
  const auto member = [&](const char* name) {
    const int i = H5Tget_member_index(t, name);
    EXPECT_GE(i, 0) << name;
    return H5Tget_member_type(t, static_cast<unsigned>(i));
  };
  const auto isType = [&](const char* name, hid_t expected) {
    hid_t m = member(name);
    EXPECT_GT(H5Tequal(m, expected), 0) << name;
    H5Tclose(m);
  };
  isType("timestamp", H5T_STD_I64LE);
  isType("sensor_id", H5T_STD_U8LE);
  isType("label_id", H5T_STD_U8LE);
  for (const char* n : {"range_sc", "azimuth_sc", "rcs", "vr", "vr_compensated", "x_cc", "y_cc",
                        "x_seq", "y_seq"}) {
    isType(n, H5T_IEEE_F32LE);
  }
  for (const char* n : {"uuid", "track_id"}) {
    hid_t m = member(n);
    EXPECT_EQ(H5Tget_class(m), H5T_STRING);
    EXPECT_EQ(H5Tis_variable_str(m), 0);
    EXPECT_EQ(H5Tget_size(m), 32u);
    H5Tclose(m);
  }
  EXPECT_EQ(H5Tget_nmembers(t), 14);
  H5Tclose(t);
  H5Dclose(d);
  hid_t o = H5Dopen2(f, "/odometry", H5P_DEFAULT);
  hid_t ot = H5Dget_type(o);
  for (const char* n : {"timestamp", "x_seq", "y_seq", "yaw_seq", "vx", "yaw_rate"}) {
    EXPECT_GE(H5Tget_member_index(ot, n), 0) << n;
  }
  H5Tclose(ot);
  H5Dclose(o);
  H5Fclose(f);
}

TEST(RadarScenesIo, SameInputGivesIdenticalBytes) {
  TempDir a, b;
  writeDataset(a.path());
  writeDataset(b.path());
  for (const char* f :
       {"sensors.json", "sequences.json", "sequence_1/radar_data.h5", "sequence_1/scenes.json"}) {
    std::ifstream fa(a.path() / f, std::ios::binary), fb(b.path() / f, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {});
    const std::string sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_FALSE(sa.empty()) << f;
    EXPECT_TRUE(sa == sb) << f;
  }
}

// A file in the real data set's style (other widths, extra member, longer strings) loads by name.
TEST(RadarScenesIo, ReadsOtherDtypesByMemberName) {
  TempDir tmp;
  const Written w = writeDataset(tmp.path());
  const std::string path = (tmp.path() / "sequence_1" / "radar_data.h5").string();
  // Rewrite /radar_data with float64 fields, int64 ids, 40-byte strings and an extra member.
  struct Row {
    double vr_compensated;  // members in another order than ours
    std::int64_t timestamp, sensor_id, label_id;
    double range_sc, azimuth_sc, rcs, vr, x_cc, y_cc, x_seq, y_seq, extra;
    char uuid[40], track_id[40];
  };
  std::vector<Row> rows;
  for (std::size_t i = 0; i < w.rows.size(); ++i) {
    for (const auto& r : w.rows[i]) {
      Row o;
      std::memset(&o, 0, sizeof(o));
      o.timestamp = w.ts[i];
      o.sensor_id = w.sensor[i];
      o.label_id = r.label_id;
      o.range_sc = r.range_sc_m;
      o.azimuth_sc = r.azimuth_sc_rad;
      o.rcs = r.rcs_dbsm;
      o.vr = r.vr_mps;
      o.vr_compensated = r.vr_compensated_mps;
      o.x_cc = r.x_cc_m;
      o.y_cc = r.y_cc_m;
      o.x_seq = r.x_seq_m;
      o.y_seq = r.y_seq_m;
      o.extra = 42;
      std::strncpy(o.uuid, r.uuid.c_str(), sizeof(o.uuid) - 1);
      std::strncpy(o.track_id, r.track_id.c_str(), sizeof(o.track_id) - 1);
      rows.push_back(o);
    }
  }
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Ldelete(f, "/radar_data", H5P_DEFAULT);
  hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(Row));
  hid_t s = H5Tcopy(H5T_C_S1);
  H5Tset_size(s, 40);
  H5Tinsert(t, "vr_compensated", offsetof(Row, vr_compensated), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "timestamp", offsetof(Row, timestamp), H5T_NATIVE_INT64);
  H5Tinsert(t, "sensor_id", offsetof(Row, sensor_id), H5T_NATIVE_INT64);
  H5Tinsert(t, "label_id", offsetof(Row, label_id), H5T_NATIVE_INT64);
  H5Tinsert(t, "range_sc", offsetof(Row, range_sc), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "azimuth_sc", offsetof(Row, azimuth_sc), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "rcs", offsetof(Row, rcs), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "vr", offsetof(Row, vr), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "x_cc", offsetof(Row, x_cc), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "y_cc", offsetof(Row, y_cc), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "x_seq", offsetof(Row, x_seq), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "y_seq", offsetof(Row, y_seq), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "extra", offsetof(Row, extra), H5T_NATIVE_DOUBLE);
  H5Tinsert(t, "uuid", offsetof(Row, uuid), s);
  H5Tinsert(t, "track_id", offsetof(Row, track_id), s);
  const hsize_t n = rows.size();
  hid_t sp = H5Screate_simple(1, &n, nullptr);
  hid_t d = H5Dcreate2(f, "/radar_data", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), 0);
  H5Dclose(d);
  H5Sclose(sp);
  H5Tclose(s);
  H5Tclose(t);
  H5Fclose(f);
  const auto scans = readAll(tmp.path());
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_DOUBLE_EQ(scans[0].scan.detections[1].range_m, w.rows[0][1].range_sc_m);  // full double
  EXPECT_DOUBLE_EQ(scans[0].labels[1].x_seq_m, w.rows[0][1].x_seq_m);
  EXPECT_EQ(scans[0].labels[1].track_id, w.rows[0][1].track_id);
  EXPECT_EQ(scans[1].labels[0].label_id, 8);
}

TEST(RadarScenesIo, ObjectsGtRoundTrip) {
  TempDir tmp;
  std::vector<rs::GtObject> gt;
  for (int i = 0; i < 3; ++i) {
    rs::GtObject o;
    o.timestamp_us = 1000000000 + i;
    o.track_id = "track_" + std::to_string(i);
    o.label_id = i * 3;
    o.x_seq_m = -172.123456 + i;
    o.y_seq_m = 226.5;
    o.vx_seq_mps = 8.333333;
    o.vy_seq_mps = -0.25;
    o.length_m = 4.5;
    o.width_m = 1.8;
    o.yaw_seq_rad = -3.1;
    gt.push_back(o);
  }
  const std::string path = (tmp.path() / "objects_gt.csv").string();
  rs::writeObjectsGt(path, gt);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "timestamp_us,track_id,label_id,x_seq,y_seq,vx_seq,vy_seq,length,width,yaw_seq");
  const auto back = rs::readObjectsGt(path);
  ASSERT_EQ(back.size(), gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_EQ(back[i].timestamp_us, gt[i].timestamp_us);
    EXPECT_EQ(back[i].track_id, gt[i].track_id);
    EXPECT_EQ(back[i].label_id, gt[i].label_id);
    EXPECT_NEAR(back[i].x_seq_m, gt[i].x_seq_m, 1e-6);
    EXPECT_NEAR(back[i].y_seq_m, gt[i].y_seq_m, 1e-6);
    EXPECT_NEAR(back[i].vx_seq_mps, gt[i].vx_seq_mps, 1e-6);
    EXPECT_NEAR(back[i].vy_seq_mps, gt[i].vy_seq_mps, 1e-6);
    EXPECT_NEAR(back[i].length_m, gt[i].length_m, 1e-6);
    EXPECT_NEAR(back[i].width_m, gt[i].width_m, 1e-6);
    EXPECT_NEAR(back[i].yaw_seq_rad, gt[i].yaw_seq_rad, 1e-6);
  }
  rdogm::ObjectState os;
  EXPECT_TRUE(rs::toObjectState(back[0], os));
  EXPECT_EQ(os.cls, rdogm::ObjectClass::kCar);
  EXPECT_FALSE(rs::toObjectState(back[2], os) && false);
  // A bad number names the line and column.
  std::ofstream(path, std::ios::app) << "1,x,0,abc,0,0,0,0,0,0\n";
  const std::string err = errorOf([&] { rs::readObjectsGt(path); });
  EXPECT_NE(err.find("line 5"), std::string::npos) << err;
  EXPECT_NE(err.find("x_seq"), std::string::npos) << err;
}

// ----- skipped and counted -----

TEST(RadarScenesIo, NonFiniteRowsAreSkippedAndCounted) {
  TempDir tmp;
  rs::writeSensorsJson((tmp.path() / "sensors.json").string(), testSensors());
  rs::writeSequencesJson((tmp.path() / "sequences.json").string(), {{"sequence_1", "train"}});
  rs::SequenceWriter w((tmp.path() / "sequence_1").string(), "sequence_1", "train");
  w.setOdometry(testOdometry());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto a = makeRow(0, 11, ""), b = makeRow(1, 11, ""), c = makeRow(2, 11, ""),
       d = makeRow(3, 11, "");
  b.range_sc_m = nan;
  c.vr_mps = std::numeric_limits<double>::infinity();
  d.vr_compensated_mps = nan;  // recomputed, not skipped (sequences 149–157)
  d.x_seq_m = nan;
  w.appendScan(1000100000, 1, {a, b, c, d});
  w.appendScan(1000200000, 2, {b});  // all rows bad → empty
  w.finish();
  rs::ReadStats stats;
  const auto scans = readAll(tmp.path(), &stats);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].scan.detections.size(), 2u);
  EXPECT_EQ(stats.nonfinite, 3u);
  EXPECT_EQ(stats.empty_scan, 1u);
  EXPECT_EQ(stats.vr_recomputed, 1u);
  EXPECT_EQ(stats.seq_recomputed, 1u);
  const auto& det = scans[0].scan.detections[1];
  EXPECT_NEAR(det.range_rate_compensated_mps,
              rs::compensateRangeRate(scans[0].scan.sensor, scans[0].scan.ego, det.range_rate_mps,
                                      det.azimuth_rad),
              1e-9);
  EXPECT_TRUE(std::isfinite(scans[0].labels[1].x_seq_m));
  EXPECT_NE(stats.summary().find("nonfinite 3"), std::string::npos) << stats.summary();
}

// tests/fuzz fuzz_radarscenes_hdf5, crash-d08edb22: /odometry rows 9.9e18 us apart (a corrupt
// radar_data.h5). The interpolation between them, and the writer's closest-sample search,
// subtracted int64 timestamps, which overflowed (undefined behaviour, UBSan).
TEST(RadarScenesIo, OdometryTimestampsFarApartInterpolateWithoutOverflow) {
  TempDir tmp;
  rs::writeSensorsJson((tmp.path() / "sensors.json").string(), testSensors());
  rs::writeSequencesJson((tmp.path() / "sequences.json").string(), {{"sequence_1", "train"}});
  rs::SequenceWriter w((tmp.path() / "sequence_1").string(), "sequence_1", "train");
  const std::int64_t t0 = -6322801215864242176, t1 = 3558798517141255779, t = 1000100000;
  std::vector<rs::OdometrySample> odo(2);
  odo[0] = {t0, -10.0, 5.0, 0.0, 2.0, 0.0};
  odo[1] = {t1, 10.0, 5.0, 0.0, 4.0, 0.0};
  w.setOdometry(odo);
  w.appendScan(t, 1, {makeRow(0, 11, "")});
  w.finish();
  rs::ReadStats stats;
  const auto scans = readAll(tmp.path(), &stats);
  ASSERT_EQ(scans.size(), 1u);
  const long double f = (static_cast<long double>(t) - t0) / (static_cast<long double>(t1) - t0);
  EXPECT_NEAR(scans[0].scan.ego.x_m, static_cast<double>(-10.0L + 20.0L * f), 1e-9);
  EXPECT_NEAR(scans[0].scan.ego.vx_mps, static_cast<double>(2.0L + 2.0L * f), 1e-9);
  EXPECT_EQ(scans[0].odometry_index, 1);  // t is 3.6e18 us from t1, 6.3e18 us from t0
}

TEST(RadarScenesIo, UnknownSensorBackwardsTimeAndDecimationAreSkippedAndCounted) {
  TempDir tmp;
  const Written w = writeDataset(tmp.path());
  const fs::path scenes_path = tmp.path() / "sequence_1" / "scenes.json";
  auto j = loadJson(scenes_path);
  // Scene 1 gets an unknown sensor id; a copy of scene 0 is appended at the end (time going back).
  j["scenes"][std::to_string(w.ts[1])]["sensor_id"] = 9;
  auto copy = j["scenes"][std::to_string(w.ts[0])];
  j["scenes"].erase(std::to_string(w.ts[0]));
  j["scenes"][std::to_string(w.ts[0])] = copy;
  saveJson(scenes_path, j);
  rs::ReadStats stats;
  auto scans = readAll(tmp.path(), &stats);
  // Order now: ts1 (unknown sensor), ts2 (empty), ts3, ts0 (backwards).
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].scan.timestamp_us, w.ts[3]);
  EXPECT_EQ(stats.unknown_sensor, 1u);
  EXPECT_EQ(stats.time_backwards, 1u);
  EXPECT_EQ(stats.empty_scan, 1u);

  TempDir tmp2;
  writeDataset(tmp2.path());
  rs::ReaderOptions opt;
  opt.decimate = 2;
  scans = readAll(tmp2.path(), &stats, opt);
  // Sensor 1: scans 0, 2 → keep 0; sensor 2: scans 1, 3 → keep 1.
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(stats.decimated, 2u);
}

// ----- refused: clear error naming file and field -----

// Replaces /radar_data of the dataset's sequence_1 by an empty-valued dataset of `type` with
// `rows` rows (the type is closed), and returns what reading the dataset throws.
std::string readWithRadarDataOfType(const fs::path& dir, hid_t type, hsize_t rows) {
  const std::string path = (dir / "sequence_1" / "radar_data.h5").string();
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/radar_data", H5P_DEFAULT);
  hid_t sp = H5Screate_simple(1, &rows, nullptr);
  hid_t d = H5Dcreate2(f, "/radar_data", type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(d);
  H5Sclose(sp);
  H5Tclose(type);
  H5Fclose(f);
  return errorOf([&] { readAll(dir); });
}

TEST(RadarScenesIo, MissingMemberIsRefusedNamingIt) {
  TempDir tmp;
  writeDataset(tmp.path());
  hid_t t = H5Tcreate(H5T_COMPOUND, 8 + 4 * 8);
  std::size_t off = 0;
  for (const char* n : {"timestamp", "sensor_id", "range_sc", "azimuth_sc", "vr"}) {
    H5Tinsert(t, n, off, off == 0 ? H5T_STD_I64LE : H5T_IEEE_F64LE);
    off += 8;
  }
  const std::string err = readWithRadarDataOfType(tmp.path(), t, 6);
  EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("no member 'rcs'"), std::string::npos) << err;
}

TEST(RadarScenesIo, VariableLengthStringIsRefused) {
  TempDir tmp;
  writeDataset(tmp.path());
  hid_t vs = H5Tcopy(H5T_C_S1);
  H5Tset_size(vs, H5T_VARIABLE);
  const char* names[] = {"timestamp", "sensor_id", "range_sc",       "azimuth_sc",
                         "rcs",       "vr",        "vr_compensated", "x_cc",
                         "y_cc",      "x_seq",     "y_seq",          "label_id"};
  const std::size_t vsize = H5Tget_size(vs);
  hid_t t = H5Tcreate(H5T_COMPOUND, 12 * 8 + 2 * vsize);
  std::size_t off = 0;
  for (const char* n : names) {
    H5Tinsert(t, n, off, H5T_IEEE_F64LE);
    off += 8;
  }
  H5Tinsert(t, "uuid", off, vs);
  H5Tinsert(t, "track_id", off + vsize, vs);
  const std::string err = readWithRadarDataOfType(tmp.path(), t, 6);
  H5Tclose(vs);
  EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("'uuid' is a variable-length string"), std::string::npos) << err;
}

// tests/fuzz fuzz_radarscenes_hdf5 crash-16003d12: the byte offset of the /odometry member "vx"
// (32 in a 48-byte row) changed to 2097151999 in the file's datatype message. HDF5 1.10 accepted
// it and H5Dread crashed (SEGV inside H5T__conv_struct_opt); now the reader refuses the file.
TEST(RadarScenesIo, CompoundMemberOffsetOutsideTheRowIsRefusedNotRead) {
  TempDir tmp;
  writeDataset(tmp.path());
  const fs::path path = tmp.path() / "sequence_1" / "radar_data.h5";
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Datatype message (version 1, no checksum): the member name, NUL-padded to 8 bytes, then its
  // 4-byte little-endian offset. The odometry row is timestamp, x_seq, y_seq, yaw_seq, vx,
  // yaw_rate.
  const std::string vx_member("vx\0\0\0\0\0\0\x20\0\0\0", 12);
  const std::size_t at = bytes.find(vx_member);
  ASSERT_NE(at, std::string::npos) << "layout of the datatype message changed";
  const char corrupt[4] = {'\xff', '\xff', '\xff', '\x7c'};  // 2097151999 as in the finding
  bytes.replace(at + 8, 4, corrupt, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string err = errorOf([&] { readAll(tmp.path()); });
  EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("/odometry member 4 lies outside its 48-byte row"), std::string::npos) << err;
}

// fuzz_radarscenes_hdf5 (out-of-memory): a corrupt row size made the reader allocate 1.9 GB of
// conversion buffers before reading a row. Rows beyond 64 KiB are refused.
TEST(RadarScenesIo, HugeRowTypeIsRefusedBeforeAnyBufferIsSized) {
  TempDir tmp;
  writeDataset(tmp.path());
  const char* names[] = {"timestamp", "sensor_id",      "range_sc", "azimuth_sc", "rcs",
                         "vr",        "vr_compensated", "x_cc",     "y_cc",       "x_seq",
                         "y_seq",     "label_id",       "uuid",     "track_id"};
  hid_t t = H5Tcreate(H5T_COMPOUND, std::size_t{1} << 22);  // 4 MiB rows
  std::size_t off = 0;
  for (const char* n : names) {
    H5Tinsert(t, n, off, H5T_IEEE_F64LE);
    off += 8;
  }
  const std::string err = readWithRadarDataOfType(tmp.path(), t, 0);
  EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("/radar_data rows of 4194304 bytes"), std::string::npos) << err;
}

// fuzz_radarscenes_hdf5 crash-e3be221f (kept as tests/dataset/data/fuzz_hdf5_local_heap_crash.h5):
// a corrupt local heap crashes libhdf5 1.10.8 itself inside H5Dopen2 (SEGV in H5HL_protect,
// before any check of ours can run). ReaderOptions::isolate_hdf5 reads the file in a child
// process first, so the crash becomes a FormatError naming the file and this process goes on.
TEST(RadarScenesIo, FileThatCrashesLibhdf5IsRefusedAndTheReaderProcessSurvives) {
  TempDir tmp;
  writeDataset(tmp.path());
  const fs::path h5 = tmp.path() / "sequence_1" / "radar_data.h5";
  fs::copy_file(fs::path(RDOGM_SOURCE_DIR) / "tests/dataset/data/fuzz_hdf5_local_heap_crash.h5", h5,
                fs::copy_options::overwrite_existing);
  const std::string err = errorOf([&] { readAll(tmp.path()); });
  EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("corrupt file"), std::string::npos) << err;
  // The same dataset without the corruption still reads (the check costs a read, nothing else).
  TempDir ok;
  writeDataset(ok.path());
  EXPECT_EQ(readAll(ok.path()).size(), 3u);
}

// fuzz_radarscenes_hdf5 crash-d7fb3fab (tests/dataset/data/fuzz_hdf5_odometry_extent.h5): the
// /odometry extent says more rows than a std::vector can hold; the row buffer threw
// std::length_error, not a FormatError, and ended the process.
TEST(RadarScenesIo, RowCountBeyondWhatTheFileCanHoldIsRefused) {
  TempDir tmp;
  writeDataset(tmp.path());
  fs::copy_file(fs::path(RDOGM_SOURCE_DIR) / "tests/dataset/data/fuzz_hdf5_odometry_extent.h5",
                tmp.path() / "sequence_1" / "radar_data.h5", fs::copy_options::overwrite_existing);
  const std::string err = errorOf([&] { readAll(tmp.path()); });
  EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("/odometry claims"), std::string::npos) << err;
}

TEST(RadarScenesIo, TruncatedHdf5IsRefused) {
  TempDir tmp;
  writeDataset(tmp.path());
  const fs::path path = tmp.path() / "sequence_1" / "radar_data.h5";
  const auto size = fs::file_size(path);
  for (const auto keep : {size / 2, std::uintmax_t{100}, std::uintmax_t{0}}) {
    fs::resize_file(path, keep);
    const std::string err = errorOf([&] { readAll(tmp.path()); });
    EXPECT_NE(err.find("radar_data.h5"), std::string::npos) << keep << ": " << err;
  }
}

TEST(RadarScenesIo, BadJsonIsRefusedNamingTheFile) {
  for (const char* file : {"sensors.json", "sequences.json", "sequence_1/scenes.json"}) {
    TempDir tmp;
    writeDataset(tmp.path());
    const fs::path p = tmp.path() / file;
    const auto size = fs::file_size(p);
    fs::resize_file(p, size / 2);
    const std::string err = errorOf([&] { readAll(tmp.path()); });
    EXPECT_NE(err.find(fs::path(file).filename().string()), std::string::npos) << err;
    EXPECT_NE(err.find("invalid JSON"), std::string::npos) << err;
  }
}

TEST(RadarScenesIo, MissingJsonFieldIsRefusedNamingIt) {
  TempDir tmp;
  const Written w = writeDataset(tmp.path());
  const fs::path scenes_path = tmp.path() / "sequence_1" / "scenes.json";
  auto j = loadJson(scenes_path);
  j["scenes"][std::to_string(w.ts[1])].erase("radar_indices");
  saveJson(scenes_path, j);
  std::string err = errorOf([&] { readAll(tmp.path()); });
  EXPECT_NE(err.find("scenes.json"), std::string::npos) << err;
  EXPECT_NE(err.find("'radar_indices'"), std::string::npos) << err;

  auto s = loadJson(tmp.path() / "sensors.json");
  s["radar_2"].erase("yaw");
  saveJson(tmp.path() / "sensors.json", s);
  err = errorOf([&] { readAll(tmp.path()); });
  EXPECT_NE(err.find("sensors.json"), std::string::npos) << err;
  EXPECT_NE(err.find("'yaw'"), std::string::npos) << err;
}

TEST(RadarScenesIo, OutOfRangeRadarIndicesAreRefused) {
  TempDir tmp;
  const Written w = writeDataset(tmp.path());
  const fs::path scenes_path = tmp.path() / "sequence_1" / "scenes.json";
  auto j = loadJson(scenes_path);
  j["scenes"][std::to_string(w.ts[3])]["radar_indices"] = nlohmann::ordered_json::array({5, 7});
  saveJson(scenes_path, j);
  const std::string err = errorOf([&] { readAll(tmp.path()); });
  EXPECT_NE(err.find("scenes.json"), std::string::npos) << err;
  EXPECT_NE(err.find("radar_indices"), std::string::npos) << err;
  EXPECT_NE(err.find("out of range"), std::string::npos) << err;
}

TEST(RadarScenesIo, WriterRefusesTimeGoingBackAndLongStrings) {
  TempDir tmp;
  rs::SequenceWriter w((tmp.path() / "sequence_1").string(), "sequence_1", "train");
  w.appendScan(100, 1, {makeRow(0, 11, "")});
  EXPECT_THROW(w.appendScan(100, 2, {}), rs::FormatError);
  EXPECT_THROW(w.appendScan(200, 2, {makeRow(0, 0, std::string(33, 'a'))}), rs::FormatError);
  EXPECT_THROW(w.finish(), rs::FormatError);  // no odometry
}
