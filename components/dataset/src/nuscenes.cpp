#include "rdogm/dataset/nuscenes.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "coverage_yaml.hpp"
#include "json_util.hpp"
#include "rdogm/common/config.hpp"
#include "rdogm/common/frames.hpp"
#include "rdogm/common/percentile.hpp"
#include "rdogm/radarscenes/format_error.hpp"
#include "rdogm/radarscenes/writer.hpp"

namespace rdogm::dataset {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using radarscenes::FormatError;

namespace {

constexpr double kUsToS = 1e-6;

/// Seconds between two microsecond timestamps, exact in the difference (no 1.5e15 in a double).
double secondsBetween(std::int64_t a_us, std::int64_t b_us) {
  return static_cast<double>(b_us - a_us) * kUsToS;
}

struct Table {
  std::string file;
  json rows;
  std::unordered_map<std::string, std::size_t> by_token;

  const json& at(const std::string& token, const std::string& referrer) const {
    const auto it = by_token.find(token);
    if (it == by_token.end()) {
      throw FormatError(file,
                        "no row with token '" + token + "' (referred to by " + referrer + ")");
    }
    return rows[it->second];
  }
};

Table loadTable(const fs::path& version_dir, const std::string& name) {
  Table t;
  t.file = (version_dir / (name + ".json")).string();
  if (!fs::is_regular_file(t.file)) throw FormatError(t.file, "missing table");
  t.rows = radarscenes::json_util::readFile(t.file);
  if (!t.rows.is_array()) throw FormatError(t.file, "table is not a JSON array");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string where = "row " + std::to_string(i);
    const json& tok = radarscenes::json_util::member(t.rows[i], "token", t.file, where);
    if (!tok.is_string()) throw FormatError(t.file, where + " field 'token' is not a string");
    t.by_token.emplace(tok.get<std::string>(), i);
  }
  return t;
}

std::string str(const json& row, const std::string& key, const Table& t) {
  const json& v = radarscenes::json_util::member(row, key, t.file,
                                                 "row '" + row.value("token", std::string()) + "'");
  if (!v.is_string()) {
    throw FormatError(t.file, "row '" + row.value("token", std::string()) + "' field '" + key +
                                  "' is not a string");
  }
  return v.get<std::string>();
}

std::int64_t integer(const json& row, const std::string& key, const Table& t) {
  return radarscenes::json_util::integer(row, key, t.file,
                                         "row '" + row.value("token", std::string()) + "'");
}

/// A list of `n` finite numbers.
std::vector<double> numbers(const json& row, const std::string& key, std::size_t n,
                            const Table& t) {
  const std::string where = "row '" + row.value("token", std::string()) + "'";
  const json& v = radarscenes::json_util::member(row, key, t.file, where);
  if (!v.is_array() || v.size() != n) {
    throw FormatError(
        t.file, where + " field '" + key + "' is not a list of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      throw FormatError(t.file, where + " field '" + key + "' holds a non-finite or non-number");
    }
    out.push_back(x.get<double>());
  }
  return out;
}

/// Yaw of a nuScenes quaternion [w, x, y, z].
double yawOf(const std::vector<double>& q) {
  return rdogm::yawFromQuaternion(q[1], q[2], q[3], q[0]);
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

/// One annotation of one instance, at its sample's time.
struct Annotation {
  std::int64_t timestamp_us = 0;
  double x = 0, y = 0, z = 0, w = 0, l = 0, h = 0, yaw = 0;
  bool moving = false;  ///< by attribute and speed, decided after loading
  bool with_rider = false;
};

struct Instance {
  std::string token;
  std::string category;
  int label_id = 11;
  std::vector<Annotation> annotations;  ///< by time
};

/// One radar scan to read.
struct ScanEntry {
  std::int64_t timestamp_us = 0;
  int sensor_id = 0;
  std::string file;  ///< absolute path
  std::string token;
  SensorMount mount;
};

}  // namespace

const std::vector<std::string>& nuScenesRadarChannels() {
  static const std::vector<std::string> kChannels{"RADAR_FRONT", "RADAR_FRONT_LEFT",
                                                  "RADAR_FRONT_RIGHT", "RADAR_BACK_LEFT",
                                                  "RADAR_BACK_RIGHT"};
  return kChannels;
}

int radarScenesLabelOf(const std::string& c) {
  if (c == "vehicle.car" || c == "vehicle.emergency.police") return 0;
  if (c == "vehicle.truck") return 2;
  if (startsWith(c, "vehicle.bus")) return 3;
  if (c == "vehicle.trailer" || c == "vehicle.construction" || c == "vehicle.emergency.ambulance")
    return 1;
  if (c == "vehicle.bicycle") return 5;
  if (c == "vehicle.motorcycle") return 6;
  if (startsWith(c, "human.pedestrian")) return 7;
  if (startsWith(c, "animal")) return 9;
  return 11;
}

NuScenesOptions NuScenesOptions::fromYaml(const std::string& path, config::KeyLog* log) {
  return config::readFile(
      "nuScenes reader config", path, log,
      [](const YAML::Node& root, const config::Source& source) { return fromYaml(root, source); });
}

NuScenesOptions NuScenesOptions::fromYaml(const YAML::Node& root, const config::Source& source) {
  {
    NuScenesOptions o;
    config::Section r(root, source);
    if (r.has("channels")) {
      const YAML::Node n = r.node("channels");
      if (!n.IsSequence()) r.fail("channels", "expected a list of channel names");
      for (const auto& c : n) {
        if (!c.IsScalar()) r.fail("channels", "expected a list of channel names");
        const std::string name = c.as<std::string>();
        const auto& all = nuScenesRadarChannels();
        if (std::find(all.begin(), all.end(), name) == all.end()) {
          r.fail("channels", "unknown radar channel '" + name + "'");
        }
        o.channels.push_back(name);
      }
    }
    r.get("use_sweeps", o.use_sweeps);
    {
      config::Section f = r.sub("point_filter");
      f.get("enabled", o.filter.enabled);
      f.get("dyn_prop_min", o.filter.dyn_prop_min);
      f.get("dyn_prop_max", o.filter.dyn_prop_max);
      auto intList = [&f](const std::string& k, std::vector<int>& out) {
        if (!f.has(k)) return;
        const YAML::Node n = f.node(k);
        if (!n.IsSequence()) f.fail(k, "expected a list of integers");
        out.clear();
        for (const auto& v : n) {
          try {
            out.push_back(v.as<int>());
          } catch (const YAML::Exception&) {
            f.fail(k, "expected a list of integers");
          }
        }
      };
      intList("invalid_states", o.filter.invalid_states);
      intList("ambig_states", o.filter.ambig_states);
      f.finish();
    }
    {
      config::Section cov = r.sub("coverage");
      readCoverage(cov, o.coverage);
    }
    r.get("recompute_compensated", o.recompute_compensated);
    r.get("velocity_window_s", o.velocity_window_s);
    r.get("box_margin_m", o.box_margin_m);
    r.get("cycle_moving_speed_mps", o.cycle_moving_speed_mps);
    r.get("standing_speed_mps", o.standing_speed_mps);
    r.get("max_pose_gap_s", o.max_pose_gap_s);
    if (!(o.velocity_window_s > 0.0)) r.fail("velocity_window_s", "must be > 0");
    if (o.box_margin_m < 0.0) r.fail("box_margin_m", "must be >= 0");
    if (!(o.cycle_moving_speed_mps >= 0.0)) r.fail("cycle_moving_speed_mps", "must be >= 0");
    if (!(o.standing_speed_mps >= 0.0)) r.fail("standing_speed_mps", "must be >= 0");
    if (!(o.max_pose_gap_s > 0.0)) r.fail("max_pose_gap_s", "must be > 0");
    if (o.filter.dyn_prop_min > o.filter.dyn_prop_max) {
      r.fail("point_filter.dyn_prop_min", "must be <= dyn_prop_max");
    }
    r.finish();
    return o;
  }
}

std::string NuScenesStats::summary() const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "scans " << scans << ", detections " << detections << ", labelled (in a moving box) "
    << labelled_points << ", moving-labelled annotations standing " << standing_annotations
    << ", skipped scans: empty " << empty_scans << ", no pose " << pose_not_covered
    << ", time backwards " << time_backwards
    << "; vr_comp (file) vs own compensation from odometry: median " << comp_diff_median_mps
    << " m/s, p95 " << comp_diff_p95_mps << " m/s; pcd: " << pcd.summary();
  return s.str();
}

std::string nuScenesVersionDir(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return "";
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (e.is_directory(ec) && fs::is_regular_file(e.path() / "scene.json", ec)) {
      found.push_back(e.path().string());
    }
  }
  if (found.empty()) return "";
  std::sort(found.begin(), found.end());
  return found.front();
}

std::vector<std::string> nuScenesSceneNames(const std::string& root) {
  const std::string version = nuScenesVersionDir(root);
  if (version.empty()) throw FormatError(root, "not a nuScenes root (no v1.0-*/scene.json)");
  const Table scenes = loadTable(version, "scene");
  std::vector<std::string> names;
  for (const json& row : scenes.rows) names.push_back(str(row, "name", scenes));
  return names;
}

struct NuScenesScene::Impl {
  std::string name;
  NuScenesOptions options;
  bool sweeps = false;
  std::vector<SensorMount> sensors;
  std::map<int, std::string> channel_of;
  std::vector<radarscenes::OdometrySample> odometry;
  std::vector<ScanEntry> scans;
  std::vector<std::int64_t> timestamps;
  std::vector<Instance> instances;
  std::size_t position = 0;
  std::int64_t last_delivered_us = 0;
  bool delivered_any = false;
  std::vector<double> comp_diffs;
  NuScenesStats stats;

  /// The agreement percentiles, computed when the statistics are read (not per scan).
  void finishStats() {
    stats.comp_diff_median_mps = percentileLinear(comp_diffs, 50.0);
    stats.comp_diff_p95_mps = percentileLinear(comp_diffs, 95.0);
  }
};

NuScenesScene::NuScenesScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NuScenesScene::NuScenesScene(NuScenesScene&&) noexcept = default;
NuScenesScene& NuScenesScene::operator=(NuScenesScene&&) noexcept = default;
NuScenesScene::~NuScenesScene() = default;

NuScenesScene NuScenesScene::open(const std::string& root, const std::string& scene_name,
                                  const NuScenesOptions& options) {
  const std::string version = nuScenesVersionDir(root);
  if (version.empty()) throw FormatError(root, "not a nuScenes root (no v1.0-*/scene.json)");
  auto impl = std::make_unique<Impl>();
  impl->name = scene_name;
  impl->options = options;

  std::vector<std::string> channels = options.channels;
  const auto& all = nuScenesRadarChannels();
  if (channels.empty()) channels = all;
  for (const std::string& c : channels) {
    if (std::find(all.begin(), all.end(), c) == all.end()) {
      throw FormatError(root, "unknown radar channel '" + c +
                                  "' (known: RADAR_FRONT, "
                                  "RADAR_FRONT_LEFT, RADAR_FRONT_RIGHT, RADAR_BACK_LEFT, "
                                  "RADAR_BACK_RIGHT)");
    }
  }
  auto sensorIdOf = [&all](const std::string& c) {
    return static_cast<int>(std::find(all.begin(), all.end(), c) - all.begin()) + 1;
  };

  const Table scene_t = loadTable(version, "scene");
  const Table sample_t = loadTable(version, "sample");
  const Table sd_t = loadTable(version, "sample_data");
  const Table pose_t = loadTable(version, "ego_pose");
  const Table calib_t = loadTable(version, "calibrated_sensor");
  const Table sensor_t = loadTable(version, "sensor");
  const Table ann_t = loadTable(version, "sample_annotation");
  const Table inst_t = loadTable(version, "instance");
  const Table cat_t = loadTable(version, "category");
  const Table attr_t = loadTable(version, "attribute");

  std::string scene_token;
  for (const json& row : scene_t.rows) {
    if (str(row, "name", scene_t) == scene_name) scene_token = str(row, "token", scene_t);
  }
  if (scene_token.empty()) throw FormatError(scene_t.file, "no scene named '" + scene_name + "'");

  std::unordered_map<std::string, std::int64_t> sample_time;  // samples of this scene
  for (const json& row : sample_t.rows) {
    if (str(row, "scene_token", sample_t) == scene_token) {
      sample_time.emplace(str(row, "token", sample_t), integer(row, "timestamp", sample_t));
    }
  }
  if (sample_time.empty())
    throw FormatError(sample_t.file, "scene '" + scene_name + "' has no sample");

  // Radar sample_data rows of the scene, by channel.
  std::vector<ScanEntry> key, sweep;
  std::map<int, SensorMount> mounts;
  const std::set<std::string> wanted(channels.begin(), channels.end());
  for (const json& row : sd_t.rows) {
    const std::string token = str(row, "token", sd_t);
    if (sample_time.find(str(row, "sample_token", sd_t)) == sample_time.end()) continue;
    const json& calib =
        calib_t.at(str(row, "calibrated_sensor_token", sd_t), "sample_data '" + token + "'");
    const json& sensor = sensor_t.at(str(calib, "sensor_token", calib_t),
                                     "calibrated_sensor '" + str(calib, "token", calib_t) + "'");
    const std::string channel = str(sensor, "channel", sensor_t);
    if (!startsWith(channel, "RADAR_")) continue;
    if (std::find(all.begin(), all.end(), channel) == all.end()) {
      throw FormatError(sensor_t.file, "unknown radar channel '" + channel + "'");
    }
    if (wanted.count(channel) == 0) continue;
    pose_t.at(str(row, "ego_pose_token", sd_t), "sample_data '" + token + "'");
    ScanEntry e;
    e.timestamp_us = integer(row, "timestamp", sd_t);
    e.sensor_id = sensorIdOf(channel);
    e.token = token;
    e.file = (fs::path(root) / str(row, "filename", sd_t)).string();
    SensorMount m = options.coverage;
    m.id = e.sensor_id;
    const std::vector<double> tr = numbers(calib, "translation", 3, calib_t);
    m.x_m = tr[0];
    m.y_m = tr[1];
    m.yaw_rad = yawOf(numbers(calib, "rotation", 4, calib_t));
    e.mount = m;
    mounts.emplace(e.sensor_id, m);
    impl->channel_of[e.sensor_id] = channel;
    const json& kf =
        radarscenes::json_util::member(row, "is_key_frame", sd_t.file, "row '" + token + "'");
    (kf.is_boolean() && kf.get<bool>() ? key : sweep).push_back(std::move(e));
  }
  impl->sweeps = options.use_sweeps && !sweep.empty();
  std::vector<ScanEntry> scans = key;
  if (impl->sweeps) scans.insert(scans.end(), sweep.begin(), sweep.end());
  std::stable_sort(scans.begin(), scans.end(), [](const ScanEntry& a, const ScanEntry& b) {
    return a.timestamp_us < b.timestamp_us;
  });
  if (scans.empty()) {
    throw FormatError(sd_t.file, "scene '" + scene_name + "' has no radar sample_data row");
  }
  for (const ScanEntry& e : scans) {
    if (!fs::is_regular_file(e.file)) {
      throw FormatError(e.file, "missing sample file (sample_data '" + e.token + "')");
    }
  }
  for (const auto& [id, m] : mounts) impl->sensors.push_back(m);

  // Ego poses over the scans' span (and a margin for the velocity window).
  const std::int64_t margin_us = 1000000;
  const std::int64_t t0 = scans.front().timestamp_us - margin_us;
  const std::int64_t t1 = scans.back().timestamp_us + margin_us;
  std::vector<radarscenes::OdometrySample> poses;
  for (const json& row : pose_t.rows) {
    const std::int64_t t = integer(row, "timestamp", pose_t);
    if (t < t0 || t > t1) continue;
    const std::vector<double> tr = numbers(row, "translation", 3, pose_t);
    radarscenes::OdometrySample s;
    s.timestamp_us = t;
    s.x_seq_m = tr[0];
    s.y_seq_m = tr[1];
    s.yaw_seq_rad = yawOf(numbers(row, "rotation", 4, pose_t));
    poses.push_back(s);
  }
  std::sort(poses.begin(), poses.end(),
            [](const auto& a, const auto& b) { return a.timestamp_us < b.timestamp_us; });
  poses.erase(
      std::unique(poses.begin(), poses.end(),
                  [](const auto& a, const auto& b) { return a.timestamp_us == b.timestamp_us; }),
      poses.end());
  if (poses.size() < 2) {
    throw FormatError(pose_t.file, "fewer than two ego poses over scene '" + scene_name + "'");
  }
  // Speed along the heading and yaw rate: central difference over velocity_window_s.
  const auto half_us = static_cast<std::int64_t>(std::llround(options.velocity_window_s * 5e5));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::int64_t t = poses[i].timestamp_us;
    auto lo = std::lower_bound(poses.begin(), poses.end(), t - half_us,
                               [](const auto& s, std::int64_t v) { return s.timestamp_us < v; });
    auto hi = std::upper_bound(poses.begin(), poses.end(), t + half_us,
                               [](std::int64_t v, const auto& s) { return v < s.timestamp_us; });
    if (hi != poses.begin()) --hi;
    if (lo >= hi) {
      lo = poses.begin() + static_cast<std::ptrdiff_t>(i == 0 ? 0 : i - 1);
      hi = poses.begin() + static_cast<std::ptrdiff_t>(std::min(i + 1, poses.size() - 1));
    }
    const double dt = secondsBetween(lo->timestamp_us, hi->timestamp_us);
    if (dt <= 0.0) continue;
    const double dx = hi->x_seq_m - lo->x_seq_m, dy = hi->y_seq_m - lo->y_seq_m;
    const double heading = poses[i].yaw_seq_rad;
    poses[i].vx_mps = (dx * std::cos(heading) + dy * std::sin(heading)) / dt;
    poses[i].yaw_rate_rps = rdogm::wrapPi(hi->yaw_seq_rad - lo->yaw_seq_rad) / dt;
  }
  impl->odometry = std::move(poses);

  // Annotations of the scene's samples, grouped by instance.
  std::unordered_map<std::string, std::size_t> inst_index;
  for (const json& row : ann_t.rows) {
    const auto st = sample_time.find(str(row, "sample_token", ann_t));
    if (st == sample_time.end()) continue;
    const std::string token = str(row, "token", ann_t);
    const std::string inst_token = str(row, "instance_token", ann_t);
    auto [it, fresh] = inst_index.emplace(inst_token, impl->instances.size());
    if (fresh) {
      const json& inst = inst_t.at(inst_token, "sample_annotation '" + token + "'");
      const json& cat =
          cat_t.at(str(inst, "category_token", inst_t), "instance '" + inst_token + "'");
      Instance in;
      in.token = inst_token;
      in.category = str(cat, "name", cat_t);
      in.label_id = radarScenesLabelOf(in.category);
      impl->instances.push_back(std::move(in));
    }
    Annotation a;
    a.timestamp_us = st->second;
    const std::vector<double> tr = numbers(row, "translation", 3, ann_t);
    const std::vector<double> size = numbers(row, "size", 3, ann_t);  // w, l, h
    a.x = tr[0];
    a.y = tr[1];
    a.z = tr[2];
    a.w = size[0];
    a.l = size[1];
    a.h = size[2];
    a.yaw = yawOf(numbers(row, "rotation", 4, ann_t));
    const json& attrs =
        radarscenes::json_util::member(row, "attribute_tokens", ann_t.file, "row '" + token + "'");
    if (!attrs.is_array()) {
      throw FormatError(ann_t.file, "row '" + token + "' field 'attribute_tokens' is not a list");
    }
    for (const json& at : attrs) {
      if (!at.is_string()) {
        throw FormatError(ann_t.file, "row '" + token + "' attribute token is not a string");
      }
      const std::string name = str(
          attr_t.at(at.get<std::string>(), "sample_annotation '" + token + "'"), "name", attr_t);
      if (name == "vehicle.moving" || name == "pedestrian.moving") a.moving = true;
      if (name == "cycle.with_rider") a.with_rider = true;
    }
    impl->instances[it->second].annotations.push_back(a);
  }
  for (Instance& in : impl->instances) {
    auto& an = in.annotations;
    std::sort(an.begin(), an.end(), [](const Annotation& a, const Annotation& b) {
      return a.timestamp_us < b.timestamp_us;
    });
    // Speed of each annotation's centre to its neighbouring annotations. A cycle with a rider
    // moves when its centre does; a box labelled moving whose centre stands is static.
    const bool has_neighbours = an.size() >= 2;
    std::vector<double> speed(an.size(), 0.0);
    for (std::size_t k = 0; has_neighbours && k < an.size(); ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < an.size() ? k + 1 : k;
      const double dt = secondsBetween(an[a].timestamp_us, an[b].timestamp_us);
      if (dt > 0.0) speed[k] = std::hypot(an[b].x - an[a].x, an[b].y - an[a].y) / dt;
    }
    for (std::size_t k = 0; k < an.size(); ++k) {
      if (an[k].moving) {
        if (has_neighbours && speed[k] < options.standing_speed_mps) {
          an[k].moving = false;
          ++impl->stats.standing_annotations;
        }
      } else if (an[k].with_rider && has_neighbours) {
        an[k].moving = speed[k] > options.cycle_moving_speed_mps;
      }
    }
  }
  impl->scans = std::move(scans);
  for (const ScanEntry& e : impl->scans) impl->timestamps.push_back(e.timestamp_us);
  return NuScenesScene(std::move(impl));
}

const std::string& NuScenesScene::name() const { return impl_->name; }
bool NuScenesScene::sweeps() const { return impl_->sweeps; }
const std::vector<SensorMount>& NuScenesScene::sensors() const { return impl_->sensors; }
std::string NuScenesScene::channelOf(int sensor_id) const {
  const auto it = impl_->channel_of.find(sensor_id);
  return it == impl_->channel_of.end() ? std::string() : it->second;
}
const std::vector<radarscenes::OdometrySample>& NuScenesScene::odometry() const {
  return impl_->odometry;
}
const std::vector<std::int64_t>& NuScenesScene::scanTimestamps() const { return impl_->timestamps; }
const NuScenesStats& NuScenesScene::stats() const {
  impl_->finishStats();
  return impl_->stats;
}

std::vector<NuScenesBox> NuScenesScene::movingBoxesAt(std::int64_t t) const {
  std::vector<NuScenesBox> out;
  for (const Instance& in : impl_->instances) {
    const auto& an = in.annotations;
    if (an.empty() || t < an.front().timestamp_us || t > an.back().timestamp_us) continue;
    const auto it =
        std::lower_bound(an.begin(), an.end(), t,
                         [](const Annotation& a, std::int64_t v) { return a.timestamp_us < v; });
    // Bracketing annotations a (at or before t) and b (at or after t).
    const Annotation& b = *it;
    const Annotation& a = (it->timestamp_us == t || it == an.begin()) ? *it : *(it - 1);
    if (!a.moving && !b.moving) continue;  // moving at either end: moving in between
    NuScenesBox box;
    box.instance = in.token;
    box.category = in.category;
    box.label_id = in.label_id;
    const double span = secondsBetween(a.timestamp_us, b.timestamp_us);
    const double f = span > 0.0 ? secondsBetween(a.timestamp_us, t) / span : 0.0;
    box.x_m = a.x + f * (b.x - a.x);
    box.y_m = a.y + f * (b.y - a.y);
    box.z_m = a.z + f * (b.z - a.z);
    box.width_m = a.w + f * (b.w - a.w);
    box.length_m = a.l + f * (b.l - a.l);
    box.height_m = a.h + f * (b.h - a.h);
    box.yaw_rad = rdogm::wrapPi(a.yaw + f * rdogm::wrapPi(b.yaw - a.yaw));
    // Velocity from the bracketing pair, or from the neighbours at an exact annotation.
    const Annotation* p = &a;
    const Annotation* q = &b;
    if (span <= 0.0) {
      const std::size_t k = static_cast<std::size_t>(it - an.begin());
      p = &an[k == 0 ? 0 : k - 1];
      q = &an[k + 1 < an.size() ? k + 1 : k];
    }
    const double dt = secondsBetween(p->timestamp_us, q->timestamp_us);
    if (dt > 0.0) {
      box.vx_mps = (q->x - p->x) / dt;
      box.vy_mps = (q->y - p->y) / dt;
    }
    out.push_back(std::move(box));
  }
  return out;
}

bool NuScenesScene::next(radarscenes::ScanRecord& out) {
  Impl& s = *impl_;
  const double max_gap_us = s.options.max_pose_gap_s * 1e6;
  while (s.position < s.scans.size()) {
    const ScanEntry& e = s.scans[s.position];
    const std::size_t index = s.position++;
    if (s.delivered_any && e.timestamp_us <= s.last_delivered_us) {
      ++s.stats.time_backwards;
      continue;
    }
    const std::size_t pose = radarscenes::closestOdometryIndex(s.odometry, e.timestamp_us);
    if (std::abs(static_cast<double>(s.odometry[pose].timestamp_us - e.timestamp_us)) >
        max_gap_us) {
      ++s.stats.pose_not_covered;
      continue;
    }
    const RadarPcd pcd = readRadarPcd(e.file, s.options.filter);
    s.stats.pcd += pcd.stats;
    out = radarscenes::ScanRecord{};
    out.scan.timestamp_us = e.timestamp_us;
    out.scan.sensor = e.mount;
    out.scan.ego = radarscenes::interpolateEgo(s.odometry, e.timestamp_us);
    out.scene_index = index;
    out.odometry_timestamp_us = s.odometry[pose].timestamp_us;
    out.odometry_index = static_cast<std::int64_t>(pose);
    const std::vector<NuScenesBox> boxes = movingBoxesAt(e.timestamp_us);
    const double margin = s.options.box_margin_m;
    for (const RadarPcdPoint& p : pcd.points) {
      const double r = std::hypot(p.x_m, p.y_m);
      if (!(r > 0.0)) continue;
      Detection d;
      d.range_m = r;
      d.azimuth_rad = std::atan2(p.y_m, p.x_m);
      d.rcs_dbsm = p.rcs_dbsm;
      d.range_rate_mps = (p.x_m * p.vx_mps + p.y_m * p.vy_mps) / r;
      radarscenes::sensorToCar(e.mount, r, d.azimuth_rad, d.x_m, d.y_m);
      const double own =
          radarscenes::compensateRangeRate(e.mount, out.scan.ego, d.range_rate_mps, d.azimuth_rad);
      if (pcd.has_compensated_velocity) {
        const double file = (p.x_m * p.vx_comp_mps + p.y_m * p.vy_comp_mps) / r;
        s.comp_diffs.push_back(std::abs(file - own));
        d.range_rate_compensated_mps = s.options.recompute_compensated ? own : file;
      } else {
        d.range_rate_compensated_mps = own;
      }
      radarscenes::DetectionLabel label;
      rdogm::vehicleToWorld(out.scan.ego, d.x_m, d.y_m, label.x_seq_m, label.y_seq_m);
      for (const NuScenesBox& b : boxes) {
        const double dx = label.x_seq_m - b.x_m, dy = label.y_seq_m - b.y_m;
        const double c = std::cos(b.yaw_rad), sn = std::sin(b.yaw_rad);
        const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
        if (std::abs(lx) <= 0.5 * b.length_m + margin && std::abs(ly) <= 0.5 * b.width_m + margin) {
          label.track_id = b.instance;
          label.label_id = b.label_id;
          ++s.stats.labelled_points;
          break;
        }
      }
      out.scan.detections.push_back(d);
      out.labels.push_back(std::move(label));
    }
    if (out.scan.detections.empty()) {
      ++s.stats.empty_scans;
      continue;
    }
    ++s.stats.scans;
    s.stats.detections += out.scan.detections.size();
    s.last_delivered_us = e.timestamp_us;
    s.delivered_any = true;
    return true;
  }
  return false;
}

NuScenesConversion convertNuScenesScene(NuScenesScene& scene, const std::string& out_root,
                                        bool boxes_gt) {
  NuScenesConversion c;
  const fs::path root(out_root);
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) throw FormatError(out_root, "cannot create directory (" + ec.message() + ")");
  radarscenes::writeSensorsJson((root / "sensors.json").string(), scene.sensors(), true);
  c.sequence_dir = (root / scene.name()).string();
  radarscenes::SequenceWriter writer(c.sequence_dir, scene.name(), "validation");
  writer.setOdometry(scene.odometry());
  std::unique_ptr<radarscenes::ObjectsGtWriter> gt;
  if (boxes_gt) {
    gt = std::make_unique<radarscenes::ObjectsGtWriter>(
        (fs::path(c.sequence_dir) / "objects_gt.csv").string());
  }
  radarscenes::ScanRecord rec;
  while (scene.next(rec)) {
    writer.appendScan(rec.scan.timestamp_us, rec.scan.sensor.id, radarscenes::rowsFromScan(rec));
    if (gt) {
      for (const NuScenesBox& b : scene.movingBoxesAt(rec.scan.timestamp_us)) {
        radarscenes::GtObject g;
        g.timestamp_us = rec.scan.timestamp_us;
        g.track_id = b.instance;
        g.label_id = b.label_id;
        g.x_seq_m = b.x_m;
        g.y_seq_m = b.y_m;
        g.vx_seq_mps = b.vx_mps;
        g.vy_seq_mps = b.vy_mps;
        g.length_m = b.length_m;
        g.width_m = b.width_m;
        g.yaw_seq_rad = b.yaw_rad;
        gt->write(g);
        ++c.gt_rows;
      }
    }
  }
  writer.finish();
  if (gt) gt->close();
  c.scans = writer.scansWritten();
  c.rows = writer.rowsWritten();
  radarscenes::writeSequencesJson((root / "sequences.json").string(),
                                  {radarscenes::SequenceInfo{scene.name(), "validation"}},
                                  {c.scans});
  return c;
}

}  // namespace rdogm::dataset
