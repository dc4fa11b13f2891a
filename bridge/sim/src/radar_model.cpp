#include "rdogm/sim/radar_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rdogm/radarscenes/geometry.hpp"

namespace rdogm::sim {

namespace rs = rdogm::radarscenes;

double rayBoxIntersection(double ox, double oy, double dx, double dy, const Box& box,
                          double& normal_x, double& normal_y) {
  // Slab method in the box frame.
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const double lx = c * (ox - box.cx_m) + s * (oy - box.cy_m);
  const double ly = -s * (ox - box.cx_m) + c * (oy - box.cy_m);
  const double ldx = c * dx + s * dy;
  const double ldy = -s * dx + c * dy;
  const double half[2] = {0.5 * box.length_m, 0.5 * box.width_m};
  const double o[2] = {lx, ly}, d[2] = {ldx, ldy};
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (std::fabs(o[k]) > half[k]) return -1.0;
      continue;
    }
    double t1 = (-half[k] - o[k]) / d[k];
    double t2 = (half[k] - o[k]) / d[k];
    double sgn = -1.0;  // entering through the −half face
    if (t1 > t2) {
      std::swap(t1, t2);
      sgn = 1.0;
    }
    if (t1 > t_enter) {
      t_enter = t1;
      axis = k;
      sign = sgn;
    }
    t_exit = std::min(t_exit, t2);
  }
  if (axis < 0 || t_enter > t_exit || t_enter <= 0.0) return -1.0;
  const double nlx = axis == 0 ? sign : 0.0, nly = axis == 1 ? sign : 0.0;
  normal_x = c * nlx - s * nly;
  normal_y = s * nlx + c * nly;
  return t_enter;
}

namespace {

struct Visible {
  const Target* target = nullptr;
  double az_lo = 0.0;  ///< visible interval within the FOV, sensor frame
  double az_hi = 0.0;
  double span_rad = 0.0;  ///< full angular width
  double min_range_m = 0.0;
};

double boxDistance(double px, double py, const Box& b) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const double lx = c * (px - b.cx_m) + s * (py - b.cy_m);
  const double ly = -s * (px - b.cx_m) + c * (py - b.cy_m);
  const double ex = std::max(0.0, std::fabs(lx) - 0.5 * b.length_m);
  const double ey = std::max(0.0, std::fabs(ly) - 0.5 * b.width_m);
  return std::hypot(ex, ey);
}

}  // namespace

std::vector<radarscenes::RadarRow> RadarModel::scan(const SimSensor& sensor, const EgoState& ego,
                                                    const std::vector<Target>& targets,
                                                    Rng& rng) const {
  const SensorMount& m = sensor.mount;
  const double ce = std::cos(ego.yaw_rad), se = std::sin(ego.yaw_rad);
  const double rx = ce * m.x_m - se * m.y_m, ry = se * m.x_m + ce * m.y_m;
  const double sx = ego.x_m + rx, sy = ego.y_m + ry;
  const double syaw = ego.yaw_rad + m.yaw_rad;
  // Sensor velocity in the world: ego translation plus ω × lever arm.
  const double vsx = ego.vx_mps * ce - ego.yaw_rate_rps * ry;
  const double vsy = ego.vx_mps * se + ego.yaw_rate_rps * rx;
  const double fov = m.fov_half_rad;

  // Angular extent of every target as seen by this sensor.
  std::vector<Visible> visible;
  visible.reserve(targets.size());
  for (const Target& t : targets) {
    const Box& b = t.state.box;
    const double dmin = boxDistance(sx, sy, b);
    if (dmin <= 1e-3 || dmin > 2.0 * m.max_range_m) continue;
    const double ac = rdogm::wrapPi(std::atan2(b.cy_m - sy, b.cx_m - sx) - syaw);
    const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
    double lo = 0.0, hi = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double hx = (k & 1 ? 0.5 : -0.5) * b.length_m, hy = (k & 2 ? 0.5 : -0.5) * b.width_m;
      const double px = b.cx_m + c * hx - s * hy, py = b.cy_m + s * hx + c * hy;
      const double rel = rdogm::wrapPi(std::atan2(py - sy, px - sx) - syaw - ac);
      lo = std::min(lo, rel);
      hi = std::max(hi, rel);
    }
    Visible v;
    v.target = &t;
    v.span_rad = hi - lo;
    if (v.span_rad <= 0.0 || v.span_rad >= M_PI) continue;
    // Of the copies 2π apart, at most one overlaps the FOV (span < π, FOV < π).
    bool found = false;
    for (const double shift : {0.0, -2.0 * M_PI, 2.0 * M_PI}) {
      const double a = ac + lo + shift, z = ac + hi + shift;
      if (z > -fov && a < fov) {
        v.az_lo = std::max(a, -fov);
        v.az_hi = std::min(z, fov);
        found = true;
        break;
      }
    }
    if (!found) continue;
    v.min_range_m = dmin;
    visible.push_back(v);
  }

  std::vector<radarscenes::RadarRow> rows;
  const double margin = config_.occlusion_margin_m;
  const auto measure = [&](double az_true, double range_true, double pvx, double pvy, double rcs,
                           const std::string& track_id, int label_id) {
    const double ux = std::cos(syaw + az_true), uy = std::sin(syaw + az_true);
    const double vr_true = ux * (pvx - vsx) + uy * (pvy - vsy);
    const double az_std = m.azimuth_std_rad * std::min(config_.azimuth_std_max_factor,
                                                       1.0 / std::max(1e-3, std::cos(az_true)));
    radarscenes::RadarRow r;
    r.range_sc_m = std::max(0.05, range_true + rng.normal(0.0, m.range_std_m));
    r.azimuth_sc_rad = az_true + rng.normal(0.0, az_std);
    r.vr_mps = vr_true + rng.normal(0.0, m.range_rate_std_mps);
    r.rcs_dbsm = rcs;
    r.vr_compensated_mps = rs::compensateRangeRate(m, ego, r.vr_mps, r.azimuth_sc_rad);
    rs::sensorToCar(m, r.range_sc_m, r.azimuth_sc_rad, r.x_cc_m, r.y_cc_m);
    rdogm::vehicleToWorld(ego, r.x_cc_m, r.y_cc_m, r.x_seq_m, r.y_seq_m);
    r.track_id = track_id;
    r.label_id = label_id;
    rows.push_back(std::move(r));
  };

  for (const Visible& v : visible) {
    const ObjectProfile& p = *v.target->profile;
    const double fraction = (v.az_hi - v.az_lo) / v.span_rad;
    const double n_full = std::min(p.points_max, p.points_min + p.points_per_rad * v.span_rad);
    const int n = rng.poisson(n_full * fraction);
    const TargetState& ts = v.target->state;
    for (int i = 0; i < n; ++i) {
      const double az = rng.uniform(v.az_lo, v.az_hi);
      const double dx = std::cos(syaw + az), dy = std::sin(syaw + az);
      double nx = 0.0, ny = 0.0;
      const double range = rayBoxIntersection(sx, sy, dx, dy, ts.box, nx, ny);
      const double rcs = rng.normal(p.rcs_mean_dbsm, p.rcs_std_dbsm);
      const double u_detect = rng.uniform();
      const double spread = rng.normal(0.0, p.velocity_spread_mps);
      if (range < 0.0 || range < m.min_range_m) continue;
      const double max_range =
          m.max_range_m * std::pow(10.0, (rcs - config_.reference_rcs_dbsm) / 40.0);
      if (range > std::min(max_range, m.max_range_m * 1.5)) continue;
      const double cos_inc = std::fabs(dx * nx + dy * ny);
      const double p_det = p.p_detect * (p.incidence_floor + (1.0 - p.incidence_floor) * cos_inc);
      if (u_detect >= p_det) continue;
      bool occluded = false;
      for (const Visible& o : visible) {
        if (&o == &v || az < o.az_lo || az > o.az_hi || o.min_range_m >= range - margin) continue;
        double ox = 0.0, oy = 0.0;
        const double t = rayBoxIntersection(sx, sy, dx, dy, o.target->state.box, ox, oy);
        if (t > 0.0 && t < range - margin) {
          occluded = true;
          break;
        }
      }
      if (occluded) continue;
      // Point velocity: rigid motion plus micro-Doppler spread along the heading.
      const double px = sx + range * dx, py = sy + range * dy;
      const double hx = std::cos(ts.box.yaw_rad), hy = std::sin(ts.box.yaw_rad);
      const double pvx = ts.vx_mps - ts.yaw_rate_rps * (py - ts.box.cy_m) +
                         (v.target->track_id.empty() ? 0.0 : spread * hx);
      const double pvy = ts.vy_mps + ts.yaw_rate_rps * (px - ts.box.cx_m) +
                         (v.target->track_id.empty() ? 0.0 : spread * hy);
      measure(az, range, pvx, pvy, rcs, v.target->track_id,
              v.target->label_id >= 0 ? v.target->label_id : p.label_id);
    }
  }

  // Clutter: static speckle (label 11) and multipath ghosts with a Doppler of their own.
  const ClutterConfig& cl = config_.clutter;
  const int n_clutter = rng.poisson(cl.mean_per_scan);
  for (int i = 0; i < n_clutter; ++i) {
    const double az = rng.uniform(-fov, fov);
    const double range = rng.uniform(m.min_range_m, m.max_range_m * cl.max_range_fraction);
    const double rcs = rng.normal(cl.rcs_mean_dbsm, cl.rcs_std_dbsm);
    const bool ghost = rng.bernoulli(cl.ghost_fraction);
    const double gvx = rng.normal(0.0, cl.ghost_speed_std_mps);
    const double gvy = rng.normal(0.0, cl.ghost_speed_std_mps);
    measure(az, range, ghost ? gvx : 0.0, ghost ? gvy : 0.0, rcs, "",
            ghost ? cl.ghost_label_id : 11);
  }

  std::stable_sort(rows.begin(), rows.end(),
                   [](const radarscenes::RadarRow& a, const radarscenes::RadarRow& b) {
                     return a.range_sc_m < b.range_sc_m;
                   });
  for (auto& r : rows) r.uuid = rng.hex32();
  return rows;
}

}  // namespace rdogm::sim
