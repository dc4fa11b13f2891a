// The core of dogm_bridge --ros2-input (see ros2_input.hpp).
#include "rdogm/bridge/ros2_input.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "rdogm/common/config.hpp"
#include "rdogm/common/frames.hpp"
#include "rdogm/radarscenes/geometry.hpp"

namespace rdogm::bridge {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

Ros2Sensor radarScenesSensor(int id, double x_m, double y_m, double yaw_rad) {
  Ros2Sensor s;
  s.mount.id = id;
  s.mount.x_m = x_m;
  s.mount.y_m = y_m;
  s.mount.yaw_rad = yaw_rad;
  s.mount.fov_half_rad = 70.0 * kDegToRad;
  s.mount.max_range_m = 100.0;
  s.mount.min_range_m = 0.5;
  return s;
}

/// `<stem>_rad`, or `<stem>_deg` converted; unchanged when neither is there.
void readAngle(config::Section& n, const std::string& stem, double& out_rad) {
  double v = 0.0;
  if (n.get(stem + "_rad", v)) {
    out_rad = v;
  } else if (n.get(stem + "_deg", v)) {
    out_rad = v * kDegToRad;
  }
}

void readRangeRate(config::Section& n, RangeRateKind& kind) {
  std::string v = kind == RangeRateKind::kRaw ? "raw" : "compensated";
  n.get("range_rate", v);
  if (v == "raw") {
    kind = RangeRateKind::kRaw;
  } else if (v == "compensated") {
    kind = RangeRateKind::kCompensated;
  } else {
    n.fail("range_rate", "must be 'raw' or 'compensated', not '" + v + "'");
  }
}

void readSensor(config::Section n, RangeRateKind default_kind, Ros2Sensor& s) {
  s.range_rate = default_kind;
  n.get("id", s.mount.id);
  n.get("x_m", s.mount.x_m);
  n.get("y_m", s.mount.y_m);
  readAngle(n, "yaw", s.mount.yaw_rad);
  readAngle(n, "fov_half", s.mount.fov_half_rad);
  readAngle(n, "azimuth_std", s.mount.azimuth_std_rad);
  n.get("min_range_m", s.mount.min_range_m);
  n.get("max_range_m", s.mount.max_range_m);
  n.get("range_std_m", s.mount.range_std_m);
  n.get("range_rate_std_mps", s.mount.range_rate_std_mps);
  readRangeRate(n, s.range_rate);
  n.finish();
}

}  // namespace

Ros2InputConfig Ros2InputConfig::defaults() {
  Ros2InputConfig c;
  // The RadarScenes mountings (sensors.json of the dataset).
  c.sensors["radar_1"] = radarScenesSensor(1, 3.663, -0.873, -1.48418552);
  c.sensors["radar_2"] = radarScenesSensor(2, 3.86, -0.70, -0.436185662);
  c.sensors["radar_3"] = radarScenesSensor(3, 3.86, 0.70, 0.436);
  c.sensors["radar_4"] = radarScenesSensor(4, 3.663, 0.873, 1.484);
  c.base_link.mount.id = 0;
  c.base_link.mount.fov_half_rad = M_PI;
  c.base_link.mount.min_range_m = 0.0;
  c.base_link.mount.max_range_m = 100.0;
  return c;
}

Ros2InputConfig Ros2InputConfig::fromYamlFile(const std::string& path) {
  constexpr const char* kConfig = "sensors config";
  Ros2InputConfig c = defaults();
  const YAML::Node root = config::loadFile(kConfig, path);
  const config::Source source{kConfig, path, nullptr};
  config::Section r(root, source);
  RangeRateKind kind = RangeRateKind::kRaw;
  readRangeRate(r, kind);
  r.get("max_scan_age_s", c.max_scan_age_s);
  r.get("odometry_wait_s", c.odometry_wait_s);
  r.get("max_extrapolation_s", c.max_extrapolation_s);
  r.get("odometry_history_s", c.odometry_history_s);
  r.get("max_pending_scans", c.max_pending_scans);
  c.base_link.range_rate = kind;
  if (r.has("base_link")) readSensor(r.sub("base_link"), kind, c.base_link);
  for (auto& [name, s] : c.sensors) s.range_rate = kind;
  if (r.has("sensors")) {
    config::Section sensors = r.sub("sensors");
    c.sensors.clear();
    for (const std::string& frame : sensors.keys()) {
      Ros2Sensor s;
      readSensor(sensors.sub(frame), kind, s);
      c.sensors[frame] = s;
    }
  }
  r.finish();
  try {
    c.validate();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what(), prefix = std::string(kConfig) + ": ";
    throw ConfigError(kConfig, path, "", m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m);
  }
  return c;
}

void Ros2InputConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::runtime_error(std::string("sensors config: ") + name + " must be > 0");
    }
  };
  positive(max_scan_age_s, "max_scan_age_s");
  positive(odometry_history_s, "odometry_history_s");
  if (!(odometry_wait_s >= 0.0) || !(max_extrapolation_s >= 0.0)) {
    throw std::runtime_error(
        "sensors config: odometry_wait_s and max_extrapolation_s must be >= 0");
  }
  if (max_pending_scans == 0) throw std::runtime_error("sensors config: max_pending_scans is 0");
  auto check = [](const std::string& name, const Ros2Sensor& s) {
    const SensorMount& m = s.mount;
    for (double v : {m.x_m, m.y_m, m.yaw_rad, m.fov_half_rad, m.min_range_m, m.max_range_m}) {
      if (!std::isfinite(v)) throw std::runtime_error("sensors config: " + name + " is not finite");
    }
    if (!(m.max_range_m > m.min_range_m) || !(m.fov_half_rad > 0.0)) {
      throw std::runtime_error("sensors config: " + name + " has an empty coverage");
    }
  };
  for (const auto& [name, s] : sensors) check(name, s);
  check(kVehicleFrame, base_link);
}

const Ros2Sensor* Ros2InputConfig::find(const std::string& frame_id) const {
  if (frame_id == kVehicleFrame) return &base_link;
  const auto it = sensors.find(frame_id);
  return it == sensors.end() ? nullptr : &it->second;
}

bool OdometryBuffer::push(const OdometrySample& sample) {
  if (!samples_.empty() && sample.timestamp_us <= samples_.back().timestamp_us) return false;
  samples_.push_back(sample);
  while (samples_.size() > 2 && samples_.front().timestamp_us < sample.timestamp_us - history_us_) {
    samples_.pop_front();
  }
  return true;
}

EgoState OdometryBuffer::at(std::int64_t t_us) const {
  auto toEgo = [](const OdometrySample& s) {
    EgoState e;
    e.x_m = s.x_m;
    e.y_m = s.y_m;
    e.yaw_rad = s.yaw_rad;
    e.vx_mps = s.vx_mps;
    e.yaw_rate_rps = s.yaw_rate_rps;
    return e;
  };
  if (t_us <= samples_.front().timestamp_us) return toEgo(samples_.front());
  const auto& last = samples_.back();
  if (t_us >= last.timestamp_us) {
    // Constant speed and yaw rate from the newest sample (exact arc for ω ≠ 0).
    EgoState e = toEgo(last);
    const double dt = static_cast<double>(t_us - last.timestamp_us) * 1e-6;
    const double w = last.yaw_rate_rps;
    if (std::abs(w) < 1e-9) {
      e.x_m += last.vx_mps * dt * std::cos(last.yaw_rad);
      e.y_m += last.vx_mps * dt * std::sin(last.yaw_rad);
    } else {
      const double r = last.vx_mps / w;
      e.x_m += r * (std::sin(last.yaw_rad + w * dt) - std::sin(last.yaw_rad));
      e.y_m -= r * (std::cos(last.yaw_rad + w * dt) - std::cos(last.yaw_rad));
    }
    e.yaw_rad = wrapPi(last.yaw_rad + w * dt);
    return e;
  }
  // First sample later than t (binary search), then linear between it and its predecessor.
  std::size_t lo = 0, hi = samples_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (samples_[mid].timestamp_us <= t_us ? lo : hi) = mid;
  }
  const auto& a = samples_[lo];
  const auto& b = samples_[hi];
  const double f = static_cast<double>(t_us - a.timestamp_us) /
                   static_cast<double>(b.timestamp_us - a.timestamp_us);
  EgoState e;
  e.x_m = a.x_m + f * (b.x_m - a.x_m);
  e.y_m = a.y_m + f * (b.y_m - a.y_m);
  e.yaw_rad = wrapPi(a.yaw_rad + f * wrapPi(b.yaw_rad - a.yaw_rad));
  e.vx_mps = a.vx_mps + f * (b.vx_mps - a.vx_mps);
  e.yaw_rate_rps = a.yaw_rate_rps + f * (b.yaw_rate_rps - a.yaw_rate_rps);
  return e;
}

void Ros2InputCounters::add(const Ros2InputCounters& o) {
  clouds += o.clouds;
  returns += o.returns;
  odometry += o.odometry;
  published += o.published;
  refused += o.refused;
  unknown_frame += o.unknown_frame;
  too_old += o.too_old;
  no_odometry += o.no_odometry;
  extrapolated += o.extrapolated;
  overflow += o.overflow;
  odometry_refused += o.odometry_refused;
  nonfinite_points += o.nonfinite_points;
}

std::string Ros2InputCounters::summary() const {
  std::ostringstream s;
  s << "clouds " << clouds << ", returns " << returns << ", odometry " << odometry << ", published "
    << published << ", refused " << refused << ", unknown_frame " << unknown_frame << ", too_old "
    << too_old << ", no_odometry " << no_odometry << ", extrapolated " << extrapolated
    << ", overflow " << overflow << ", odometry_refused " << odometry_refused
    << ", nonfinite_points " << nonfinite_points;
  return s.str();
}

void assembleScan(const Ros2Sensor& sensor, bool points_in_vehicle_frame,
                  const std::vector<RadarPoint>& points, std::int64_t timestamp_us,
                  const EgoState& ego, RadarScanData& scan) {
  const SensorMount& m = sensor.mount;
  scan.timestamp_us = timestamp_us;
  scan.sensor = m;
  scan.ego = ego;
  scan.detections.clear();
  scan.detections.reserve(points.size());
  const double c = std::cos(m.yaw_rad), s = std::sin(m.yaw_rad);
  for (const auto& p : points) {
    // Planar position relative to the sensor, in the sensor frame.
    double xs = p.x_m, ys = p.y_m;
    if (points_in_vehicle_frame) {
      const double dx = p.x_m - m.x_m, dy = p.y_m - m.y_m;
      xs = c * dx + s * dy;
      ys = -s * dx + c * dy;
    }
    Detection d;
    d.range_m = std::hypot(xs, ys);
    d.azimuth_rad = std::atan2(ys, xs);
    const double range_3d = std::hypot(d.range_m, p.z_m);
    const double cos_el = range_3d > 0.0 ? d.range_m / range_3d : 1.0;
    const double vr_planar = cos_el > 1e-3 ? p.range_rate_mps / cos_el : p.range_rate_mps;
    if (points_in_vehicle_frame) {
      d.x_m = p.x_m;
      d.y_m = p.y_m;
    } else {
      radarscenes::sensorToCar(m, d.range_m, d.azimuth_rad, d.x_m, d.y_m);
    }
    if (sensor.range_rate == RangeRateKind::kRaw) {
      d.range_rate_mps = vr_planar;
      d.range_rate_compensated_mps =
          radarscenes::compensateRangeRate(m, ego, vr_planar, d.azimuth_rad);
    } else {
      d.range_rate_compensated_mps = vr_planar;
      d.range_rate_mps = radarscenes::uncompensateRangeRate(m, ego, vr_planar, d.azimuth_rad);
    }
    d.rcs_dbsm = p.rcs_dbsm;
    scan.detections.push_back(d);
  }
}

Ros2Input::Ros2Input(Ros2InputConfig config)
    : config_(std::move(config)), odometry_(config_.odometry_history_s) {}

void Ros2Input::addOdometry(const OdometrySample& sample) {
  ++period_.odometry;
  if (!odometry_.push(sample)) {
    ++period_.odometry_refused;
    last_problem_ = "odometry sample at " + std::to_string(sample.timestamp_us) +
                    " us is not later than the previous one";
  }
}

void Ros2Input::addRadar(PendingScan scan, bool is_cloud, const std::string& problem,
                         std::size_t nonfinite_points) {
  ++(is_cloud ? period_.clouds : period_.returns);
  period_.nonfinite_points += nonfinite_points;
  if (!problem.empty()) {
    ++period_.refused;
    last_problem_ = problem;
    return;
  }
  // ROS 1 style "/radar_1" names the same frame as "radar_1" (tf2 drops the slash too).
  if (!scan.frame_id.empty() && scan.frame_id.front() == '/') scan.frame_id.erase(0, 1);
  if (config_.find(scan.frame_id) == nullptr) {
    ++period_.unknown_frame;
    last_problem_ = "frame_id '" + scan.frame_id + "' is not in the sensors config";
    return;
  }
  if (pending_.size() >= config_.max_pending_scans) {
    pending_.pop_front();
    ++period_.overflow;
    last_problem_ =
        "more than " + std::to_string(config_.max_pending_scans) + " scans waiting: oldest dropped";
  }
  pending_.push_back(std::move(scan));
}

void Ros2Input::poll(double now_s, std::vector<RadarScanData>& out) {
  const auto max_age_us = static_cast<std::int64_t>(config_.max_scan_age_s * 1e6);
  const auto max_extrapolation_us = static_cast<std::int64_t>(config_.max_extrapolation_s * 1e6);
  while (!pending_.empty()) {
    PendingScan& p = pending_.front();
    bool extrapolate = false;
    if (odometry_.empty() || p.timestamp_us > odometry_.newestUs()) {
      if (now_s - p.received_s < config_.odometry_wait_s) break;  // wait for odometry (FIFO)
      if (odometry_.empty() || p.timestamp_us - odometry_.newestUs() > max_extrapolation_us) {
        ++period_.no_odometry;
        last_problem_ = "no odometry up to the scan at " + std::to_string(p.timestamp_us) +
                        " us (" + p.frame_id + ") within " +
                        std::to_string(config_.odometry_wait_s) + " s";
        pending_.pop_front();
        continue;
      }
      extrapolate = true;
    } else if (p.timestamp_us < odometry_.newestUs() - max_age_us ||
               p.timestamp_us < odometry_.oldestUs()) {
      ++period_.too_old;
      last_problem_ = "scan at " + std::to_string(p.timestamp_us) + " us (" + p.frame_id +
                      ") is older than the newest odometry by more than " +
                      std::to_string(config_.max_scan_age_s) + " s";
      pending_.pop_front();
      continue;
    }
    const Ros2Sensor* sensor = config_.find(p.frame_id);
    out.emplace_back();
    assembleScan(*sensor, p.frame_id == kVehicleFrame, p.points, p.timestamp_us,
                 odometry_.at(p.timestamp_us), out.back());
    if (extrapolate) ++period_.extrapolated;
    ++period_.published;
    pending_.pop_front();
  }
}

Ros2InputCounters Ros2Input::takePeriod() {
  Ros2InputCounters p = period_;
  totals_.add(period_);
  period_ = Ros2InputCounters{};
  return p;
}

std::string Ros2Input::takeLastProblem() { return std::exchange(last_problem_, std::string()); }

}  // namespace rdogm::bridge
