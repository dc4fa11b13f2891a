#include "rdogm/convert/convert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rdogm/common/frames.hpp"

namespace rdogm::convert {

namespace {

bool finite(double v) { return std::isfinite(v); }

/// std::lround(x) for a float 0 <= x <= 255 without the libm call (the grid conversions round a
/// million values per grid): x + 0.5 is exact in double, so truncation is floor(x + 0.5). The same
/// results as before for every float input of quantise and occupancyValue (all 2^32 bit patterns
/// checked); vectorisable.
inline int roundNonNegative(float x) { return static_cast<int>(static_cast<double>(x) + 0.5); }

/// round(255 · p) of p clamped to [0, 1]; NaN and ±inf give 0. Written as selects so that the
/// per-cell loop vectorises (with -fno-trapping-math, see CMakeLists.txt).
std::uint8_t quantise(float p) {
  const bool is_finite = std::fabs(p) <= std::numeric_limits<float>::max();  // false: NaN, inf
  const float c = std::min(std::max(p, 0.0f), 1.0f);
  return static_cast<std::uint8_t>(roundNonNegative(is_finite ? c * 255.0f : 0.0f));
}

void setYaw(geometry_msgs::msg::Quaternion& q, double yaw) {
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(0.5 * yaw));
  q.w(std::cos(0.5 * yaw));
}

double yawOf(const geometry_msgs::msg::Quaternion& q) {
  return yawFromQuaternion(q.x(), q.y(), q.z(), q.w());
}

void setHeader(std_msgs::msg::Header& h, std::int64_t timestamp_us, const std::string& frame) {
  h.stamp(toRosTime(timestamp_us));
  h.frame_id(frame);
}

}  // namespace

builtin_interfaces::msg::Time toRosTime(std::int64_t timestamp_us) {
  std::int64_t sec = timestamp_us / 1000000;
  std::int64_t rem_us = timestamp_us % 1000000;
  if (rem_us < 0) {
    rem_us += 1000000;
    --sec;
  }
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(rem_us * 1000));
  return t;
}

std::int64_t fromRosTime(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1000000 +
         static_cast<std::int64_t>(t.nanosec()) / 1000;
}

void toMsg(const RadarScanData& scan, rdogm_msgs::msg::RadarScan& msg) {
  setHeader(msg.header(), scan.timestamp_us, "radar_" + std::to_string(scan.sensor.id));
  msg.sensor_id(static_cast<std::uint32_t>(scan.sensor.id));
  msg.mount_x(scan.sensor.x_m);
  msg.mount_y(scan.sensor.y_m);
  msg.mount_yaw(scan.sensor.yaw_rad);
  msg.fov_half_angle(scan.sensor.fov_half_rad);
  msg.min_range(scan.sensor.min_range_m);
  msg.max_range(scan.sensor.max_range_m);
  msg.azimuth_std(scan.sensor.azimuth_std_rad);
  msg.range_std(scan.sensor.range_std_m);
  msg.range_rate_std(scan.sensor.range_rate_std_mps);
  msg.ego_x(scan.ego.x_m);
  msg.ego_y(scan.ego.y_m);
  msg.ego_yaw(scan.ego.yaw_rad);
  msg.ego_vx(scan.ego.vx_mps);
  msg.ego_yaw_rate(scan.ego.yaw_rate_rps);
  auto& out = msg.detections();
  out.resize(scan.detections.size());
  for (std::size_t i = 0; i < scan.detections.size(); ++i) {
    const Detection& d = scan.detections[i];
    rdogm_msgs::msg::RadarDetection& m = out[i];
    m.x(static_cast<float>(d.x_m));
    m.y(static_cast<float>(d.y_m));
    m.range(static_cast<float>(d.range_m));
    m.azimuth(static_cast<float>(d.azimuth_rad));
    m.range_rate(static_cast<float>(d.range_rate_mps));
    m.range_rate_compensated(static_cast<float>(d.range_rate_compensated_mps));
    m.rcs(static_cast<float>(d.rcs_dbsm));
  }
}

std::string fromMsg(const rdogm_msgs::msg::RadarScan& msg, RadarScanData& scan) {
  scan.timestamp_us = fromRosTime(msg.header().stamp());
  scan.sensor.id = static_cast<int>(msg.sensor_id());
  scan.sensor.x_m = msg.mount_x();
  scan.sensor.y_m = msg.mount_y();
  scan.sensor.yaw_rad = msg.mount_yaw();
  scan.sensor.fov_half_rad = msg.fov_half_angle();
  scan.sensor.min_range_m = msg.min_range();
  scan.sensor.max_range_m = msg.max_range();
  scan.sensor.azimuth_std_rad = msg.azimuth_std();
  scan.sensor.range_std_m = msg.range_std();
  scan.sensor.range_rate_std_mps = msg.range_rate_std();
  scan.ego.x_m = msg.ego_x();
  scan.ego.y_m = msg.ego_y();
  scan.ego.yaw_rad = msg.ego_yaw();
  scan.ego.vx_mps = msg.ego_vx();
  scan.ego.yaw_rate_rps = msg.ego_yaw_rate();
  const auto& in = msg.detections();
  scan.detections.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    Detection& d = scan.detections[i];
    d.x_m = in[i].x();
    d.y_m = in[i].y();
    d.range_m = in[i].range();
    d.azimuth_rad = in[i].azimuth();
    d.range_rate_mps = in[i].range_rate();
    d.range_rate_compensated_mps = in[i].range_rate_compensated();
    d.rcs_dbsm = in[i].rcs();
  }
  if (!finite(scan.ego.x_m) || !finite(scan.ego.y_m) || !finite(scan.ego.yaw_rad) ||
      !finite(scan.ego.vx_mps) || !finite(scan.ego.yaw_rate_rps)) {
    return "non-finite ego state";
  }
  if (!finite(scan.sensor.x_m) || !finite(scan.sensor.y_m) || !finite(scan.sensor.yaw_rad)) {
    return "non-finite sensor mounting";
  }
  if (!(scan.sensor.fov_half_rad > 0.0 && scan.sensor.fov_half_rad <= M_PI) ||
      !(scan.sensor.max_range_m > scan.sensor.min_range_m) || !(scan.sensor.min_range_m >= 0.0)) {
    return "invalid sensor coverage (fov_half_angle in (0, pi], 0 <= min_range < max_range)";
  }
  return {};
}

void toMsg(const GridSnapshot& grid, rdogm_msgs::msg::DynamicGrid& msg) {
  setHeader(msg.header(), grid.timestamp_us, kWorldFrame);
  msg.sensor_id(static_cast<std::uint32_t>(std::max(grid.sensor_id, 0)));
  msg.resolution(static_cast<float>(grid.resolution_m));
  msg.width(static_cast<std::uint32_t>(grid.width));
  msg.height(static_cast<std::uint32_t>(grid.height));
  msg.origin().position().x(grid.origin_x_m);
  msg.origin().position().y(grid.origin_y_m);
  msg.origin().position().z(0.0);
  setYaw(msg.origin().orientation(), 0.0);
  msg.ego_pose().position().x(grid.ego.x_m);
  msg.ego_pose().position().y(grid.ego.y_m);
  msg.ego_pose().position().z(0.0);
  setYaw(msg.ego_pose().orientation(), grid.ego.yaw_rad);
  msg.ego_twist().linear().x(grid.ego.vx_mps);
  msg.ego_twist().linear().y(0.0);
  msg.ego_twist().linear().z(0.0);
  msg.ego_twist().angular().x(0.0);
  msg.ego_twist().angular().y(0.0);
  msg.ego_twist().angular().z(grid.ego.yaw_rate_rps);
  auto pack = [](const std::vector<float>& in, std::vector<std::uint8_t>& out) {
    out.resize(in.size());
    const float* __restrict src = in.data();
    std::uint8_t* __restrict dst = out.data();
    for (std::size_t i = 0, n = in.size(); i < n; ++i) dst[i] = quantise(src[i]);
  };
  pack(grid.p_unknown, msg.p_unknown());
  pack(grid.p_free, msg.p_free());
  pack(grid.p_static, msg.p_static());
  pack(grid.p_dynamic, msg.p_dynamic());
  msg.vel_cells(grid.vel_cells);
  msg.mean_vx(grid.mean_vx);
  msg.mean_vy(grid.mean_vy);
  msg.var_vx(grid.var_vx);
  msg.var_vy(grid.var_vy);
  msg.cov_vxy(grid.cov_vxy);
  msg.num_particles(grid.num_particles);
}

std::string fromMsg(const rdogm_msgs::msg::DynamicGrid& msg, GridSnapshot& grid) {
  const std::uint64_t n = static_cast<std::uint64_t>(msg.width()) * msg.height();
  if (msg.width() == 0 || msg.height() == 0 || n > (1u << 26)) {
    return "grid size " + std::to_string(msg.width()) + " x " + std::to_string(msg.height()) +
           " out of range";
  }
  if (!(msg.resolution() > 0.0f) || !std::isfinite(msg.resolution())) {
    return "grid resolution must be positive";
  }
  if (msg.p_unknown().size() != n || msg.p_free().size() != n || msg.p_static().size() != n ||
      msg.p_dynamic().size() != n) {
    return "probability arrays do not have width x height entries";
  }
  const std::size_t m = msg.vel_cells().size();
  if (msg.mean_vx().size() != m || msg.mean_vy().size() != m || msg.var_vx().size() != m ||
      msg.var_vy().size() != m || msg.cov_vxy().size() != m) {
    return "velocity arrays differ in length";
  }
  for (std::uint32_t c : msg.vel_cells()) {
    if (c >= n) return "velocity cell index " + std::to_string(c) + " outside the grid";
  }
  if (!finite(msg.origin().position().x()) || !finite(msg.origin().position().y())) {
    return "non-finite grid origin";
  }
  grid.timestamp_us = fromRosTime(msg.header().stamp());
  grid.sensor_id = static_cast<int>(msg.sensor_id());
  grid.width = static_cast<int>(msg.width());
  grid.height = static_cast<int>(msg.height());
  grid.resolution_m = msg.resolution();
  grid.origin_x_m = msg.origin().position().x();
  grid.origin_y_m = msg.origin().position().y();
  grid.ego.x_m = msg.ego_pose().position().x();
  grid.ego.y_m = msg.ego_pose().position().y();
  grid.ego.yaw_rad = yawOf(msg.ego_pose().orientation());
  grid.ego.vx_mps = msg.ego_twist().linear().x();
  grid.ego.yaw_rate_rps = msg.ego_twist().angular().z();
  auto unpack = [](const std::vector<std::uint8_t>& in, std::vector<float>& out) {
    out.resize(in.size());
    std::transform(in.begin(), in.end(), out.begin(),
                   [](std::uint8_t v) { return static_cast<float>(v) / 255.0f; });
  };
  unpack(msg.p_unknown(), grid.p_unknown);
  unpack(msg.p_free(), grid.p_free);
  unpack(msg.p_static(), grid.p_static);
  unpack(msg.p_dynamic(), grid.p_dynamic);
  grid.vel_cells = msg.vel_cells();
  grid.mean_vx = msg.mean_vx();
  grid.mean_vy = msg.mean_vy();
  grid.var_vx = msg.var_vx();
  grid.var_vy = msg.var_vy();
  grid.cov_vxy = msg.cov_vxy();
  grid.num_particles = msg.num_particles();
  return {};
}

std::int8_t occupancyValue(float p_unknown, float p_free, float p_static, float p_dynamic) {
  if (p_unknown >= p_free && p_unknown >= p_static && p_unknown >= p_dynamic) {
    return -1;
  }
  const float occ = std::clamp(p_static + p_dynamic, 0.0f, 1.0f);
  return static_cast<std::int8_t>(roundNonNegative(100.0f * occ));
}

void toOccupancyGrid(const GridSnapshot& grid, nav_msgs::msg::OccupancyGrid& msg) {
  setHeader(msg.header(), grid.timestamp_us, kWorldFrame);
  msg.info().map_load_time(toRosTime(grid.timestamp_us));
  msg.info().resolution(static_cast<float>(grid.resolution_m));
  msg.info().width(static_cast<std::uint32_t>(grid.width));
  msg.info().height(static_cast<std::uint32_t>(grid.height));
  msg.info().origin().position().x(grid.origin_x_m);
  msg.info().origin().position().y(grid.origin_y_m);
  msg.info().origin().position().z(0.0);
  setYaw(msg.info().origin().orientation(), 0.0);
  const std::size_t n = grid.p_unknown.size();
  auto& data = msg.data();
  data.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    data[i] =
        occupancyValue(grid.p_unknown[i], grid.p_free[i], grid.p_static[i], grid.p_dynamic[i]);
  }
}

void toMsg(const std::vector<ObjectState>& objects, std::int64_t timestamp_us,
           rdogm_msgs::msg::DynamicObjectArray& msg) {
  setHeader(msg.header(), timestamp_us, kWorldFrame);
  auto& out = msg.objects();
  out.resize(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectState& o = objects[i];
    rdogm_msgs::msg::DynamicObject& m = out[i];
    m.id(o.id);
    m.class_id(static_cast<std::uint8_t>(o.cls));
    m.class_name(objectClassName(o.cls));
    m.score(static_cast<float>(o.score));
    m.x(o.x_m);
    m.y(o.y_m);
    m.vx(static_cast<float>(o.vx_mps));
    m.vy(static_cast<float>(o.vy_mps));
    m.length(static_cast<float>(o.length_m));
    m.width(static_cast<float>(o.width_m));
    m.yaw(static_cast<float>(o.yaw_rad));
    m.age(static_cast<float>(o.age_s));
    m.num_particles(o.num_particles);
  }
}

std::string fromMsg(const rdogm_msgs::msg::DynamicObjectArray& msg,
                    std::vector<ObjectState>& objects, std::int64_t& timestamp_us) {
  timestamp_us = fromRosTime(msg.header().stamp());
  objects.resize(msg.objects().size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& m = msg.objects()[i];
    ObjectState& o = objects[i];
    if (m.class_id() >= kNumObjectClasses) {
      return "object " + std::to_string(m.id()) + ": unknown class id " +
             std::to_string(m.class_id());
    }
    o.id = m.id();
    o.cls = static_cast<ObjectClass>(m.class_id());
    o.score = m.score();
    o.x_m = m.x();
    o.y_m = m.y();
    o.vx_mps = m.vx();
    o.vy_mps = m.vy();
    o.length_m = m.length();
    o.width_m = m.width();
    o.yaw_rad = m.yaw();
    o.age_s = m.age();
    o.num_particles = m.num_particles();
    if (!finite(o.x_m) || !finite(o.y_m) || !finite(o.vx_mps) || !finite(o.vy_mps) ||
        !finite(o.score)) {
      return "object " + std::to_string(m.id()) + ": non-finite values";
    }
  }
  return {};
}

namespace {

std_msgs::msg::ColorRGBA classColor(ObjectClass c) {
  std_msgs::msg::ColorRGBA col;
  col.a(0.6f);
  switch (c) {
    case ObjectClass::kCar:
      col.r(0.1f);
      col.g(0.5f);
      col.b(1.0f);
      break;
    case ObjectClass::kLargeVehicle:
      col.r(0.6f);
      col.g(0.2f);
      col.b(0.9f);
      break;
    case ObjectClass::kTwoWheeler:
      col.r(0.0f);
      col.g(0.8f);
      col.b(0.3f);
      break;
    case ObjectClass::kPedestrian:
      col.r(1.0f);
      col.g(0.3f);
      col.b(0.2f);
      break;
    case ObjectClass::kPedestrianGroup:
      col.r(1.0f);
      col.g(0.6f);
      col.b(0.0f);
      break;
  }
  return col;
}

visualization_msgs::msg::Marker baseMarker(std::int64_t timestamp_us, const char* ns,
                                           std::int32_t id, std::int32_t type) {
  visualization_msgs::msg::Marker m;
  setHeader(m.header(), timestamp_us, kWorldFrame);
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(0);  // ADD
  setYaw(m.pose().orientation(), 0.0);
  m.frame_locked(false);
  return m;
}

}  // namespace

void toMarkers(const std::vector<ObjectState>& objects, std::int64_t timestamp_us,
               visualization_msgs::msg::MarkerArray& msg) {
  constexpr std::int32_t kCube = 1, kArrow = 0, kText = 9, kDeleteAll = 3;
  auto& markers = msg.markers();
  markers.clear();
  markers.reserve(1 + 3 * objects.size());
  visualization_msgs::msg::Marker clear = baseMarker(timestamp_us, "", 0, kCube);
  clear.action(kDeleteAll);
  markers.push_back(clear);
  for (const ObjectState& o : objects) {
    const auto id = static_cast<std::int32_t>(o.id);
    visualization_msgs::msg::Marker box = baseMarker(timestamp_us, "objects", id, kCube);
    box.pose().position().x(o.x_m);
    box.pose().position().y(o.y_m);
    box.pose().position().z(0.75);
    setYaw(box.pose().orientation(), o.yaw_rad);
    box.scale().x(std::max(o.length_m, 0.1));
    box.scale().y(std::max(o.width_m, 0.1));
    box.scale().z(1.5);
    box.color(classColor(o.cls));
    markers.push_back(box);

    visualization_msgs::msg::Marker arrow = baseMarker(timestamp_us, "velocities", id, kArrow);
    arrow.pose().position().x(o.x_m);
    arrow.pose().position().y(o.y_m);
    arrow.pose().position().z(1.6);
    const double speed = std::hypot(o.vx_mps, o.vy_mps);
    setYaw(arrow.pose().orientation(), std::atan2(o.vy_mps, o.vx_mps));
    arrow.scale().x(std::max(speed, 0.05));  // arrow length: 1 s of motion
    arrow.scale().y(0.2);
    arrow.scale().z(0.2);
    arrow.color().r(1.0f);
    arrow.color().g(1.0f);
    arrow.color().b(0.0f);
    arrow.color().a(1.0f);
    markers.push_back(arrow);

    visualization_msgs::msg::Marker text = baseMarker(timestamp_us, "labels", id, kText);
    text.pose().position().x(o.x_m);
    text.pose().position().y(o.y_m);
    text.pose().position().z(2.2);
    text.scale().z(0.8);
    text.color().r(1.0f);
    text.color().g(1.0f);
    text.color().b(1.0f);
    text.color().a(1.0f);
    text.text(std::string(objectClassName(o.cls)) + " " + std::to_string(o.id));
    markers.push_back(text);
  }
}

}  // namespace rdogm::convert
