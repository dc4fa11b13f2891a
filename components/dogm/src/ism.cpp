#include "rdogm/dogm/ism.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rdogm/dogm/probability.hpp"

namespace rdogm::dogm {

namespace {
double wrapPi(double a) {
  // fmod, not a loop: a huge but finite yaw (3.7e228 rad, tests/fuzz) would never leave the loop
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

// atan2 with a minimax polynomial, |error| < 1e-5 rad (far below the 0.5 deg sectors).
double fastAtan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double z = std::min(ax, ay) / mx;
  const double z2 = z * z;
  double a =
      z * (0.99997726 +
           z2 * (-0.33262347 +
                 z2 * (0.19354346 + z2 * (-0.11643287 + z2 * (0.05265332 - z2 * 0.01172120)))));
  if (ay > ax) a = kPi / 2 - a;
  if (x < 0.0) a = kPi - a;
  return y < 0.0 ? -a : a;
}
}  // namespace

void RadarFovIsm::compute(const GridGeometry& geom, const SensorPose& pose,
                          const SensorMount& mount, const DetectionSet& dets,
                          const DetectionIndex& index, MeasurementGrid& out) {
  out.clear();
  const double fov = mount.fov_half_rad;
  const double rmin = std::max(0.0, mount.min_range_m);
  const double rmax = mount.max_range_m;
  const double res = geom.resolution_m;
  const double half_diag = 0.5 * std::sqrt(2.0) * res;
  const int nb = std::max(1, static_cast<int>(std::ceil(2.0 * fov / p_.angular_bin_rad)));
  bin_w_ = 2.0 * fov / nb;
  const float inf = std::numeric_limits<float>::infinity();
  free_range_.assign(nb, inf);
  covered_.assign(nb, 0);
  left_.resize(nb);
  right_.resize(nb);

  // Werber [21]: footprint of each detection from its angular and range uncertainty (at least the
  // cell containing it); the sectors it covers are free up to its near edge.
  const std::size_t n = dets.size();
  half_range_.resize(n);
  half_az_.resize(n);
  double max_extent_m = half_diag;
  double max_det_range_m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = dets.range_m[i];
    const double hr = p_.range_sigma_factor * mount.range_std_m + half_diag;
    const double ha = p_.angular_sigma_factor * mount.azimuth_std_rad +
                      std::asin(std::min(1.0, half_diag / std::max(r, half_diag)));
    half_range_[i] = static_cast<float>(hr);
    half_az_[i] = static_cast<float>(ha);
    max_extent_m = std::max(max_extent_m, fastHypot(hr, r * std::sin(std::min(ha, kPi / 2))));
    max_det_range_m = std::max(max_det_range_m, r);
    const double az = dets.azimuth_rad[i];
    if (az + ha < -fov || az - ha > fov) continue;
    // clamped before the int conversion: a huge azimuth_std would overflow it (tests/fuzz)
    const double last_bin = nb - 1;
    const int b0 =
        static_cast<int>(std::clamp(std::floor((az - ha + fov) / bin_w_), 0.0, last_bin));
    const int b1 =
        static_cast<int>(std::clamp(std::floor((az + ha + fov) / bin_w_), 0.0, last_bin));
    const float near_edge = static_cast<float>(std::max(0.0, r - hr));
    for (int b = b0; b <= b1; ++b) {
      covered_[b] = 1;
      free_range_[b] = std::min(free_range_[b], near_edge);
    }
  }
  // Prophet [22]: implicit free space in sectors without a detection, interpolated between the
  // neighbouring covered sectors and capped.
  const float cap_implicit = static_cast<float>(std::min(rmax, p_.implicit_free_max_range_m));
  int last = -1;
  for (int b = 0; b < nb; ++b) {
    if (covered_[b]) last = b;
    left_[b] = last;
  }
  last = -1;
  for (int b = nb - 1; b >= 0; --b) {
    if (covered_[b]) last = b;
    right_[b] = last;
  }
  double max_free_m = 0.0;
  for (int b = 0; b < nb; ++b) {
    if (covered_[b]) {
      free_range_[b] = std::min(free_range_[b], static_cast<float>(rmax));
    } else {
      float v;
      const int l = left_[b], r = right_[b];
      if (l >= 0 && r >= 0) {
        const float t = static_cast<float>(b - l) / static_cast<float>(r - l);
        v = free_range_[l] + t * (free_range_[r] - free_range_[l]);
      } else if (l >= 0) {
        v = free_range_[l];
      } else if (r >= 0) {
        v = free_range_[r];
      } else {
        v = cap_implicit;
      }
      free_range_[b] = std::min(v, cap_implicit);
    }
    max_free_m = std::max(max_free_m, static_cast<double>(free_range_[b]));
  }
  // Cells worth visiting: free space, footprints, and the gated shadow behind detections.
  const double gate = p_.distance_gate_m;
  double r_loop = max_free_m + half_diag;
  if (n > 0) r_loop = std::max(r_loop, max_det_range_m + max_extent_m + gate);
  r_loop = std::min(r_loop, rmax + half_diag);
  // Nothing beyond the grid matters: bound the loop (and the integer conversions) by it.
  const double gw = geom.width * res, gh = geom.height * res;
  const double diag = std::hypot(gw, gh);
  const double to_centre =
      std::hypot(pose.x_m - (geom.origin_x_m + 0.5 * gw), pose.y_m - (geom.origin_y_m + 0.5 * gh));
  if (!(to_centre < diag)) return;
  r_loop = std::min(r_loop, 2.0 * diag);
  if (r_loop <= rmin) return;

  // Bounding box of the sector (sensor point, the two edge rays, and axis extremes inside the FOV).
  double bx0 = pose.x_m, bx1 = pose.x_m, by0 = pose.y_m, by1 = pose.y_m;
  auto extend = [&](double ang) {
    const double x = pose.x_m + r_loop * std::cos(ang);
    const double y = pose.y_m + r_loop * std::sin(ang);
    bx0 = std::min(bx0, x);
    bx1 = std::max(bx1, x);
    by0 = std::min(by0, y);
    by1 = std::max(by1, y);
  };
  extend(pose.yaw_rad - fov);
  extend(pose.yaw_rad + fov);
  for (int k = 0; k < 4; ++k) {
    const double ang = k * kPi / 2;
    if (std::fabs(wrapPi(ang - pose.yaw_rad)) <= fov) extend(ang);
  }
  const int c0 = std::max(0, geom.colOf(bx0 - res));
  const int c1 = std::min(geom.width - 1, geom.colOf(bx1 + res));
  const int r0 = std::max(0, geom.rowOf(by0 - res));
  const int r1 = std::min(geom.height - 1, geom.rowOf(by1 + res));
  if (c0 > c1 || r0 > r1) return;

  // Detection side: every cell within `reach` of a detection learns its nearest detection (eq. 5,
  // gated) and the nearest detection whose uncertainty footprint contains it. Work is
  // proportional to the detections' neighbourhoods; stamps avoid clearing the buffers.
  const std::size_t ncells = static_cast<std::size_t>(geom.numCells());
  if (stamp_.size() != ncells) {
    stamp_.assign(ncells, 0);
    near_d_.assign(ncells, inf);
    near_det_.assign(ncells, -1);
    occ_d_.assign(ncells, inf);
    occ_det_.assign(ncells, -1);
    scan_id_ = 0;
  }
  if (++scan_id_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    scan_id_ = 1;
  }
  const double cyaw = std::cos(pose.yaw_rad), syaw = std::sin(pose.yaw_rad);
  const double reach = std::min(std::max(gate, max_extent_m), diag);
  const int reach_cells = static_cast<int>(std::ceil(reach / res)) + 1;
  const double gate2 = gate * gate;
  const double reach2 = reach * reach;
  for (std::size_t i = 0; i < n; ++i) {
    const double xd = dets.x_m[i], yd = dets.y_m[i];
    // far outside the grid (also keeps the integer conversions below in range)
    const double ext_m = geom.width * res + reach;
    if (!(xd > geom.origin_x_m - reach && xd < geom.origin_x_m + ext_m &&
          yd > geom.origin_y_m - reach && yd < geom.origin_y_m + geom.height * res + reach)) {
      continue;
    }
    const int dc = geom.colOf(xd), dr = geom.rowOf(yd);
    const int ca = std::max(0, dc - reach_cells), cb = std::min(geom.width - 1, dc + reach_cells);
    const int ra = std::max(0, dr - reach_cells), rb = std::min(geom.height - 1, dr + reach_cells);
    // unit direction of the detection as seen from the sensor (world frame)
    const double ux = xd - pose.x_m, uy = yd - pose.y_m;
    const double un = std::max(1e-9, fastHypot(ux, uy));
    const double dxu = ux / un, dyu = uy / un;
    const double sin_ha = std::sin(std::min(static_cast<double>(half_az_[i]), kPi / 2));
    const double r_n = dets.range_m[i], hr = half_range_[i];
    // this detection's footprint lies within hypot(hr, r_n * sin(ha)) of it
    const double ext = fastHypot(hr, r_n * sin_ha) + half_diag;
    const double ext2[1] = {ext * ext};
    for (int row = ra; row <= rb; ++row) {
      const double yc = geom.cellCenterY(row);
      const double ddy = yc - yd;
      const double chord2 = reach2 - ddy * ddy;
      if (chord2 < 0.0) continue;
      const double chord = std::sqrt(chord2);  // only the columns inside the reach circle
      const int cl = std::max(ca, dc - static_cast<int>(chord / res) - 1);
      const int cr = std::min(cb, dc + static_cast<int>(chord / res) + 1);
      for (int col = cl; col <= cr; ++col) {
        const double xc = geom.cellCenterX(col);
        const double ddx = xc - xd;
        const double d2 = ddx * ddx + ddy * ddy;
        if (d2 > reach2) continue;
        const std::size_t c = static_cast<std::size_t>(row) * geom.width + col;
        if (stamp_[c] != scan_id_) {
          stamp_[c] = scan_id_;
          near_d_[c] = inf;
          near_det_[c] = -1;
          occ_d_[c] = inf;
          occ_det_[c] = -1;
        }
        const float d = static_cast<float>(std::sqrt(d2));
        if (d2 <= gate2 && d < near_d_[c]) {
          near_d_[c] = d;
          near_det_[c] = static_cast<std::int32_t>(i);
        }
        if (d < occ_d_[c] && d2 <= ext2[0]) {
          // footprint: |r - r_n| <= hr and angular offset <= ha (via cross / dot, no atan2)
          const double px = xc - pose.x_m, py = yc - pose.y_m;
          const double rc = std::sqrt(px * px + py * py);
          if (std::fabs(rc - r_n) > hr) continue;
          const double dot = px * dxu + py * dyu;
          const double cross = dxu * py - dyu * px;
          if (dot <= 0.0 || std::fabs(cross) > rc * sin_ha) continue;
          occ_d_[c] = d;
          occ_det_[c] = static_cast<std::int32_t>(i);
        }
      }
    }
  }
  (void)index;

  // Cell side: the sector's cells, free before the free range of their sector, else occupied or
  // (near a detection) unknown; the rest of the shadow carries no evidence.
  const double r_loop2 = r_loop * r_loop, rmin2 = rmin * rmin;
  const bool convex = fov <= kPi / 2;
  const double e1x = std::cos(pose.yaw_rad - fov), e1y = std::sin(pose.yaw_rad - fov);
  const double e2x = std::cos(pose.yaw_rad + fov), e2y = std::sin(pose.yaw_rad + fov);
  const double inv_bin = 1.0 / bin_w_;
  const float implicit_w = static_cast<float>(p_.implicit_free_weight);
  for (int row = r0; row <= r1; ++row) {
    const double yc = geom.cellCenterY(row);
    const double dy = yc - pose.y_m;
    const double span2 = r_loop2 - dy * dy;
    if (span2 < 0.0) continue;
    // columns whose centre lies within r_loop of the sensor and, for a convex sector, between
    // its two edge rays (a*dx + b >= 0 per edge): work proportional to the sector's area
    const double span = std::sqrt(span2);
    double xlo = -span, xhi = span;
    if (convex) {
      const double a[2] = {-e1y, e2y};
      const double b[2] = {e1x * dy, -e2x * dy};
      for (int k = 0; k < 2; ++k) {
        if (a[k] > 1e-12) {
          xlo = std::max(xlo, -b[k] / a[k]);
        } else if (a[k] < -1e-12) {
          xhi = std::min(xhi, -b[k] / a[k]);
        } else if (b[k] < 0.0) {
          xhi = xlo - 1.0;
        }
      }
      if (xhi < xlo) continue;
    }
    const int cc0 = std::max(c0, geom.colOf(pose.x_m + xlo) - 1);
    const int cc1 = std::min(c1, geom.colOf(pose.x_m + xhi) + 1);
    for (int col = cc0; col <= cc1; ++col) {
      const double xc = geom.cellCenterX(col);
      const double dx = xc - pose.x_m;
      const double r2 = dx * dx + dy * dy;
      if (r2 > r_loop2 || r2 < rmin2) continue;
      const double lx = cyaw * dx + syaw * dy;
      const double ly = -syaw * dx + cyaw * dy;
      const double az = fastAtan2(ly, lx);
      if (std::fabs(az) > fov) continue;
      const double r = std::sqrt(r2);
      const int b = std::min(nb - 1, static_cast<int>((az + fov) * inv_bin));
      const std::int32_t cell = row * geom.width + col;
      const bool stamped = stamp_[cell] == scan_id_;
      if (r < free_range_[b]) {
        const float w = covered_[b] ? 1.0f : implicit_w;
        if (stamped && near_det_[cell] >= 0) {
          out.push(cell, MeasClass::kFree, near_det_[cell], near_d_[cell], w);
        } else {
          out.push(cell, MeasClass::kFree, -1, inf, w);
        }
        continue;
      }
      if (!stamped) continue;  // shadow far from every detection: no evidence
      if (occ_det_[cell] >= 0) {
        out.push(cell, MeasClass::kOccupied, occ_det_[cell], occ_d_[cell]);
      } else if (near_det_[cell] >= 0) {
        // Unknown (radar shadow): near a detection it carries P_unk = 1 - f_d < 1.
        out.push(cell, MeasClass::kUnknown, near_det_[cell], near_d_[cell]);
      }
    }
  }
}

void RayCastIsm::mark(std::int32_t cell, MeasClass k, std::int32_t det, float dist,
                      MeasurementGrid& out) {
  if (stamp_[cell] != scan_id_) {
    stamp_[cell] = scan_id_;
    slot_[cell] = static_cast<std::uint32_t>(out.size());
    out.push(cell, k, det, dist);
    return;
  }
  const std::uint32_t s = slot_[cell];
  if (k == MeasClass::kOccupied) {
    if (out.cls[s] != MeasClass::kOccupied || dist < out.dist_m[s]) {
      out.cls[s] = k;
      out.det[s] = det;
      out.dist_m[s] = dist;
    }
  } else if (out.cls[s] == MeasClass::kFree && dist < out.dist_m[s]) {
    out.det[s] = det;
    out.dist_m[s] = dist;
  }
}

void RayCastIsm::compute(const GridGeometry& geom, const SensorPose& pose, const SensorMount& mount,
                         const DetectionSet& dets, MeasurementGrid& out) {
  out.clear();
  const std::size_t ncells = static_cast<std::size_t>(geom.numCells());
  if (stamp_.size() != ncells) {
    stamp_.assign(ncells, 0);
    slot_.assign(ncells, 0);
    scan_id_ = 0;
  }
  if (++scan_id_ == 0) {  // wrapped: clear the stamps once
    std::fill(stamp_.begin(), stamp_.end(), 0);
    scan_id_ = 1;
  }
  // A sensor outside the grid casts no rays into it (tested in floating point: a far sensor
  // would overflow the int cell index; tests/fuzz).
  if (geom.cellIndex(pose.x_m, pose.y_m) < 0) return;
  const int sc = geom.colOf(pose.x_m);
  const int sr = geom.rowOf(pose.y_m);
  // Rays are clipped to the grid: a longer one would only walk outside it.
  const double max_len_m = std::hypot(geom.width, geom.height) * geom.resolution_m;
  for (std::size_t i = 0; i < dets.size(); ++i) {
    if (dets.range_m[i] > mount.max_range_m) continue;
    if (!(dets.range_m[i] <= max_len_m)) continue;
    // A position far from what its range says (inconsistent input) would overflow the cell index.
    if (!(std::fabs(dets.x_m[i] - pose.x_m) <= 2.0 * max_len_m &&
          std::fabs(dets.y_m[i] - pose.y_m) <= 2.0 * max_len_m)) {
      continue;
    }
    const int ec = geom.colOf(dets.x_m[i]);
    const int er = geom.rowOf(dets.y_m[i]);
    // Bresenham from the sensor cell to the detection cell [26].
    int c = sc, r = sr;
    const int dc = std::abs(ec - sc), dr = -std::abs(er - sr);
    const int stc = sc < ec ? 1 : -1, str = sr < er ? 1 : -1;
    int err = dc + dr;
    while (!(c == ec && r == er)) {
      if (geom.inside(c, r)) {
        const std::int32_t cell = r * geom.width + c;
        const double dx = geom.cellCenterX(c) - dets.x_m[i];
        const double dy = geom.cellCenterY(r) - dets.y_m[i];
        mark(cell, MeasClass::kFree, static_cast<std::int32_t>(i),
             static_cast<float>(std::sqrt(dx * dx + dy * dy)), out);
      }
      const int e2 = 2 * err;
      if (e2 >= dr) {
        err += dr;
        c += stc;
      }
      if (e2 <= dc) {
        err += dc;
        r += str;
      }
    }
    if (geom.inside(ec, er)) {
      const std::int32_t cell = er * geom.width + ec;
      const double dx = geom.cellCenterX(ec) - dets.x_m[i];
      const double dy = geom.cellCenterY(er) - dets.y_m[i];
      mark(cell, MeasClass::kOccupied, static_cast<std::int32_t>(i),
           static_cast<float>(std::sqrt(dx * dx + dy * dy)), out);
    }
  }
}

}  // namespace rdogm::dogm
