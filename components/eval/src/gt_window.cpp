#include "rdogm/eval/gt_window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rdogm::eval {

GtWindow::GtWindow(GtWindowConfig config) : config_(config) {
  if (!(config_.window_s > 0.0) || !std::isfinite(config_.window_s)) {
    throw std::invalid_argument("GtWindow: window_s must be positive");
  }
}

void GtWindow::reset() {
  scans_.clear();
  tracks_.clear();
  frame_us_ = std::numeric_limits<std::int64_t>::min();
}

void GtWindow::addScan(std::int64_t timestamp_us, const std::vector<LabelledPoint>& points) {
  if (!scans_.empty() && timestamp_us < frame_us_) {
    throw std::invalid_argument("GtWindow: scan timestamp goes backwards");
  }
  Scan scan{timestamp_us, {}};
  for (const auto& p : points) {
    if (p.track_id.empty() || p.label_id < 0 || p.label_id > 8) continue;
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
      throw std::invalid_argument("GtWindow: non-finite labelled point");
    }
    scan.points.push_back(StoredPoint{p.track_id, p.label_id, p.x_m, p.y_m});
  }
  frame_us_ = timestamp_us;
  scans_.push_back(std::move(scan));
  const auto window_us = static_cast<std::int64_t>(std::llround(config_.window_s * 1e6));
  while (!scans_.empty() && frame_us_ - scans_.front().timestamp_us >= window_us) {
    scans_.pop_front();
  }
  rebuild();
}

void GtWindow::rebuild() {
  tracks_.clear();
  struct Sums {
    double st = 0, sx = 0, sy = 0, stt = 0, stx = 0, sty = 0;
    double t_min = 0, t_max = 0;
  };
  std::map<std::string, Sums> sums;
  for (const auto& scan : scans_) {
    const double t = static_cast<double>(scan.timestamp_us - frame_us_) * 1e-6;  // ≤ 0
    for (const auto& p : scan.points) {
      auto [it, inserted] = tracks_.try_emplace(p.track_id);
      WindowTrack& tr = it->second;
      Sums& s = sums[p.track_id];
      if (inserted) {
        tr.track_id = p.track_id;
        s.t_min = s.t_max = t;
      }
      tr.label_id = p.label_id;  // scans are in time order: ends as the most recent label
      tr.points.push_back(cluster::Point2{p.x_m, p.y_m});
      ++tr.num_points;
      s.st += t;
      s.sx += p.x_m;
      s.sy += p.y_m;
      s.stt += t * t;
      s.stx += t * p.x_m;
      s.sty += t * p.y_m;
      s.t_min = std::min(s.t_min, t);
      s.t_max = std::max(s.t_max, t);
    }
  }
  for (auto& [id, tr] : tracks_) {
    const Sums& s = sums[id];
    const double n = static_cast<double>(tr.num_points);
    objectClassFromLabelId(tr.label_id, tr.cls);
    tr.centre_x_m = s.sx / n;
    tr.centre_y_m = s.sy / n;
    tr.mean_time_s = s.st / n;
    const double var_t = s.stt / n - tr.mean_time_s * tr.mean_time_s;
    if (s.t_max - s.t_min >= config_.min_velocity_span_s && var_t > 0.0) {
      tr.vx_mps = (s.stx / n - tr.mean_time_s * tr.centre_x_m) / var_t;
      tr.vy_mps = (s.sty / n - tr.mean_time_s * tr.centre_y_m) / var_t;
      tr.velocity_known = true;
    } else {
      tr.vx_mps = tr.vy_mps = 0.0;
      tr.velocity_known = false;
    }
  }
}

std::vector<GtObject> GtWindow::objectsFromPoints(const GridBounds& bounds) const {
  std::vector<GtObject> out;
  for (const auto& [id, tr] : tracks_) {
    GtObject g;
    g.track_id = id;
    g.label_id = tr.label_id;
    g.cls = tr.cls;
    g.x_m = tr.centre_x_m;
    g.y_m = tr.centre_y_m;
    if (config_.centre_at_frame_time && tr.velocity_known) {
      g.x_m -= tr.vx_mps * tr.mean_time_s;  // regression line at t = 0 (the frame)
      g.y_m -= tr.vy_mps * tr.mean_time_s;
    }
    if (!bounds.contains(g.x_m, g.y_m)) continue;
    g.vx_mps = tr.vx_mps;
    g.vy_mps = tr.vy_mps;
    g.velocity_known = tr.velocity_known;
    const auto box = gtBoxFromPoints(tr.points);
    g.length_m = box.length_m;
    g.width_m = box.width_m;
    g.yaw_rad = box.yaw_rad;
    out.push_back(std::move(g));
  }
  return out;
}

cluster::OrientedBox gtBoxFromPoints(const std::vector<cluster::Point2>& points) {
  constexpr double kMinSide = 0.5;
  const auto hull = cluster::convexHull(points);
  cluster::OrientedBox box;
  if (hull.empty()) return box;
  if (hull.size() == 1) {
    box.cx_m = hull[0].x;
    box.cy_m = hull[0].y;
    box.length_m = box.width_m = kMinSide;
    return box;
  }
  box = cluster::minAreaRect(hull);
  if (hull.size() == 2) box.width_m = kMinSide;
  if (box.width_m > box.length_m) {
    std::swap(box.width_m, box.length_m);
    box.yaw_rad = cluster::normalizeBoxYaw(box.yaw_rad + 1.5707963267948966);
  }
  return box;
}

std::vector<GtObject> countedObjects(const std::vector<GtObject>& objects, const GtWindow& window,
                                     const GridBounds& bounds) {
  std::vector<GtObject> out;
  for (const auto& g : objects) {
    ObjectClass cls;
    if (!objectClassFromLabelId(g.label_id, cls)) continue;
    if (!window.contains(g.track_id)) continue;
    if (!bounds.contains(g.x_m, g.y_m)) continue;
    out.push_back(g);
    out.back().cls = cls;
  }
  return out;
}

}  // namespace rdogm::eval
