#include "rdogm/sim/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace rdogm::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  YAML::Node load() const {
    try {
      return YAML::LoadFile(file_);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(file_ + ": cannot read YAML (" + e.msg + ")");
    }
  }
  [[noreturn]] void fail(const std::string& where, const std::string& msg) const {
    throw std::runtime_error(file_ + ": " + where + ": " + msg);
  }
  template <typename T>
  T get(const YAML::Node& n, const std::string& key, const std::string& where) const {
    if (!n[key]) fail(where, "missing key '" + key + "'");
    try {
      return n[key].as<T>();
    } catch (const YAML::Exception&) {
      fail(where, "bad value for '" + key + "'");
    }
  }
  template <typename T>
  T opt(const YAML::Node& n, const std::string& key, T fallback, const std::string& where) const {
    if (!n[key]) return fallback;
    return get<T>(n, key, where);
  }
  /// Angle from key_deg or key_rad.
  double angle(const YAML::Node& n, const std::string& key, double fallback_rad,
               const std::string& where) const {
    if (n[key + "_rad"]) return get<double>(n, key + "_rad", where);
    if (n[key + "_deg"]) return get<double>(n, key + "_deg", where) * kDegToRad;
    return fallback_rad;
  }
  Range range(const YAML::Node& n, const std::string& key, const std::string& where,
              double scale = 1.0) const {
    const auto v = get<std::vector<double>>(n, key, where);
    if (v.size() != 2 || v[1] < v[0]) fail(where, "'" + key + "' must be [lo, hi] with lo <= hi");
    return {v[0] * scale, v[1] * scale};
  }

 private:
  std::string file_;
};

}  // namespace

const ObjectProfile& SensorsConfig::profile(const std::string& name) const {
  const auto it = profiles.find(name);
  if (it == profiles.end()) throw std::runtime_error("unknown object profile '" + name + "'");
  return it->second;
}

SensorsConfig loadSensorsConfig(const std::string& path) {
  const Reader r(path);
  const YAML::Node root = r.load();
  SensorsConfig c;
  const YAML::Node sets = root["sensor_sets"];
  if (!sets || !sets.IsMap()) r.fail("top level", "missing map 'sensor_sets'");
  for (const auto& kv : sets) {
    const std::string set = kv.first.as<std::string>();
    if (!kv.second.IsSequence()) r.fail("sensor_sets." + set, "not a list");
    std::vector<SimSensor> sensors;
    for (const auto& n : kv.second) {
      const std::string where = "sensor_sets." + set;
      SimSensor s;
      s.mount.id = r.get<int>(n, "id", where);
      s.name = r.opt<std::string>(n, "name", "radar_" + std::to_string(s.mount.id), where);
      s.mount.x_m = r.get<double>(n, "x_m", where);
      s.mount.y_m = r.get<double>(n, "y_m", where);
      if (!n["yaw_rad"] && !n["yaw_deg"]) r.fail(where, "missing key 'yaw_deg' or 'yaw_rad'");
      s.mount.yaw_rad = r.angle(n, "yaw", 0.0, where);
      s.mount.fov_half_rad = r.angle(n, "fov_half", s.mount.fov_half_rad, where);
      s.mount.min_range_m = r.get<double>(n, "min_range_m", where);
      s.mount.max_range_m = r.get<double>(n, "max_range_m", where);
      s.mount.range_std_m = r.get<double>(n, "range_std_m", where);
      s.mount.azimuth_std_rad = r.angle(n, "azimuth_std", s.mount.azimuth_std_rad, where);
      s.mount.range_rate_std_mps = r.get<double>(n, "range_rate_std_mps", where);
      s.rate_hz = r.get<double>(n, "rate_hz", where);
      s.phase_s = r.get<double>(n, "phase_s", where);
      if (s.rate_hz <= 0.0) r.fail(where, "rate_hz must be > 0");
      if (s.mount.fov_half_rad <= 0.0 || s.mount.fov_half_rad >= M_PI / 2) {
        r.fail(where, "fov_half must be in (0, 90) deg");
      }
      sensors.push_back(s);
    }
    c.sensor_sets[set] = sensors;
  }
  const YAML::Node rm = root["radar_model"];
  if (!rm) r.fail("top level", "missing map 'radar_model'");
  c.radar.reference_rcs_dbsm = r.get<double>(rm, "reference_rcs_dbsm", "radar_model");
  c.radar.azimuth_std_max_factor = r.get<double>(rm, "azimuth_std_max_factor", "radar_model");
  c.radar.occlusion_margin_m = r.get<double>(rm, "occlusion_margin_m", "radar_model");
  c.radar.timestamp_jitter_s = r.get<double>(rm, "timestamp_jitter_s", "radar_model");
  c.radar.scan_miss_probability = r.get<double>(rm, "scan_miss_probability", "radar_model");
  const YAML::Node cl = rm["clutter"];
  if (!cl) r.fail("radar_model", "missing map 'clutter'");
  const std::string cw = "radar_model.clutter";
  c.radar.clutter.mean_per_scan = r.get<double>(cl, "mean_per_scan", cw);
  c.radar.clutter.max_range_fraction = r.get<double>(cl, "max_range_fraction", cw);
  c.radar.clutter.rcs_mean_dbsm = r.get<double>(cl, "rcs_mean_dbsm", cw);
  c.radar.clutter.rcs_std_dbsm = r.get<double>(cl, "rcs_std_dbsm", cw);
  c.radar.clutter.ghost_fraction = r.get<double>(cl, "ghost_fraction", cw);
  c.radar.clutter.ghost_speed_std_mps = r.get<double>(cl, "ghost_speed_std_mps", cw);
  c.radar.clutter.ghost_label_id = r.get<int>(cl, "ghost_label_id", cw);
  const YAML::Node profiles = root["profiles"];
  if (!profiles || !profiles.IsMap()) r.fail("top level", "missing map 'profiles'");
  for (const auto& kv : profiles) {
    ObjectProfile p;
    p.name = kv.first.as<std::string>();
    const std::string where = "profiles." + p.name;
    const YAML::Node& n = kv.second;
    p.label_id = r.get<int>(n, "label_id", where);
    p.length_m = r.get<double>(n, "length_m", where);
    p.width_m = r.get<double>(n, "width_m", where);
    p.points_min = r.get<double>(n, "points_min", where);
    p.points_per_rad = r.get<double>(n, "points_per_rad", where);
    p.points_max = r.get<double>(n, "points_max", where);
    p.p_detect = r.get<double>(n, "p_detect", where);
    p.rcs_mean_dbsm = r.get<double>(n, "rcs_mean_dbsm", where);
    p.rcs_std_dbsm = r.get<double>(n, "rcs_std_dbsm", where);
    p.velocity_spread_mps = r.get<double>(n, "velocity_spread_mps", where);
    p.incidence_floor = r.get<double>(n, "incidence_floor", where);
    if (p.label_id < 0 || p.label_id > 11) r.fail(where, "label_id must be 0..11");
    c.profiles[p.name] = p;
  }
  return c;
}

ScenarioConfig loadScenarioConfig(const std::string& path) {
  const Reader r(path);
  const YAML::Node root = r.load();
  ScenarioConfig c;
  const std::string top = "top level";
  c.name = r.get<std::string>(root, "scenario", top);
  c.sequence_name = r.opt<std::string>(root, "sequence_name", c.sequence_name, top);
  c.category = r.opt<std::string>(root, "category", c.category, top);
  if (c.category != "train" && c.category != "validation") {
    r.fail(top, "category must be train or validation");
  }
  c.duration_s = r.get<double>(root, "duration_s", top);
  c.sensor_set = r.opt<std::string>(root, "sensors", c.sensor_set, top);
  c.time_origin_us = r.get<std::int64_t>(root, "time_origin_us", top);
  c.odometry_rate_hz = r.get<double>(root, "odometry_rate_hz", top);
  if (c.odometry_rate_hz <= 0.0) r.fail(top, "odometry_rate_hz must be > 0");
  const YAML::Node wo = root["world_origin"];
  if (!wo) r.fail(top, "missing map 'world_origin'");
  c.world_origin.x_m = r.get<double>(wo, "x_m", "world_origin");
  c.world_origin.y_m = r.get<double>(wo, "y_m", "world_origin");
  c.world_origin.yaw_rad = r.angle(wo, "yaw", 0.0, "world_origin");
  const YAML::Node ego = root["ego"];
  if (!ego) r.fail(top, "missing map 'ego'");
  c.ego_initial_speed_mps = r.get<double>(ego, "initial_speed_mps", "ego");
  if (ego["segments"]) {
    for (const auto& n : ego["segments"]) {
      EgoSegment s;
      s.duration_s = r.get<double>(n, "duration_s", "ego.segments");
      s.accel_mps2 = r.opt<double>(n, "accel_mps2", 0.0, "ego.segments");
      s.yaw_rate_rps = r.opt<double>(n, "yaw_rate_deg_s", 0.0, "ego.segments") * kDegToRad;
      c.ego_segments.push_back(s);
    }
  }
  if (root["objects"]) {
    for (const auto& n : root["objects"]) {
      ObjectSpec o;
      o.profile = r.get<std::string>(n, "profile", "objects");
      o.x_m = r.get<double>(n, "x_m", "objects");
      o.y_m = r.get<double>(n, "y_m", "objects");
      o.heading_rad = r.angle(n, "heading", 0.0, "objects");
      o.speed_mps = r.get<double>(n, "speed_mps", "objects");
      o.yaw_rate_rps = r.opt<double>(n, "yaw_rate_deg_s", 0.0, "objects") * kDegToRad;
      o.start_s = r.opt<double>(n, "start_s", o.start_s, "objects");
      o.end_s = r.opt<double>(n, "end_s", o.end_s, "objects");
      c.objects.push_back(o);
    }
  }
  const YAML::Node st = root["static"];
  if (st) {
    if (st["boxes"]) {
      for (const auto& n : st["boxes"]) {
        StaticSpec s;
        s.profile = r.get<std::string>(n, "profile", "static.boxes");
        s.x_m = r.get<double>(n, "x_m", "static.boxes");
        s.y_m = r.get<double>(n, "y_m", "static.boxes");
        s.heading_rad = r.angle(n, "heading", 0.0, "static.boxes");
        s.length_m = r.opt<double>(n, "length_m", 0.0, "static.boxes");
        s.width_m = r.opt<double>(n, "width_m", 0.0, "static.boxes");
        c.statics.push_back(s);
      }
    }
    if (st["poles"]) {
      for (const auto& n : st["poles"]) {
        StaticSpec s;
        s.profile = "pole";
        s.x_m = r.get<double>(n, "x_m", "static.poles");
        s.y_m = r.get<double>(n, "y_m", "static.poles");
        c.statics.push_back(s);
      }
    }
    if (st["walls"]) {
      for (const auto& n : st["walls"]) {
        const double x0 = r.get<double>(n, "x0_m", "static.walls");
        const double y0 = r.get<double>(n, "y0_m", "static.walls");
        const double x1 = r.get<double>(n, "x1_m", "static.walls");
        const double y1 = r.get<double>(n, "y1_m", "static.walls");
        StaticSpec s;
        s.profile = "wall";
        s.x_m = 0.5 * (x0 + x1);
        s.y_m = 0.5 * (y0 + y1);
        s.heading_rad = std::atan2(y1 - y0, x1 - x0);
        s.length_m = std::hypot(x1 - x0, y1 - y0);
        s.width_m = r.opt<double>(n, "thickness_m", 0.0, "static.walls");
        c.statics.push_back(s);
      }
    }
  }
  const YAML::Node street = root["street"];
  if (street) {
    StreetSpec& s = c.street;
    const std::string w = "street";
    s.enabled = true;
    s.x_start_m = r.get<double>(street, "x_start_m", w);
    s.x_end_m = r.get<double>(street, "x_end_m", w);
    s.side_streets_x_m = r.opt<std::vector<double>>(street, "side_streets_x_m", {}, w);
    s.side_street_width_m = r.opt<double>(street, "side_street_width_m", 0.0, w);
    const YAML::Node walls = street["walls"];
    if (walls) {
      s.wall_sides_y_m = r.get<std::vector<double>>(walls, "sides_y_m", "street.walls");
      s.wall_segment_length_m = r.range(walls, "segment_length_m", "street.walls");
      s.wall_gap_m = r.range(walls, "gap_m", "street.walls");
      s.wall_thickness_m = r.get<double>(walls, "thickness_m", "street.walls");
    }
    const YAML::Node poles = street["poles"];
    if (poles) {
      s.pole_sides_y_m = r.get<std::vector<double>>(poles, "sides_y_m", "street.poles");
      s.pole_spacing_m = r.range(poles, "spacing_m", "street.poles");
    }
    const YAML::Node parked = street["parked_cars"];
    if (parked) {
      s.parked_sides_y_m = r.get<std::vector<double>>(parked, "sides_y_m", "street.parked_cars");
      s.parked_gap_m = r.range(parked, "gap_m", "street.parked_cars");
      s.parked_length_m = r.range(parked, "length_m", "street.parked_cars");
      s.parked_probability = r.get<double>(parked, "probability", "street.parked_cars");
    }
  }
  if (root["traffic"]) {
    for (const auto& n : root["traffic"]) {
      TrafficGroup g;
      g.profile = r.get<std::string>(n, "profile", "traffic");
      g.count = r.get<int>(n, "count", "traffic");
      g.x_m = r.range(n, "x_m", "traffic");
      g.y_m = r.range(n, "y_m", "traffic");
      g.heading_rad = r.range(n, "heading_deg", "traffic", kDegToRad);
      g.speed_mps = r.range(n, "speed_mps", "traffic");
      c.traffic.push_back(g);
    }
  }
  return c;
}

std::string defaultConfigDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("RDOGM_CONFIG_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path candidate = exe.parent_path().parent_path().parent_path() / "config";
    if (fs::is_directory(candidate / "sim", ec)) return candidate.string();
  }
  return RDOGM_CONFIG_DIR;
}

}  // namespace rdogm::sim
