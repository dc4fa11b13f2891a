// A small synthetic nuScenes root for tests: one scene seen by two radars (RADAR_FRONT,
// RADAR_BACK_LEFT) over three samples, with or without sweeps, with a moving and a parked car. The
// JSON tables (editable before writing) and the binary radar PCD files; every value a reader must
// deliver follows from the constants and functions here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.hpp"

namespace rdogm::test {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr const char* kVersion = "v1.0-mini";
inline constexpr const char* kSceneName = "scene-0001";
inline constexpr const char* kSceneToken = "scene_token_0001";
inline constexpr const char* kMovingToken = "instance_moving_car";  // the labels' track_id
inline constexpr const char* kParkedToken = "instance_parked_car";

// Time: ego poses every 50 ms from kT0Us (µs since 1970, odd so that a lossy parse shows), the
// three samples 0.5 s apart from kT0Us + 0.2 s.
inline constexpr std::int64_t kT0Us = 1538984233000017;
inline constexpr std::int64_t kPoseStepUs = 50000;
inline constexpr int kNumPoses = 33;  // up to kT0Us + 1.6 s, 0.35 s after the last scan
inline constexpr std::int64_t kSample0Us = kT0Us + 200000;
inline constexpr std::int64_t kSampleStepUs = 500000;
inline constexpr int kNumSamples = 3;

// The ego drives along global x at 5 m/s with yaw 0 from (100, 200).
inline constexpr double kEgoX0 = 100.0;
inline constexpr double kEgoY = 200.0;
inline constexpr double kEgoSpeed = 5.0;

// The moving car drives along global x at 8 m/s (yaw 0) from (120, 203) at the first sample; the
// parked car stands at (102, 210) with yaw 90°. Both are 2 m wide, 4.5 m long, 1.6 m high.
inline constexpr double kCarX0 = 120.0;
inline constexpr double kCarY = 203.0;
inline constexpr double kCarSpeed = 8.0;
inline constexpr double kParkedX = 102.0;
inline constexpr double kParkedY = 210.0;
inline constexpr double kBoxZ = 0.8;
inline constexpr double kBoxWidth = 2.0;
inline constexpr double kBoxLength = 4.5;
inline constexpr double kBoxHeight = 1.6;

inline std::int64_t sampleUs(int i) { return kSample0Us + i * kSampleStepUs; }
inline double toSeconds(std::int64_t us) { return static_cast<double>(us) * 1e-6; }
inline double egoX(std::int64_t t_us) { return kEgoX0 + kEgoSpeed * toSeconds(t_us - kT0Us); }
inline double movingCarX(std::int64_t t_us) {
  return kCarX0 + kCarSpeed * toSeconds(t_us - kSample0Us);
}

/// nuScenes rotation [w, x, y, z] of a yaw.
inline nlohmann::ordered_json yawQuaternion(double yaw_rad) {
  return nlohmann::ordered_json::array(
      {std::cos(yaw_rad / 2.0), 0.0, 0.0, std::sin(yaw_rad / 2.0)});
}

struct Radar {
  std::string channel;
  std::string short_name;
  std::string sensor_token;
  std::string calib_token;
  double x_m;
  double y_m;
  double yaw_rad;
};

inline const std::vector<Radar>& radars() {
  static const std::vector<Radar> r = {
      {"RADAR_FRONT", "front", "sensor_radar_front", "calib_radar_front", 3.4, 0.0, 0.0},
      {"RADAR_BACK_LEFT", "back_left", "sensor_radar_back_left", "calib_radar_back_left", -0.5, 0.6,
       kPi / 2.0}};
  return r;
}
inline constexpr int kFront = 0;
inline constexpr int kBackLeft = 1;

/// One radar point as the root's file holds it, with the label a reader must give it.
struct PointSpec {
  float x_m = 0.0f;  // sensor frame, as stored (float32)
  float y_m = 0.0f;
  float vx_mps = 0.0f;
  float vy_mps = 0.0f;
  float vx_comp_mps = 0.0f;
  float vy_comp_mps = 0.0f;
  float rcs_dbsm = 0.0f;
  int dyn_prop = 0;
  int invalid_state = 0;
  std::string track_id;
  int label_id = 11;
};

/// The point at global (gx, gy) as `radar` sees it at time t (ego at (egoX(t), 200), yaw 0).
inline PointSpec pointAt(const Radar& radar, std::int64_t t_us, double gx, double gy) {
  const double dx = gx - egoX(t_us) - radar.x_m;
  const double dy = gy - kEgoY - radar.y_m;
  const double c = std::cos(radar.yaw_rad);
  const double s = std::sin(radar.yaw_rad);
  PointSpec p;
  p.x_m = static_cast<float>(c * dx + s * dy);
  p.y_m = static_cast<float>(-s * dx + c * dy);
  return p;
}

inline PointSpec withMotion(PointSpec p, float vx, float vy, float vx_comp, float vy_comp,
                            float rcs, int dyn_prop) {
  p.vx_mps = vx;
  p.vy_mps = vy;
  p.vx_comp_mps = vx_comp;
  p.vy_comp_mps = vy_comp;
  p.rcs_dbsm = rcs;
  p.dyn_prop = dyn_prop;
  return p;
}

inline void putLe(std::string& out, std::uint64_t bits, int size) {
  for (int b = 0; b < size; ++b) out += static_cast<char>((bits >> (8 * b)) & 0xff);
}

inline void putF32(std::string& out, float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof(u));
  putLe(out, u, 4);
}

/// A PCD v0.7 binary file in the nuScenes radar layout (18 fields, 43-byte rows).
inline std::string pcdBytes(const std::vector<PointSpec>& points) {
  const std::string n = std::to_string(points.size());
  std::string out =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      "FIELDS x y z dyn_prop id rcs vx vy vx_comp vy_comp is_quality_valid ambig_state x_rms "
      "y_rms invalid_state pdh0 vx_rms vy_rms\n"
      "SIZE 4 4 4 1 2 4 4 4 4 4 1 1 1 1 1 1 1 1\n"
      "TYPE F F F I I F F F F F I I I I I I I I\n"
      "COUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\n"
      "WIDTH " +
      n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n";
  std::uint64_t id = 0;
  for (const PointSpec& p : points) {
    putF32(out, p.x_m);
    putF32(out, p.y_m);
    putF32(out, 0.0f);                                      // z
    putLe(out, static_cast<std::uint64_t>(p.dyn_prop), 1);  // dyn_prop
    putLe(out, id++, 2);                                    // id
    putF32(out, p.rcs_dbsm);
    putF32(out, p.vx_mps);
    putF32(out, p.vy_mps);
    putF32(out, p.vx_comp_mps);
    putF32(out, p.vy_comp_mps);
    putLe(out, 1, 1);                                            // is_quality_valid
    putLe(out, 3, 1);                                            // ambig_state (unambiguous)
    putLe(out, 4, 1);                                            // x_rms
    putLe(out, 5, 1);                                            // y_rms
    putLe(out, static_cast<std::uint64_t>(p.invalid_state), 1);  // invalid_state
    putLe(out, 1, 1);                                            // pdh0
    putLe(out, 2, 1);                                            // vx_rms
    putLe(out, 3, 1);                                            // vy_rms
  }
  return out;
}

/// One radar scan (a sample_data row) of the synthetic scene.
struct ScanSpec {
  int radar = kFront;  // index into radars()
  std::int64_t t_us = 0;
  bool key_frame = true;
  int sample = 0;  // the sample_token's sample
  std::string token;
  std::string filename;  // relative to the root
};

inline std::string sampleToken(int i) { return "sample_" + std::to_string(i); }
inline std::string poseToken(int k) { return "ego_pose_" + std::to_string(k); }

/// A nuScenes root with one scene: RADAR_FRONT key frames at the samples (and sweeps 0.2 s and
/// 0.3 s after the first two), RADAR_BACK_LEFT key frames 50 ms after the samples (and sweeps
/// 150 ms after the first two). Without sweeps: 6 scans, with: 12.
class MiniNuScenes {
 public:
  using json = nlohmann::ordered_json;

  explicit MiniNuScenes(bool with_sweeps) {
    for (int i = 0; i < kNumSamples; ++i) {
      addScan(kFront, sampleUs(i), true, i);
      addScan(kBackLeft, sampleUs(i) + 50000, true, i);
      if (with_sweeps && i + 1 < kNumSamples) {
        addScan(kFront, sampleUs(i) + 200000, false, i);
        addScan(kFront, sampleUs(i) + 300000, false, i + 1);
        addScan(kBackLeft, sampleUs(i) + 150000, false, i);
      }
    }
    std::sort(scans_.begin(), scans_.end(),
              [](const ScanSpec& a, const ScanSpec& b) { return a.t_us < b.t_us; });
    buildTables();
  }

  /// Every scan of the scene in time order (key frames and sweeps).
  const std::vector<ScanSpec>& scans() const { return scans_; }

  std::vector<ScanSpec> keyFrames() const {
    std::vector<ScanSpec> out;
    for (const ScanSpec& s : scans_) {
      if (s.key_frame) out.push_back(s);
    }
    return out;
  }

  /// The points of a scan's file, in file order. RADAR_FRONT: inside the moving box 2 m ahead of
  /// its centre (inside only if the 4.5 m is its length), 0.15 m beside it (within the margin),
  /// 1 m beside it (outside), an invalid cluster (invalid_state 1) and a static point.
  /// RADAR_BACK_LEFT: inside the parked box and a static point.
  std::vector<PointSpec> points(const ScanSpec& s) const {
    const Radar& r = radars()[s.radar];
    std::vector<PointSpec> p;
    if (s.radar == kFront) {
      const double cx = movingCarX(s.t_us);
      p.push_back(
          withMotion(pointAt(r, s.t_us, cx + 2.0, kCarY), -1.5f, 0.25f, 2.75f, 0.5f, 7.5f, 0));
      p.push_back(
          withMotion(pointAt(r, s.t_us, cx, kCarY + 1.15), -2.0f, -0.5f, 3.25f, -0.75f, 3.25f, 0));
      p.push_back(
          withMotion(pointAt(r, s.t_us, cx, kCarY + 2.0), -4.5f, 0.125f, 0.5f, 0.0625f, -2.5f, 1));
      p.push_back(
          withMotion(pointAt(r, s.t_us, 140.0, 195.0), -4.75f, 1.5f, 0.25f, 0.125f, 1.0f, 1));
      p.push_back(
          withMotion(pointAt(r, s.t_us, 135.0, 190.0), -4.25f, 1.25f, 0.375f, -0.25f, -8.75f, 1));
      p[0].track_id = p[1].track_id = kMovingToken;
      p[0].label_id = p[1].label_id = 0;
      p[3].invalid_state = 1;
    } else {
      p.push_back(withMotion(pointAt(r, s.t_us, kParkedX, kParkedY + 2.0), 0.5f, 4.75f, 0.125f,
                             -0.375f, 11.25f, 1));
      p.push_back(withMotion(pointAt(r, s.t_us, 95.0, 215.0), 2.0f, 4.5f, -0.25f, 0.5f, -0.5f, 1));
    }
    return p;
  }

  /// The points the devkit filter keeps (invalid_state 0).
  std::vector<PointSpec> keptPoints(const ScanSpec& s) const {
    std::vector<PointSpec> out;
    for (const PointSpec& p : points(s)) {
      if (p.invalid_state == 0) out.push_back(p);
    }
    return out;
  }

  /// The tables by file stem ("scene", "sample", ...), editable before write().
  std::map<std::string, json> tables;

  /// Writes <root>/v1.0-mini/*.json and every scan's PCD file.
  void write(const std::filesystem::path& root) const {
    std::filesystem::create_directories(root / kVersion);
    for (const auto& [name, table] : tables) {
      std::ofstream out(root / kVersion / (name + ".json"));
      out << table.dump(1);
    }
    for (const ScanSpec& s : scans_) {
      const std::filesystem::path file = root / s.filename;
      std::filesystem::create_directories(file.parent_path());
      std::ofstream out(file, std::ios::binary);
      out << pcdBytes(points(s));
    }
  }

 private:
  void addScan(int radar, std::int64_t t_us, bool key_frame, int sample) {
    const Radar& r = radars()[radar];
    ScanSpec s;
    s.radar = radar;
    s.t_us = t_us;
    s.key_frame = key_frame;
    s.sample = sample;
    s.token = "sd_" + r.short_name + "_" + std::to_string((t_us - kT0Us) / 1000);
    s.filename = std::string(key_frame ? "samples/" : "sweeps/") + r.channel +
                 "/n000-2018-10-08-15-36-50+0800__" + r.channel + "__" + std::to_string(t_us) +
                 ".pcd";
    scans_.push_back(s);
  }

  void buildTables() {
    tables["scene"] = json::array({{{"token", kSceneToken},
                                    {"log_token", "log_0001"},
                                    {"nbr_samples", kNumSamples},
                                    {"first_sample_token", sampleToken(0)},
                                    {"last_sample_token", sampleToken(kNumSamples - 1)},
                                    {"name", kSceneName},
                                    {"description", "Synthetic, two radars, two cars"}}});
    json sample = json::array();
    for (int i = 0; i < kNumSamples; ++i) {
      sample.push_back({{"token", sampleToken(i)},
                        {"timestamp", sampleUs(i)},
                        {"prev", i > 0 ? sampleToken(i - 1) : ""},
                        {"next", i + 1 < kNumSamples ? sampleToken(i + 1) : ""},
                        {"scene_token", kSceneToken}});
    }
    tables["sample"] = sample;

    json sample_data = json::array();
    for (std::size_t k = 0; k < scans_.size(); ++k) {
      const ScanSpec& s = scans_[k];
      std::string prev, next;  // the same channel's neighbours in time
      for (std::size_t j = k; j-- > 0;) {
        if (scans_[j].radar == s.radar) {
          prev = scans_[j].token;
          break;
        }
      }
      for (std::size_t j = k + 1; j < scans_.size(); ++j) {
        if (scans_[j].radar == s.radar) {
          next = scans_[j].token;
          break;
        }
      }
      sample_data.push_back(
          {{"token", s.token},
           {"sample_token", sampleToken(s.sample)},
           {"ego_pose_token", poseToken(static_cast<int>((s.t_us - kT0Us) / kPoseStepUs))},
           {"calibrated_sensor_token", radars()[s.radar].calib_token},
           {"timestamp", s.t_us},
           {"fileformat", "pcd"},
           {"is_key_frame", s.key_frame},
           {"height", 0},
           {"width", 0},
           {"filename", s.filename},
           {"prev", prev},
           {"next", next}});
    }
    tables["sample_data"] = sample_data;

    json ego_pose = json::array();
    for (int k = 0; k < kNumPoses; ++k) {
      const std::int64_t t = kT0Us + k * kPoseStepUs;
      ego_pose.push_back({{"token", poseToken(k)},
                          {"timestamp", t},
                          {"rotation", yawQuaternion(0.0)},
                          {"translation", json::array({egoX(t), kEgoY, 0.0})}});
    }
    tables["ego_pose"] = ego_pose;

    json calibrated = json::array();
    json sensor = json::array();
    for (const Radar& r : radars()) {
      calibrated.push_back({{"token", r.calib_token},
                            {"sensor_token", r.sensor_token},
                            {"translation", json::array({r.x_m, r.y_m, 0.5})},
                            {"rotation", yawQuaternion(r.yaw_rad)},
                            {"camera_intrinsic", json::array()}});
      sensor.push_back({{"token", r.sensor_token}, {"channel", r.channel}, {"modality", "radar"}});
    }
    tables["calibrated_sensor"] = calibrated;
    tables["sensor"] = sensor;

    tables["category"] = json::array(
        {{{"token", "cat_vehicle_car"}, {"name", "vehicle.car"}, {"description", "Car."}},
         {{"token", "cat_pedestrian"},
          {"name", "human.pedestrian.adult"},
          {"description", "Adult."}}});
    tables["attribute"] = json::array(
        {{{"token", "attr_moving"}, {"name", "vehicle.moving"}, {"description", "Moving."}},
         {{"token", "attr_stopped"}, {"name", "vehicle.stopped"}, {"description", "Stopped."}},
         {{"token", "attr_parked"}, {"name", "vehicle.parked"}, {"description", "Parked."}}});

    json instance = json::array();
    json annotation = json::array();
    const auto annToken = [](const std::string& inst, int i) {
      return "ann_" + inst + "_" + std::to_string(i);
    };
    for (const bool moving : {true, false}) {
      const std::string inst = moving ? kMovingToken : kParkedToken;
      const std::string tag = moving ? "moving" : "parked";
      instance.push_back({{"token", inst},
                          {"category_token", "cat_vehicle_car"},
                          {"nbr_annotations", kNumSamples},
                          {"first_annotation_token", annToken(tag, 0)},
                          {"last_annotation_token", annToken(tag, kNumSamples - 1)}});
      for (int i = 0; i < kNumSamples; ++i) {
        const double x = moving ? movingCarX(sampleUs(i)) : kParkedX;
        const double y = moving ? kCarY : kParkedY;
        annotation.push_back(
            {{"token", annToken(tag, i)},
             {"sample_token", sampleToken(i)},
             {"instance_token", inst},
             {"visibility_token", "4"},
             {"attribute_tokens", json::array({moving ? "attr_moving" : "attr_parked"})},
             {"translation", json::array({x, y, kBoxZ})},
             {"size", json::array({kBoxWidth, kBoxLength, kBoxHeight})},
             {"rotation", yawQuaternion(moving ? 0.0 : kPi / 2.0)},
             {"prev", i > 0 ? annToken(tag, i - 1) : ""},
             {"next", i + 1 < kNumSamples ? annToken(tag, i + 1) : ""},
             {"num_lidar_pts", 120},
             {"num_radar_pts", 3}});
      }
    }
    tables["instance"] = instance;
    tables["sample_annotation"] = annotation;
  }

  std::vector<ScanSpec> scans_;
};

/// The synthetic root written into a temporary folder (<tmp>/nuscenes).
struct WrittenNuScenesRoot {
  explicit WrittenNuScenesRoot(bool with_sweeps) : mini(with_sweeps) {}
  void write() { mini.write(root()); }
  std::filesystem::path root() const { return tmp.path() / "nuscenes"; }
  std::string str() const { return root().string(); }
  TempDir tmp;
  MiniNuScenes mini;
};

}  // namespace rdogm::test
