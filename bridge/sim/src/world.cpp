#include "rdogm/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace rdogm::sim {

namespace rs = rdogm::radarscenes;

TargetState MovingObject::stateAt(double t_abs_s) const {
  TargetState s;
  if (standingAt(t_abs_s)) {
    s.box = {pose0.x_m, pose0.y_m, rdogm::wrapPi(pose0.yaw_rad), length_m, width_m};
    return s;
  }
  const double t_s = t_abs_s - moves_from_s;  // time in motion
  const double h = pose0.yaw_rad + yaw_rate_rps * t_s;
  if (std::fabs(yaw_rate_rps) < 1e-9) {
    s.box.cx_m = pose0.x_m + speed_mps * t_s * std::cos(pose0.yaw_rad);
    s.box.cy_m = pose0.y_m + speed_mps * t_s * std::sin(pose0.yaw_rad);
  } else {
    const double r = speed_mps / yaw_rate_rps;
    s.box.cx_m = pose0.x_m + r * (std::sin(h) - std::sin(pose0.yaw_rad));
    s.box.cy_m = pose0.y_m + r * (std::cos(pose0.yaw_rad) - std::cos(h));
  }
  s.box.yaw_rad = rdogm::wrapPi(h);
  s.box.length_m = length_m;
  s.box.width_m = width_m;
  s.vx_mps = speed_mps * std::cos(h);
  s.vy_mps = speed_mps * std::sin(h);
  s.yaw_rate_rps = yaw_rate_rps;
  return s;
}

namespace {

Pose2 toWorld(const Pose2& origin, double x, double y, double yaw) {
  const double c = std::cos(origin.yaw_rad), s = std::sin(origin.yaw_rad);
  return {origin.x_m + c * x - s * y, origin.y_m + s * x + c * y,
          rdogm::wrapPi(origin.yaw_rad + yaw)};
}

bool inSideStreet(const StreetSpec& st, double x0, double x1) {
  for (const double xs : st.side_streets_x_m) {
    if (x1 > xs - 0.5 * st.side_street_width_m && x0 < xs + 0.5 * st.side_street_width_m) {
      return true;
    }
  }
  return false;
}

void addStatic(World& w, const ScenarioConfig& sc, const SensorsConfig& cfg, const StaticSpec& s) {
  StaticObject o;
  o.profile = cfg.profile(s.profile);
  const Pose2 p = toWorld(sc.world_origin, s.x_m, s.y_m, s.heading_rad);
  o.box = {p.x_m, p.y_m, p.yaw_rad, s.length_m > 0.0 ? s.length_m : o.profile.length_m,
           s.width_m > 0.0 ? s.width_m : o.profile.width_m};
  w.statics.push_back(o);
}

void generateStreet(World& w, const ScenarioConfig& sc, const SensorsConfig& cfg, Rng& rng) {
  const StreetSpec& st = sc.street;
  for (const double y : st.wall_sides_y_m) {
    double x = st.x_start_m;
    while (x < st.x_end_m) {
      const double len = rng.uniform(st.wall_segment_length_m.lo, st.wall_segment_length_m.hi);
      const double x1 = std::min(x + len, st.x_end_m);
      // Cut the facade where side streets open.
      std::vector<std::pair<double, double>> pieces = {{x, x1}};
      for (const double xs : st.side_streets_x_m) {
        const double c0 = xs - 0.5 * st.side_street_width_m, c1 = xs + 0.5 * st.side_street_width_m;
        std::vector<std::pair<double, double>> next;
        for (const auto& [a, b] : pieces) {
          if (c1 <= a || c0 >= b) {
            next.emplace_back(a, b);
            continue;
          }
          if (c0 > a) next.emplace_back(a, c0);
          if (c1 < b) next.emplace_back(c1, b);
        }
        pieces = next;
      }
      for (const auto& [a, b] : pieces) {
        if (b - a > 1.0)
          addStatic(w, sc, cfg, {"wall", 0.5 * (a + b), y, 0.0, b - a, st.wall_thickness_m});
      }
      x = x1 + rng.uniform(st.wall_gap_m.lo, st.wall_gap_m.hi);
    }
  }
  for (const double y : st.pole_sides_y_m) {
    double x = st.x_start_m + rng.uniform(0.0, st.pole_spacing_m.hi);
    while (x < st.x_end_m) {
      if (!inSideStreet(st, x - 0.2, x + 0.2)) addStatic(w, sc, cfg, {"pole", x, y, 0.0, 0.0, 0.0});
      x += rng.uniform(st.pole_spacing_m.lo, st.pole_spacing_m.hi);
    }
  }
  for (const double y : st.parked_sides_y_m) {
    double x = st.x_start_m;
    while (x < st.x_end_m) {
      const double len = rng.uniform(st.parked_length_m.lo, st.parked_length_m.hi);
      const bool fill = rng.bernoulli(st.parked_probability);
      if (fill && !inSideStreet(st, x, x + len)) {
        const double yaw = rng.normal(0.0, 0.02);
        addStatic(w, sc, cfg, {"parked_car", x + 0.5 * len, y, yaw, len, 0.0});
      }
      x += len + rng.uniform(st.parked_gap_m.lo, st.parked_gap_m.hi);
    }
  }
}

void addMoving(World& w, const ScenarioConfig& sc, const SensorsConfig& cfg, const ObjectSpec& s,
               Rng& rng) {
  MovingObject o;
  o.profile = cfg.profile(s.profile);
  o.track_id = rng.hex32();
  o.pose0 = toWorld(sc.world_origin, s.x_m, s.y_m, s.heading_rad);
  o.speed_mps = s.speed_mps;
  o.yaw_rate_rps = s.yaw_rate_rps;
  o.start_s = s.start_s;
  o.end_s = s.end_s;
  o.moves_from_s = s.moves_from_s;
  o.length_m = o.profile.length_m;
  o.width_m = o.profile.width_m;
  w.moving.push_back(o);
}

std::vector<rs::OdometrySample> integrateEgo(const ScenarioConfig& sc, double duration_s) {
  std::vector<rs::OdometrySample> odo;
  const double dt_out_s = 1.0 / sc.odometry_rate_hz;
  const int substeps = 10;
  const double dt_s = dt_out_s / substeps;
  const int n_out = static_cast<int>(std::ceil(duration_s * sc.odometry_rate_hz)) + 2;
  double x = sc.world_origin.x_m, y = sc.world_origin.y_m, yaw = sc.world_origin.yaw_rad;
  double v = sc.ego_initial_speed_mps;
  const auto segmentAt = [&](double t) {
    double t0 = 0.0;
    for (const auto& s : sc.ego_segments) {
      if (t < t0 + s.duration_s) return s;
      t0 += s.duration_s;
    }
    return EgoSegment{};
  };
  for (int k = 0; k < n_out; ++k) {
    const double t = k * dt_out_s;
    const EgoSegment seg = segmentAt(t);
    rs::OdometrySample s;
    s.timestamp_us = sc.time_origin_us + static_cast<std::int64_t>(std::llround(t * 1e6));
    s.x_seq_m = x;
    s.y_seq_m = y;
    s.yaw_seq_rad = rdogm::wrapPi(yaw);
    s.vx_mps = v;
    s.yaw_rate_rps = v > 0.0 ? seg.yaw_rate_rps : 0.0;
    odo.push_back(s);
    for (int i = 0; i < substeps; ++i) {
      const EgoSegment sg = segmentAt(t + i * dt_s);
      const double w = v > 0.0 ? sg.yaw_rate_rps : 0.0;
      const double v_next = std::max(0.0, v + sg.accel_mps2 * dt_s);
      const double v_mid = 0.5 * (v + v_next);
      const double yaw_mid = yaw + 0.5 * w * dt_s;
      x += v_mid * dt_s * std::cos(yaw_mid);
      y += v_mid * dt_s * std::sin(yaw_mid);
      yaw += w * dt_s;
      v = v_next;
    }
  }
  return odo;
}

}  // namespace

World buildWorld(const ScenarioConfig& sc, const SensorsConfig& cfg, double duration_s, Rng& rng) {
  World w;
  for (const auto& s : sc.statics) addStatic(w, sc, cfg, s);
  if (sc.street.enabled) generateStreet(w, sc, cfg, rng);
  for (const auto& o : sc.objects) addMoving(w, sc, cfg, o, rng);
  for (const auto& g : sc.traffic) {
    for (int i = 0; i < g.count; ++i) {
      ObjectSpec s;
      s.profile = g.profile;
      s.x_m = rng.uniform(g.x_m.lo, g.x_m.hi);
      s.y_m = rng.uniform(g.y_m.lo, g.y_m.hi);
      s.heading_rad = rng.uniform(g.heading_rad.lo, g.heading_rad.hi);
      s.speed_mps = rng.uniform(g.speed_mps.lo, g.speed_mps.hi);
      addMoving(w, sc, cfg, s, rng);
    }
  }
  w.odometry = integrateEgo(sc, duration_s);
  return w;
}

}  // namespace rdogm::sim
