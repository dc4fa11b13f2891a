// ROS 2 input converters (see ros2_input.hpp).
#include "rdogm/convert/ros2_input.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <optional>

#include "rdogm/common/frames.hpp"
#include "rdogm/convert/convert.hpp"

namespace rdogm::convert {

namespace {

// sensor_msgs/PointField datatype constants.
constexpr std::uint8_t kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6,
                       kFloat32 = 7, kFloat64 = 8;

std::size_t datatypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case kInt8:
    case kUint8:
      return 1;
    case kInt16:
    case kUint16:
      return 2;
    case kInt32:
    case kUint32:
    case kFloat32:
      return 4;
    case kFloat64:
      return 8;
    default:
      return 0;
  }
}

bool hostIsBigEndian() {
  const std::uint16_t probe = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

bool equalsIgnoreCase(const std::string& a, const char* b) {
  const std::size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

/// Where one field sits in a point and how to decode it.
struct FieldReader {
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  bool swap = false;

  double read(const std::uint8_t* point) const {
    std::uint8_t b[8];
    const std::size_t n = datatypeSize(datatype);
    std::memcpy(b, point + offset, n);
    if (swap) std::reverse(b, b + n);
    switch (datatype) {
      case kInt8: {
        std::int8_t v;
        std::memcpy(&v, b, 1);
        return v;
      }
      case kUint8:
        return b[0];
      case kInt16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case kUint16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case kInt32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case kUint32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case kFloat32: {
        float v;
        std::memcpy(&v, b, 4);
        return static_cast<double>(v);
      }
      case kFloat64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
      default:
        return std::nan("");
    }
  }
};

std::string fieldList(const sensor_msgs::msg::PointCloud2& msg) {
  std::string s;
  for (const auto& f : msg.fields()) {
    if (!s.empty()) s += ", ";
    s += f.name();
  }
  return s.empty() ? "(none)" : s;
}

std::string joinNames(const char* const* names, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ", ";
    s += names[i];
  }
  return s;
}

const sensor_msgs::msg::PointField* findField(const sensor_msgs::msg::PointCloud2& msg,
                                              const char* name) {
  for (const auto& f : msg.fields()) {
    if (equalsIgnoreCase(f.name(), name)) return &f;
  }
  return nullptr;
}

template <std::size_t N>
const sensor_msgs::msg::PointField* findFirst(const sensor_msgs::msg::PointCloud2& msg,
                                              const char* const (&names)[N]) {
  for (const char* name : names) {
    if (const auto* f = findField(msg, name)) return f;
  }
  return nullptr;
}

}  // namespace

std::string fromPointCloud2(const sensor_msgs::msg::PointCloud2& msg,
                            std::vector<RadarPoint>& points, RadarPointsInfo& info) {
  points.clear();
  info = RadarPointsInfo{};
  const auto* fx = findField(msg, "x");
  const auto* fy = findField(msg, "y");
  const auto* fz = findField(msg, "z");
  const auto* fv = findFirst(msg, kRangeRateFieldNames);
  const auto* fr = findFirst(msg, kRcsFieldNames);
  if (fx == nullptr || fy == nullptr) {
    return "PointCloud2 (frame '" + msg.header().frame_id() +
           "') has no x/y fields; fields: " + fieldList(msg);
  }
  if (fv == nullptr) {
    return "PointCloud2 (frame '" + msg.header().frame_id() + "') has no range-rate field (" +
           joinNames(kRangeRateFieldNames, std::size(kRangeRateFieldNames)) +
           "); fields: " + fieldList(msg);
  }
  const std::size_t point_step = msg.point_step();
  const bool swap = msg.is_bigendian() != hostIsBigEndian();
  auto makeReader = [&](const sensor_msgs::msg::PointField* f,
                        std::optional<FieldReader>& out) -> std::string {
    if (f == nullptr) return "";
    const std::size_t size = datatypeSize(f->datatype());
    if (size == 0) {
      return "PointCloud2 field '" + f->name() + "' has unknown datatype " +
             std::to_string(f->datatype());
    }
    if (static_cast<std::size_t>(f->offset()) + size > point_step) {
      return "PointCloud2 field '" + f->name() + "' (offset " + std::to_string(f->offset()) + ", " +
             std::to_string(size) + " bytes) lies outside point_step " + std::to_string(point_step);
    }
    out = FieldReader{f->offset(), f->datatype(), swap && size > 1};
    return "";
  };
  std::optional<FieldReader> rx, ry, rz, rv, rr;
  for (auto [f, r] : {std::pair{fx, &rx}, std::pair{fy, &ry}, std::pair{fz, &rz},
                      std::pair{fv, &rv}, std::pair{fr, &rr}}) {
    const std::string problem = makeReader(f, *r);
    if (!problem.empty()) return problem;
  }
  const std::size_t width = msg.width();
  const std::size_t height = msg.height();
  const std::size_t row_bytes = width * point_step;
  if (height > 1 && msg.row_step() < row_bytes) {
    return "PointCloud2 row_step " + std::to_string(msg.row_step()) + " < width " +
           std::to_string(width) + " x point_step " + std::to_string(point_step);
  }
  const std::size_t row_step = height > 1 ? msg.row_step() : row_bytes;
  const std::size_t needed = height == 0 || width == 0 ? 0 : (height - 1) * row_step + row_bytes;
  if (msg.data().size() < needed) {
    return "PointCloud2 data has " + std::to_string(msg.data().size()) + " bytes, " +
           std::to_string(height) + " x " + std::to_string(width) + " points of " +
           std::to_string(point_step) + " bytes need " + std::to_string(needed);
  }
  info.range_rate_field = fv->name();
  info.rcs_field = fr != nullptr ? fr->name() : "";
  points.reserve(width * height);
  const std::uint8_t* data = msg.data().data();
  for (std::size_t row = 0; row < height; ++row) {
    for (std::size_t col = 0; col < width; ++col) {
      const std::uint8_t* p = data + row * row_step + col * point_step;
      RadarPoint q;
      q.x_m = rx->read(p);
      q.y_m = ry->read(p);
      q.z_m = rz ? rz->read(p) : 0.0;
      q.range_rate_mps = rv->read(p);
      q.rcs_dbsm = rr ? rr->read(p) : 0.0;
      if (!std::isfinite(q.x_m) || !std::isfinite(q.y_m) || !std::isfinite(q.z_m) ||
          !std::isfinite(q.range_rate_mps) || !std::isfinite(q.rcs_dbsm)) {
        ++info.nonfinite;
        continue;
      }
      points.push_back(q);
    }
  }
  return "";
}

std::string fromRadarReturns(const radar_msgs::msg::RadarScan& msg, std::vector<RadarPoint>& points,
                             RadarPointsInfo& info) {
  points.clear();
  info = RadarPointsInfo{};
  info.range_rate_field = "doppler_velocity";
  info.rcs_field = "amplitude";
  points.reserve(msg.returns().size());
  for (const auto& r : msg.returns()) {
    const double range = r.range(), az = r.azimuth(), el = r.elevation();
    RadarPoint q;
    q.x_m = range * std::cos(el) * std::cos(az);
    q.y_m = range * std::cos(el) * std::sin(az);
    q.z_m = range * std::sin(el);
    q.range_rate_mps = r.doppler_velocity();
    q.rcs_dbsm = r.amplitude();
    if (!std::isfinite(q.x_m) || !std::isfinite(q.y_m) || !std::isfinite(q.z_m) ||
        !std::isfinite(q.range_rate_mps) || !std::isfinite(q.rcs_dbsm) || range < 0.0) {
      ++info.nonfinite;
      continue;
    }
    points.push_back(q);
  }
  return "";
}

std::string fromOdometry(const nav_msgs::msg::Odometry& msg, OdometrySample& sample) {
  const auto& pose = msg.pose().pose();
  const auto& q = pose.orientation();
  const auto& twist = msg.twist().twist();
  const double values[] = {pose.position().x(), pose.position().y(), q.x(), q.y(), q.z(), q.w(),
                           twist.linear().x(),  twist.angular().z()};
  for (double v : values) {
    if (!std::isfinite(v)) return "Odometry has non-finite pose or twist values";
  }
  const double norm2 = q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w();
  if (norm2 < 1e-12) return "Odometry orientation is a zero quaternion";
  sample.timestamp_us = fromRosTime(msg.header().stamp());
  sample.x_m = pose.position().x();
  sample.y_m = pose.position().y();
  sample.yaw_rad = yawFromQuaternion(q.x(), q.y(), q.z(), q.w());
  sample.vx_mps = twist.linear().x();
  sample.yaw_rate_rps = twist.angular().z();
  return "";
}

}  // namespace rdogm::convert
