// Behaviour of the whole filter on synthetic radar input: wall, moving and crossing targets,
// Radar-Dynablox, ego motion, the two modes, bad input and the invariants after every update.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>

#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/dogm/probability.hpp"
#include "synthetic_radar.hpp"

namespace rdogm::dogm {
namespace {

using testing::append;
using testing::detect;
using testing::ego;
using testing::frontRadar;
using testing::scan;
using testing::segment;

constexpr std::int64_t kStepUs = 50000;  // 20 Hz

// "" when every cell is a distribution and every particle weight is finite and spread so that a
// cell's weights sum to its dynamic probability; else the first violation.
std::string invariantViolation(const DogmFilter& f) {
  const CellGrid& g = f.cells();
  for (int c = 0; c < g.numCells(); ++c) {
    const float v[4] = {g.p_unknown[c], g.p_free[c], g.p_static[c], g.p_dynamic[c]};
    double s = 0.0;
    for (float x : v) {
      if (!(x >= 0.0f && x <= 1.0f)) {
        std::ostringstream o;
        o << "cell " << c << " probability " << x << " outside [0,1]";
        return o.str();
      }
      s += x;
    }
    if (std::fabs(s - 1.0) > 1e-5) {
      std::ostringstream o;
      o << "cell " << c << " sums to " << s;
      return o.str();
    }
  }
  const ParticleSet& p = f.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p.weight[i]) || p.weight[i] < 0.0f || !std::isfinite(p.x_m[i]) ||
        !std::isfinite(p.vx_mps[i])) {
      return "particle " + std::to_string(i) + " not finite";
    }
  }
  for (std::size_t i = 0; i < p.size();) {
    const int c = p.cell[i];
    if (c < 0 || c >= g.numCells()) return "particle outside the grid";
    const double w = p.cellWeight(c);
    if (std::fabs(w - g.p_dynamic[c]) > 1e-4) {
      std::ostringstream o;
      o << "cell " << c << " weights " << w << " != P(dyn) " << g.p_dynamic[c];
      return o.str();
    }
    i = p.cellEnd(c);
  }
  return "";
}

int argmaxAt(const DogmFilter& f, double x, double y) {
  const int c = f.geometry().cellIndex(x, y);
  return c < 0 ? -1 : f.cells().argmax(c);
}

// Fraction of the given world points whose cell has the given argmax.
double fractionWithState(const DogmFilter& f, const std::vector<std::pair<double, double>>& pts,
                         int state) {
  int n = 0, k = 0;
  for (const auto& [x, y] : pts) {
    ++n;
    k += argmaxAt(f, x, y) == state;
  }
  return n ? static_cast<double>(k) / n : 0.0;
}

std::vector<std::pair<double, double>> linePoints(double x0, double y0, double x1, double y1,
                                                  double step) {
  std::vector<std::pair<double, double>> out;
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = static_cast<int>(len / step);
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    out.emplace_back(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
  }
  return out;
}

// --- a crossing car: 4.5 m x 1.8 m, moving along +y at x = 15 m; detections on the side facing
// the sensor plus the front corner, range rates from its velocity.
std::vector<Detection> crossingCar(const EgoState& e, const SensorMount& m, double yc, double v) {
  const double x_near = 15.0 - 0.9;
  auto d = segment(e, m, x_near, yc - 2.25, x_near, yc + 2.25, 0.25, 0.0, v);
  append(d, segment(e, m, x_near, yc + 2.25, x_near + 1.8, yc + 2.25, 0.6, 0.0, v));
  return d;
}

// Cells with argmax dynamic farther than radius_m from (x, y).
int farDynamic(const DogmFilter& f, double x, double y, double radius_m) {
  int n = 0;
  const GridGeometry& g = f.geometry();
  for (int c = 0; c < g.numCells(); ++c) {
    if (f.cells().argmax(c) != kD) continue;
    double cx = 0, cy = 0;
    g.cellCenter(c, cx, cy);
    n += std::hypot(cx - x, cy - y) > radius_m;
  }
  return n;
}

struct CrossingOutcome {
  double dyn_fraction_at_crossing = 0.0;  // of the car's side cells, while |y| < 1.5 m
  double static_fraction_at_crossing = 0.0;
};

CrossingOutcome runCrossing(Mode mode, bool check_invariants = false) {
  DogmParams p = DogmParams::defaults();
  p.applyMode(mode);
  DogmFilter f(p, 42);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const double v = 8.3;  // 30 km/h (paper IV-A)
  // Static background: a wall at x = 30 m.
  const auto wall = segment(e, m, 30.0, -15.0, 30.0, 15.0, 0.5);
  CrossingOutcome out;
  int samples = 0;
  for (int k = 0; k < 60; ++k) {
    const double t_s = k * kStepUs * 1e-6;
    const double yc = -10.0 + v * t_s;
    // The car hides the part of the wall behind it (as seen from the sensor at the origin).
    std::vector<Detection> d;
    const double a0 = std::atan2(yc - 2.5, 14.0), a1 = std::atan2(yc + 2.5, 14.0);
    for (const auto& w : wall) {
      const double a = std::atan2(w.y_m, w.x_m);
      if (a < a0 || a > a1) d.push_back(w);
    }
    append(d, crossingCar(e, m, yc, v));
    const UpdateResult r = f.update(scan(k * kStepUs, m, e, d));
    EXPECT_EQ(r.status, UpdateStatus::kOk);
    if (check_invariants) {
      EXPECT_EQ(invariantViolation(f), "") << "after scan " << k;
    }
    if (std::getenv("DOGM_DEBUG")) {
      const auto cd = crossingCar(e, m, yc, v);
      int cnt[4] = {0, 0, 0, 0};
      for (const auto& dd : cd) {
        const int a = argmaxAt(f, dd.x_m, dd.y_m);
        if (a >= 0) ++cnt[a];
      }
      std::cout << modeName(mode) << " k=" << k << " yc=" << yc
                << " vr_mid=" << cd[cd.size() / 3].range_rate_compensated_mps << " U" << cnt[0]
                << " F" << cnt[1] << " S" << cnt[2] << " D" << cnt[3]
                << " wallS=" << fractionWithState(f, linePoints(30, 5, 30, 14, 0.2), kS)
                << " farD=" << farDynamic(f, 15.0, yc, 4.0) << " np=" << f.numParticles()
                << " corr=" << r.corrected_cells << "\n";
    }
    if (std::fabs(yc) < 1.5) {
      const auto side = linePoints(14.1, yc - 2.0, 14.1, yc + 2.0, 0.2);
      out.dyn_fraction_at_crossing += fractionWithState(f, side, kD);
      out.static_fraction_at_crossing += fractionWithState(f, side, kS);
      ++samples;
    }
  }
  if (samples > 0) {
    out.dyn_fraction_at_crossing /= samples;
    out.static_fraction_at_crossing /= samples;
  }
  return out;
}

// A car-sized arc of detections at range_m around the sensor (origin), centred at angle_rad,
// every point moving with v_tan along its circle and v_rad along its ray: with v_rad = 0 the
// range rate of every detection is exactly 0 although the target moves at v_tan.
std::vector<Detection> arcTarget(const EgoState& e, const SensorMount& m, double range_m,
                                 double angle_rad, double half_len_m, double v_tan, double v_rad) {
  std::vector<Detection> out;
  const int n = static_cast<int>(half_len_m / 0.25);
  for (int i = -n; i <= n; ++i) {
    const double a = angle_rad + i * 0.25 / range_m;
    const double c = std::cos(a), s = std::sin(a);
    out.push_back(
        detect(e, m, range_m * c, range_m * s, v_rad * c - v_tan * s, v_rad * s + v_tan * c));
  }
  return out;
}

struct ArcOutcome {
  double dyn = 0.0, stat = 0.0;  // fractions of the target's detection cells at the end
};

// 10 scans approaching (range rate -3 m/s, dynamic), then 20 scans (1 s) of purely tangential
// motion at 8.3 m/s: range rate exactly 0. gate: correction.range_rate_gate_mps (< 0: shipped).
ArcOutcome runArc(Mode mode, double gate = -1.0) {
  DogmParams p = DogmParams::defaults();
  p.applyMode(mode);
  if (gate >= 0.0) p.correction.range_rate_gate_mps = gate;
  DogmFilter f(p, 7);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  double range = 20.0, angle = -0.6;
  const double v_tan = 8.3, dt = kStepUs * 1e-6;
  std::vector<Detection> last;
  for (int k = 0; k < 30; ++k) {
    const double v_rad = k < 10 ? -3.0 : 0.0;
    last = arcTarget(e, m, range, angle, 2.25, v_tan, v_rad);
    f.update(scan(k * kStepUs, m, e, last));
    range += v_rad * dt;
    angle += v_tan / range * dt;
  }
  ArcOutcome o;
  for (const auto& d : last) {
    const int a = argmaxAt(f, d.x_m, d.y_m);
    o.dyn += a == kD;
    o.stat += a == kS;
  }
  o.dyn /= last.size();
  o.stat /= last.size();
  return o;
}

// Eq. 14 as printed (no range-rate gate) keeps the tangential target dynamic; HSBOF-RS (no
// correction) lets it turn static. With the shipped gate (0.5 m/s) the particles born at −3 m/s
// radial fail it right after the turn, until eq. 16 and resampling have moved them to the new
// motion: fewer of the cells stay dynamic (seeds 1–12: 0.32–0.84, mean 0.56; as printed
// 0.74–1.00, mean 0.92; docs/algorithm.md 8), still more than static, unlike HSBOF-RS.
TEST(DogmFilter, TangentialTargetWithZeroRangeRateStaysDynamicOnlyInRadarCentric) {
  const ArcOutcome printed = runArc(Mode::kRadarCentric, 0.0);
  const ArcOutcome rc = runArc(Mode::kRadarCentric);
  const ArcOutcome hs = runArc(Mode::kHsbofRs);
  std::cout << "arc radar_centric as printed dyn " << printed.dyn << " static " << printed.stat
            << "; shipped gate dyn " << rc.dyn << " static " << rc.stat << "; hsbof_rs dyn "
            << hs.dyn << " static " << hs.stat << "\n";
  EXPECT_GE(printed.dyn, 0.7);
  EXPECT_LE(printed.stat, 0.1);
  EXPECT_GE(rc.dyn, 0.45);   // seed 7: 0.53
  EXPECT_LE(rc.stat, 0.25);  // seed 7: 0.16
  EXPECT_GE(hs.stat, 0.5);
  EXPECT_LE(hs.dyn, 0.2);
}

TEST(DogmFilter, WallSeenRepeatedlyBecomesStaticAndSpaceBeforeItFree) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const auto wall = segment(e, m, 20.0, -6.0, 20.0, 6.0, 0.25);
  const auto pts = linePoints(20.0, -5.0, 20.0, 5.0, 0.2);
  std::vector<double> frac;
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(f.update(scan(k * kStepUs, m, e, wall)).status, UpdateStatus::kOk);
    ASSERT_EQ(invariantViolation(f), "");
    frac.push_back(fractionWithState(f, pts, kS));
  }
  EXPECT_GE(frac.back(), 0.95);
  EXPECT_GE(frac[1], 0.9);
  const int wall_cell = f.geometry().cellIndex(20.05, 0.05);
  EXPECT_GT(f.cells().p_static[wall_cell], 0.9f);
  EXPECT_LT(f.cells().p_dynamic[wall_cell], 0.05f);
  EXPECT_EQ(fractionWithState(f, linePoints(5.0, -3.0, 17.0, 3.0, 0.2), kF), 1.0);
  EXPECT_EQ(argmaxAt(f, -10.0, 0.0), kU);  // behind the sensor
  EXPECT_EQ(f.numParticles(), 0u);         // nothing dynamic, no particles
}

// multipath.*, here without the partner test: a moving detection whose line of sight crosses the
// static wall is a mirror image and not used; moving ones in front of the wall or beside it, and
// static ones behind it, are; with the test off every detection is used.
TEST(DogmFilter, MovingDetectionsBehindAStaticWallAreTakenAsMultipath) {
  for (const double p_min : {0.0, 0.7}) {
    DogmParams p = DogmParams::defaults();
    p.multipath.static_p_min = p_min;
    p.multipath.partner_radius_m = 0.0;  // every moving detection behind the wall
    DogmFilter f(p, 1);
    const SensorMount m = frontRadar();
    const EgoState e = ego(0, 0, 0);
    const auto wall = segment(e, m, 20.0, -4.0, 20.0, 4.0, 0.25);
    for (int k = 0; k < 6; ++k) ASSERT_EQ(f.update(scan(k * kStepUs, m, e, wall)).status, UpdateStatus::kOk);
    ASSERT_GT(f.cells().p_static[f.geometry().cellIndex(20.05, 0.05)], 0.9f);
    auto d = wall;
    const std::size_t n_wall = d.size();
    d.push_back(detect(e, m, 26.0, 0.5, 5.0, 0.0));   // moving, behind the wall: the ghost
    d.push_back(detect(e, m, 24.0, -1.0, 0.0, 0.0));  // static, behind the wall
    d.push_back(detect(e, m, 15.0, 0.0, 5.0, 0.0));   // moving, in front of it
    d.push_back(detect(e, m, 26.0, 12.0, 5.0, 0.0));  // moving, beside the wall (ray misses it)
    d.push_back(detect(e, m, 20.6, 1.0, 5.0, 0.0));   // moving, within margin_m of the wall
    const UpdateResult r = f.update(scan(6 * kStepUs, m, e, d));
    ASSERT_EQ(r.status, UpdateStatus::kOk);
    EXPECT_EQ(r.detections_multipath, p_min > 0.0 ? 1u : 0u) << "p_min " << p_min;
    EXPECT_EQ(r.detections_used, n_wall + (p_min > 0.0 ? 4u : 5u));
    EXPECT_EQ(invariantViolation(f), "");
  }
}

// multipath.partner_radius_m: a moving detection behind a wall is a ghost only when a mover stands
// at its mirror image across the wall: a moving detection of the same scan, or dynamic cells of
// the grid (the car seen in earlier scans, this time only in the mirror). The wall is oblique
// (y = x - 20), so the mirror needs the wall's direction from its static cells: mirrored along
// the line of sight instead, the ghost at (24, -6) would land at about (8, -2), 8.5 m from the car
// at (14, 4).
TEST(DogmFilter, AGhostNeedsAMoverAtItsMirrorImageAcrossTheWall) {
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const auto wall = segment(e, m, 14.0, -6.0, 26.0, 6.0, 0.2);
  const auto car = segment(e, m, 13.6, 4.0, 14.4, 4.0, 0.2, 5.0, 5.0);  // its moving returns
  enum class Car { kNone, kInScan, kInGrid };
  struct Case {
    double partner_radius_m;
    Car car;
    std::size_t expected_multipath;
  };
  for (const Case& k : {Case{0.0, Car::kNone, 2u}, Case{1.5, Car::kInScan, 1u},
                        Case{1.5, Car::kInGrid, 1u}, Case{1.5, Car::kNone, 0u}}) {
    DogmParams p = DogmParams::defaults();
    p.multipath.static_p_min = 0.7;
    p.multipath.partner_radius_m = k.partner_radius_m;
    DogmFilter f(p, 1);
    for (int s = 0; s < 6; ++s) {
      auto d = wall;
      if (k.car == Car::kInGrid && s >= 1) d.insert(d.end(), car.begin(), car.end());
      ASSERT_EQ(f.update(scan(s * kStepUs, m, e, d)).status, UpdateStatus::kOk);
    }
    ASSERT_GT(f.cells().p_static[f.geometry().cellIndex(16.05, -3.95)], 0.7f);
    const float car_dyn = f.cells().p_dynamic[f.geometry().cellIndex(14.05, 4.05)];
    if (k.car == Car::kInGrid) {
      ASSERT_GE(car_dyn, 0.5f);
    } else {
      ASSERT_LT(car_dyn, 0.5f);
    }
    auto d = wall;
    const std::size_t n_wall = d.size();
    d.push_back(detect(e, m, 24.0, -6.0, 5.0, 0.0));  // behind the wall: the car's mirror image
    d.push_back(detect(e, m, 27.0, 2.0, 5.0, 0.0));   // behind the wall, mirror (22, 7): nobody
    if (k.car == Car::kInScan) d.push_back(detect(e, m, 14.0, 4.0, 5.0, 5.0));
    const UpdateResult r = f.update(scan(6 * kStepUs, m, e, d));
    ASSERT_EQ(r.status, UpdateStatus::kOk);
    EXPECT_EQ(r.detections_multipath, k.expected_multipath)
        << "partner radius " << k.partner_radius_m << ", car " << static_cast<int>(k.car);
    EXPECT_EQ(r.detections_used, d.size() - k.expected_multipath);
    EXPECT_GE(r.detections_used, n_wall);
    EXPECT_EQ(invariantViolation(f), "");
  }
}

// multipath.min_grazing_angle_rad: a surface that the line of sight meets at a flat angle is no
// mirror. The wall rises at 20 deg (y = tan 20 deg (x - 10) - 3) and crosses the ray along the x
// axis at x = 18.24; the moving detection at (24, 0) lies 1.97 m behind it, and a mover stands at
// its mirror image (22.65, 3.70), in front of the wall. Under a small bound that detection is
// dropped; under the shipped 35 deg it is kept (in the crossing scenarios such
// partners were the object's own detections further along a grazing ray, docs/algorithm.md 23).
TEST(DogmFilter, ASurfaceMetAtAGrazingAngleIsNoMirror) {
  EXPECT_NEAR(DogmParams::defaults().multipath.min_grazing_angle_rad, 35.0 * kPi / 180.0, 1e-6);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const double t20 = std::tan(20.0 * kPi / 180.0);
  const auto wall = segment(e, m, 10.0, -3.0, 30.0, 20.0 * t20 - 3.0, 0.2);
  const double shipped = DogmParams::defaults().multipath.min_grazing_angle_rad;
  for (const double grazing : {0.0, 10.0 * kPi / 180.0, shipped}) {
    DogmParams p = DogmParams::defaults();
    p.multipath.static_p_min = 0.7;
    p.multipath.partner_radius_m = 1.5;
    p.multipath.min_grazing_angle_rad = grazing;
    DogmFilter f(p, 1);
    for (int s = 0; s < 6; ++s) {
      ASSERT_EQ(f.update(scan(s * kStepUs, m, e, wall)).status, UpdateStatus::kOk);
    }
    auto d = wall;
    d.push_back(detect(e, m, 24.0, 0.0, 5.0, 0.0));    // behind the wall
    d.push_back(detect(e, m, 22.65, 3.70, 5.0, 0.0));  // at its mirror image, in front
    const UpdateResult r = f.update(scan(6 * kStepUs, m, e, d));
    ASSERT_EQ(r.status, UpdateStatus::kOk);
    // The fitted axis meets the ray at 13.4 deg (measured; flatter than the wall's 20 deg: at
    // grazing incidence the occupied footprints stretch along the ray): a mirror under a bound
    // of 0 or 10 deg, none under 35 deg.
    EXPECT_EQ(r.detections_multipath, grazing > 20.0 * kPi / 180.0 ? 0u : 1u)
        << "grazing bound " << grazing;
    EXPECT_EQ(invariantViolation(f), "");
  }
}

// state.occupied_hold_s: a radar that misses an object within the hold time of a scan that saw
// it gives no free evidence there; after the hold its miss counts again.
TEST(DogmFilter, OccupiedHoldWithholdsFreeEvidenceOfAMissWithinTheHoldTimeOnly) {
  const SensorMount m1 = frontRadar(1), m2 = frontRadar(2);
  const EgoState e = ego(0, 0, 0);
  const auto pole = segment(e, m1, 12.0, -0.2, 12.0, 0.2, 0.1);
  struct Outcome {
    float free_after_miss, static_after_miss, static_after_late_miss;
    std::size_t held;
  };
  auto run = [&](double hold_s) {
    DogmParams p = DogmParams::defaults();
    p.state.occupied_hold_s = hold_s;
    DogmFilter f(p, 1);
    for (int k = 0; k < 4; ++k) f.update(scan(k * kStepUs, m1, e, pole));  // seen: static
    const int c = f.geometry().cellIndex(12.05, 0.05);
    const std::int64_t t_seen = 3 * kStepUs;
    Outcome o{};
    const UpdateResult r = f.update(scan(t_seen + 20000, m2, e, {}));  // 20 ms later: a miss
    EXPECT_EQ(invariantViolation(f), "");
    o.held = r.held_cells;
    o.free_after_miss = f.cells().p_free[c];
    o.static_after_miss = f.cells().p_static[c];
    f.update(scan(t_seen + 200000, m2, e, {}));  // 200 ms after the last hit: beyond the hold
    o.static_after_late_miss = f.cells().p_static[c];
    return o;
  };
  const Outcome off = run(0.0), on = run(0.05);
  // Without the hold one empty scan erases the object: implicit free space (eq. 7, mass ~1)
  // against its static mass, the conflict going to unknown (measured 1e-4 = the floor).
  EXPECT_LT(off.static_after_miss, 0.05f);
  EXPECT_EQ(off.held, 0u);
  // With it the miss carries no free evidence: the cell stays static (measured 0.97; only
  // eq. 17 decays it).
  EXPECT_LT(on.free_after_miss, 0.01f);
  EXPECT_GT(on.static_after_miss, 0.9f);
  EXPECT_GT(on.held, 0u);
  // 200 ms after the last hit (hold 50 ms) a miss counts again, as without the hold.
  EXPECT_LT(on.static_after_late_miss, 0.05f);
}

TEST(DogmFilter, TargetWithRangeRate5mpsIsDynamicWithinTwoScans) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  std::vector<double> dyn;
  for (int k = 0; k < 2; ++k) {
    const double x = 15.0 + 5.0 * k * kStepUs * 1e-6;  // receding at 5 m/s
    const auto d = segment(e, m, x, -1.0, x, 1.0, 0.2, 5.0, 0.0);
    const UpdateResult r = f.update(scan(k * kStepUs, m, e, d));
    ASSERT_EQ(r.status, UpdateStatus::kOk);
    ASSERT_EQ(invariantViolation(f), "");
    dyn.push_back(fractionWithState(f, linePoints(x, -0.8, x, 0.8, 0.2), kD));
  }
  EXPECT_GE(dyn[1], 0.9) << "after 1 scan: " << dyn[0];
  EXPECT_GT(f.numParticles(), 0u);
  // Particles carry the target's speed in metres per second along the line of sight.
  const ParticleSet& p = f.particles();
  double vr_sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) vr_sum += p.vx_mps[i];
  EXPECT_NEAR(vr_sum / p.size(), 5.0, 1.0);
}

// particles.birth_decision: one scan of a moving target leaves its cells at most f_d(0) = 0.40
// dynamic (eqs. 6, 12) against 0.60 unknown, so the four-state argmax gives no birth before a
// second hit of the same cell (at 2 Hz a car is metres away by then); the pignistic decision (more
// dynamic than free and than static mass) gives births on the first scan, in the target's cells
// only.
TEST(DogmFilter, PignisticBirthDecisionSeedsParticlesOnTheFirstScanOfAMovingTarget) {
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const auto d = segment(e, m, 15.0, -1.0, 15.0, 1.0, 0.2, 5.0, 0.0);
  for (const BirthDecision rule : {BirthDecision::kArgmax, BirthDecision::kPignistic}) {
    DogmParams p = DogmParams::defaults();
    p.particles.birth_decision = rule;
    DogmFilter f(p, 1);
    const UpdateResult r = f.update(scan(0, m, e, d));
    ASSERT_EQ(r.status, UpdateStatus::kOk);
    ASSERT_EQ(invariantViolation(f), "");
    const CellGrid& g = f.cells();
    const int c = f.geometry().cellIndex(15.0, 0.0);
    EXPECT_LE(g.p_dynamic[c], 0.41f);
    EXPECT_GT(g.p_dynamic[c], g.p_free[c] + g.p_static[c]);
    if (rule == BirthDecision::kArgmax) {
      EXPECT_EQ(r.particles_born, 0u);
      continue;
    }
    EXPECT_GT(f.particles().cellCount(c), 0u);
    EXPECT_GE(r.particles_born, 10u * static_cast<std::size_t>(p.particles.birth_per_cell));
    const ParticleSet& ps = f.particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      ASSERT_NEAR(ps.x_m[i], 15.0, 0.5 + p.particles.birth_max_distance_m) << "particle " << i;
      ASSERT_LE(std::fabs(ps.y_m[i]), 1.0 + 0.5 + p.particles.birth_max_distance_m);
    }
  }
}

// state.free_to_dynamic: a target walks out of free space towards the radar at 1.5 m/s (one
// detection per scan, rcs' 1/3 between a wall and a weak return). The conflict of the free prior
// with its dynamic evidence goes to dynamic, so its cell becomes argmax dynamic (and gets
// particles) after fewer scans than with Yager's rule alone, where the free prior absorbs the hits.
TEST(DogmFilter, AMoverEnteringFreeSpaceTurnsDynamicSoonerWithFreeToDynamic) {
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const auto scansToDynamic = [&](double ftd) {
    DogmParams p = DogmParams::defaults();
    p.state.free_to_dynamic = ftd;
    DogmFilter f(p, 5);
    for (int k = 0; k < 80; ++k) {
      const std::int64_t t = k * kStepUs;
      auto d = segment(e, m, 30.0, -6.0, 30.0, 6.0, 0.3, 0.0, 0.0, 15.0);  // wall behind
      d.push_back(detect(e, m, 25.0, 15.0, 0.0, 0.0, -15.0));              // a weak static return
      const bool walking = k >= 20;  // 1 s of free space first
      const double x = 15.0 - 1.5 * (t * 1e-6 - 1.0);
      if (walking) d.push_back(detect(e, m, x, 0.0, -1.5, 0.0, -5.0));
      EXPECT_EQ(f.update(scan(t, m, e, d)).status, UpdateStatus::kOk);
      EXPECT_EQ(invariantViolation(f), "");
      if (!walking) {
        EXPECT_GT(f.cells().p_free[f.geometry().cellIndex(15.0, 0.0)], 0.5f);
        continue;
      }
      const int c = f.geometry().cellIndex(x, 0.0);
      const CellGrid& g = f.cells();
      if (g.p_dynamic[c] > std::max({g.p_free[c], g.p_static[c], g.p_unknown[c]})) return k - 20;
    }
    return 1000;
  };
  const int with = scansToDynamic(1.0), without = scansToDynamic(0.0);
  std::cout << "scans until dynamic: free_to_dynamic 1 " << with << ", 0 " << without << "\n";
  EXPECT_LE(with, 4);  // measured: 3 against 8
  EXPECT_GE(without, with + 3);
}

// state.evidence_reference_rate_hz: a scan of a radar measured slower than the reference (f) counts
// as reference / f scans of its evidence: in every measured cell the unknown mass U becomes
// U^(reference / f) and the free, static and dynamic masses keep their proportions. A radar at the
// reference rate or faster is untouched (bit-identical grid), and so are a radar's first two scans
// (f is 1 / its shortest interval, taken from two intervals on).
TEST(DogmFilter, ASlowRadarsScanCountsAsReferenceOverItsRateScansOfEvidence) {
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  // A target receding at 5 m/s, scanned at the given times.
  const auto run = [&](double ref_hz, const std::vector<std::int64_t>& times) {
    DogmParams p = DogmParams::defaults();
    p.state.evidence_reference_rate_hz = ref_hz;
    auto f = std::make_unique<DogmFilter>(p, 3);
    for (const std::int64_t t : times) {
      const double x = 15.0 + 5.0 * t * 1e-6;
      const auto d = segment(e, m, x, -1.0, x, 1.0, 0.2, 5.0, 0.0);
      EXPECT_EQ(f->update(scan(t, m, e, d)).status, UpdateStatus::kOk);
    }
    return f;
  };
  const auto same = [](const DogmFilter& a, const DogmFilter& b) {
    return a.cells().p_dynamic == b.cells().p_dynamic && a.cells().p_free == b.cells().p_free &&
           a.cells().p_unknown == b.cells().p_unknown && a.numParticles() == b.numParticles();
  };
  // 20 Hz: the reference 12 Hz changes nothing; nor with its second scan dropped (a first
  // interval of 0.1 s): still a 20 Hz radar.
  const std::vector<std::int64_t> at20{0, 50'000, 100'000, 150'000, 200'000, 250'000};
  EXPECT_TRUE(same(*run(0.0, at20), *run(12.0, at20)));
  const std::vector<std::int64_t> dropped{0, 100'000, 150'000, 200'000, 250'000};
  EXPECT_TRUE(same(*run(0.0, dropped), *run(12.0, dropped)));
  // 2 Hz: the second scan is untouched (the rate is taken from two intervals on) ...
  EXPECT_TRUE(same(*run(0.0, {0, 500'000}), *run(12.0, {0, 500'000})));
  // ... the third counts sixfold, in every measured cell.
  const auto a = run(0.0, {0, 500'000, 1'000'000});
  const auto b = run(12.0, {0, 500'000, 1'000'000});
  const MeasurementGrid& ma = a->lastMeasurement();
  const MeasurementGrid& mb = b->lastMeasurement();
  ASSERT_EQ(ma.size(), mb.size());
  ASSERT_GT(ma.size(), 100u);
  std::size_t occupied = 0;
  for (std::size_t k = 0; k < ma.size(); ++k) {
    ASSERT_EQ(ma.cell[k], mb.cell[k]);
    const double u = ma.m_u[k];
    EXPECT_NEAR(mb.m_u[k], std::pow(u, 6.0), 1e-5) << "cell " << ma.cell[k];
    if (u >= 1.0) continue;
    const double g = (1.0 - std::pow(u, 6.0)) / (1.0 - u);
    EXPECT_NEAR(mb.m_f[k], g * ma.m_f[k], 1e-5);
    EXPECT_NEAR(mb.m_s[k], g * ma.m_s[k], 1e-5);
    EXPECT_NEAR(mb.m_d[k], g * ma.m_d[k], 1e-5);
    if (ma.cls[k] == MeasClass::kOccupied && ma.m_d[k] > 0.3f) {
      ++occupied;
      EXPECT_GT(mb.m_d[k], 0.8f) << "one 2 Hz hit of 0.3+ dynamic evidence";  // 1 - 0.7^6 = 0.88
    }
  }
  EXPECT_GT(occupied, 5u);
  EXPECT_EQ(invariantViolation(*b), "");
}

// HSBOF-RS (particles: global_budget): the set is global_budget particles after every update;
// each update draws global_birth_share of it anew, in the cells with new-born dynamic mass, with
// velocities from the uniform prior (no range rate); the particles whose velocity predicts them
// into the target's next cells take its dynamic mass, so over the scans the set converges on the
// target's velocity, which the first births do not know.
TEST(DogmFilter, HsbofRsDrawsItsBudgetWhereDynamicMassIsNewAndConvergesOnTheVelocity) {
  DogmParams p = DogmParams::defaults();
  p.applyMode(Mode::kHsbofRs);
  ASSERT_EQ(p.particles.global_budget, 1500u);
  ASSERT_DOUBLE_EQ(p.particles.global_birth_share, 0.1);
  DogmFilter f(p, 5);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const double v = 5.0;  // receding along the line of sight
  auto nearShare = [&](double x, double tol_mps, double& share_near, double& share_vel) {
    const ParticleSet& ps = f.particles();
    std::size_t near = 0, vel = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      near += std::fabs(ps.x_m[i] - x) < 1.5 && std::fabs(ps.y_m[i]) < 2.0;
      vel += std::hypot(ps.vx_mps[i] - v, ps.vy_mps[i]) < tol_mps;
    }
    share_near = static_cast<double>(near) / ps.size();
    share_vel = static_cast<double>(vel) / ps.size();
  };
  double near0 = 0, vel0 = 0, near1 = 0, vel1 = 0;
  for (int k = 0; k < 30; ++k) {
    const double x = 15.0 + v * k * kStepUs * 1e-6;
    // a wall behind it: its rays observe the space around the target (the ray-cast ISM
    // measures nothing else)
    auto d = segment(e, m, 30.0, -12.0, 30.0, 12.0, 0.25);
    append(d, segment(e, m, x, -1.0, x, 1.0, 0.2, v, 0.0));
    const UpdateResult r = f.update(scan(k * kStepUs, m, e, d));
    ASSERT_EQ(r.status, UpdateStatus::kOk);
    ASSERT_EQ(invariantViolation(f), "") << "after scan " << k;
    ASSERT_EQ(f.numParticles(), 1500u) << "after scan " << k;
    if (k == 0) {
      EXPECT_EQ(r.particles_born, 150u);
      nearShare(x, 2.0, near0, vel0);
    }
    if (k == 29) nearShare(x, 2.0, near1, vel1);
  }
  std::cout << "hsbof_rs: share near the target " << near0 << " -> " << near1
            << ", within 2 m/s of its velocity " << vel0 << " -> " << vel1 << "\n";
  EXPECT_DOUBLE_EQ(near0, 1.0);  // births only where the target's cells are
  EXPECT_LT(vel0, 0.05);         // uniform over a 30 m/s disc: pi 2^2 / (pi 30^2) = 0.4 %
  EXPECT_GE(near1, 0.8);
  EXPECT_GE(vel1, 0.5);  // the right velocities survive
}

// particles.birth_fit_share: a rigid target seen over 11 degrees of azimuth has range rates that
// fix its tangential velocity (the slope of v_r over the azimuth); births take it from the fit
// instead of the uniform prior, whose tangential spread is +-12 m/s
// (particles.birth_tangential_max_mps).
TEST(DogmFilter, BirthVelocityFollowsTheRangeRateFitOfTheTarget) {
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const double vx = 2.0, vy = 6.0;  // mostly tangential at x = 15 m
  struct Stats {
    double mean_vy = 0.0, std_vy = 0.0;
    std::size_t n = 0;
  };
  const auto run = [&](double share) {
    DogmParams p = DogmParams::defaults();
    p.particles.birth_fit_share = share;
    DogmFilter f(p, 3);
    for (int k = 0; k < 2; ++k) {  // cells turn dynamic in the second scan (births)
      const double dt = k * kStepUs * 1e-6;
      const auto d =
          segment(e, m, 15.0 + vx * dt, -1.5 + vy * dt, 15.0 + vx * dt, 1.5 + vy * dt, 0.2, vx, vy);
      const UpdateResult r = f.update(scan(k * kStepUs, m, e, d));
      EXPECT_EQ(r.status, UpdateStatus::kOk);
      EXPECT_EQ(invariantViolation(f), "");
    }
    const ParticleSet& ps = f.particles();
    Stats st;
    st.n = ps.size();
    for (std::size_t i = 0; i < st.n; ++i) st.mean_vy += ps.vy_mps[i];
    st.mean_vy /= static_cast<double>(std::max<std::size_t>(st.n, 1));
    for (std::size_t i = 0; i < st.n; ++i) {
      st.std_vy += (ps.vy_mps[i] - st.mean_vy) * (ps.vy_mps[i] - st.mean_vy);
    }
    st.std_vy = std::sqrt(st.std_vy / static_cast<double>(std::max<std::size_t>(st.n, 1)));
    return st;
  };
  const Stats fit = run(1.0), prior = run(0.0);
  std::cout << "fit: n " << fit.n << " vy " << fit.mean_vy << " +- " << fit.std_vy << "; prior: n "
            << prior.n << " vy " << prior.mean_vy << " +- " << prior.std_vy << "\n";
  ASSERT_GT(fit.n, 50u);
  ASSERT_GT(prior.n, 50u);
  EXPECT_NEAR(fit.mean_vy, vy, 0.5);
  EXPECT_LT(fit.std_vy, 1.5);
  // uniform over +-particles.birth_tangential_max_mps (12 m/s): 6.9 m/s
  EXPECT_GT(prior.std_vy, 5.0);
  EXPECT_LT(prior.std_vy, 8.5);
}

TEST(DogmFilter, CrossingTargetStaysDynamicThroughZeroRangeRateInRadarCentric) {
  const CrossingOutcome rc = runCrossing(Mode::kRadarCentric, true);
  const CrossingOutcome hs = runCrossing(Mode::kHsbofRs);
  std::cout << "radar_centric dyn " << rc.dyn_fraction_at_crossing << " static "
            << rc.static_fraction_at_crossing << "\nhsbof_rs dyn " << hs.dyn_fraction_at_crossing
            << " static " << hs.static_fraction_at_crossing << "\n";
  EXPECT_GE(rc.dyn_fraction_at_crossing, 0.9);
  EXPECT_LE(rc.static_fraction_at_crossing, 0.05);
  // The baseline keeps far less of the car dynamic where the range rate vanishes (eqs. 8-9 make
  // its cells static there; only the particles carry dynamic mass into them).
  EXPECT_LE(hs.dyn_fraction_at_crossing, 0.7);
  EXPECT_GE(hs.static_fraction_at_crossing, 0.2);
}

// T_static is a time (0.2 s): at 20 Hz the 5th static scan converts (4 observations), at 10 Hz
// the 3rd (2 observations), 0.2 s after the first static one in both.
TEST(DogmFilter, SlowObjectInLongFreeSpaceTurnsDynamicByDynabloxAfterTStatic) {
  struct Case {
    bool dynablox;
    std::int64_t step_us;
    int t_static_scans;
  };
  for (const Case k :
       {Case{true, kStepUs, 4}, Case{true, 2 * kStepUs, 2}, Case{false, kStepUs, 4}}) {
    const bool dynablox = k.dynablox;
    const std::int64_t step_us = k.step_us;
    DogmParams p = DogmParams::defaults();  // T_static 0.2 s, T_free 12 observations
    ASSERT_EQ(
        FalseStaticDetector::countsAt(p.dynablox, 1e6 / static_cast<double>(step_us)).t_static,
        k.t_static_scans);
    p.dynablox.enabled = dynablox;
    DogmFilter f(p, 3);
    const SensorMount m = frontRadar();
    const EgoState e = ego(0, 0, 0);
    const auto wall = segment(e, m, 25.0, -8.0, 25.0, 8.0, 0.25);
    const double xo = 12.05, yo = 0.05;
    for (int k = 0; k < 20; ++k) f.update(scan(k * step_us, m, e, wall));
    const int c = f.geometry().cellIndex(xo, yo);
    ASSERT_EQ(f.cells().argmax(c), kF);
    ASSERT_GE(f.cells().p_free[c], p.dynablox.free_confidence);
    // A pedestrian-sized object appears, moving so slowly that its range rate is ~0.
    int first_static = -1, first_dynamic = -1;
    std::vector<int> states;
    for (int k = 20; k < 40; ++k) {
      auto d = wall;
      append(d, segment(e, m, xo, yo - 0.3, xo, yo + 0.3, 0.1, 0.0, 0.1));
      const UpdateResult r = f.update(scan(k * step_us, m, e, d));
      ASSERT_EQ(invariantViolation(f), "");
      EXPECT_NEAR(r.scan_rate_hz, 1e6 / static_cast<double>(step_us), 1e-6);  // measured
      const int a = f.cells().argmax(c);
      states.push_back(a);
      if (std::getenv("DOGM_DEBUG")) {
        std::cout << "k=" << k << " a=" << a << " u=" << f.cells().p_unknown[c]
                  << " f=" << f.cells().p_free[c] << " s=" << f.cells().p_static[c]
                  << " d=" << f.cells().p_dynamic[c] << " np=" << f.particles().cellCount(c)
                  << " fsd=" << r.false_static_cells << "\n";
      }
      if (a == kS && first_static < 0) first_static = k;
      if (a == kD && first_dynamic < 0) {
        first_dynamic = k;
        EXPECT_GT(r.false_static_cells, 0u);
      }
    }
    ASSERT_GE(first_static, 0) << "the object never became static";
    if (dynablox) {
      // static in scans first_static .. first_static + T_static scans - 1, dynamic in the next
      ASSERT_EQ(first_dynamic, first_static + k.t_static_scans)
          << "first static " << first_static << ", scan period " << step_us << " us";
      EXPECT_NEAR((first_dynamic - first_static) * step_us * 1e-6, p.dynablox.t_static_s, 1e-9);
      for (int k = first_static; k < first_dynamic; ++k) EXPECT_EQ(states[k - 20], kS) << k;
      // and it stays mostly dynamic while the object is there: its static measurements compete
      // with the particles' share of the cell (eq. 17, modifications.eq17_particle_share), so
      // some scans leave it unknown (measured: 9 of 14 scans dynamic, 2 static at 20 Hz), rarely
      // static
      int dyn_after = 0, static_after = 0;
      for (std::size_t k = first_dynamic - 20; k < states.size(); ++k) {
        dyn_after += states[k] == kD;
        static_after += states[k] == kS;
      }
      const double after = static_cast<double>(states.size() - (first_dynamic - 20));
      EXPECT_GE(dyn_after, 0.6 * after);
      EXPECT_LE(static_after, 0.2 * after);
      EXPECT_GT(f.particles().cellCount(c), 0u);
    } else {
      EXPECT_EQ(first_dynamic, -1);
      EXPECT_EQ(states.back(), kS);
    }
  }
}

// Implicit free space (a sector without any return) is free history only while the ego stands
// (dynablox.implicit_free_counts_below_mps): a radar that keeps one view of an empty sector and
// then sees a slow object there saw it arrive. The object's sector is empty for 1 s before it
// appears (the wall's returns lie 11-20 degrees off it), so its only history is implicit free.
TEST(DogmFilter, ImplicitFreeSpaceIsDynabloxHistoryOnlyWhileTheEgoStands) {
  struct Case {
    double below_mps, ego_speed_mps;
    bool converts;
  };
  for (const Case k : {Case{0.5, 0.0, true}, Case{0.0, 0.0, false}, Case{0.5, 1.0, false}}) {
    DogmParams p = DogmParams::defaults();
    p.dynablox.implicit_free_counts_below_mps = k.below_mps;
    DogmFilter f(p, 3);
    const SensorMount m = frontRadar();
    EgoState e = ego(0, 0, 0);
    e.vx_mps = k.ego_speed_mps;  // only this rule reads it: the pose stands in every case
    const auto wall = segment(e, m, 25.0, 5.0, 25.0, 9.0, 0.25);
    const double xo = 12.05, yo = 0.05;
    for (int i = 0; i < 20; ++i) f.update(scan(i * kStepUs, m, e, wall));
    const int c = f.geometry().cellIndex(xo, yo);
    ASSERT_EQ(f.cells().argmax(c), kF);
    const MeasurementGrid& meas = f.lastMeasurement();
    int implicit = -1;
    for (std::size_t j = 0; j < meas.size(); ++j) {
      if (meas.cell[j] == c) implicit = meas.implicit[j];
    }
    ASSERT_EQ(implicit, 1) << "the object's cell is implicit free space before it appears";
    std::size_t converted = 0;
    for (int i = 20; i < 40; ++i) {
      auto d = wall;
      append(d, segment(e, m, xo, yo - 0.3, xo, yo + 0.3, 0.1, 0.0, 0.1));
      const UpdateResult r = f.update(scan(i * kStepUs, m, e, d));
      ASSERT_EQ(invariantViolation(f), "");
      converted += r.false_static_cells;
    }
    if (k.converts) {
      EXPECT_GT(converted, 0u) << "below " << k.below_mps << ", ego " << k.ego_speed_mps;
      EXPECT_EQ(f.cells().argmax(c), kD);
    } else {
      EXPECT_EQ(converted, 0u) << "below " << k.below_mps << ", ego " << k.ego_speed_mps;
      EXPECT_EQ(f.cells().argmax(c), kS);
    }
  }
}

// UpdateResult::scan_rate_hz: each radar's mean rate since the filter started, 0 on its first scan;
// a radar silent for longer than time.max_gap_s (1 s) while others go on is measured anew.
// longestScanPeriodS: the slowest of the radars heard within max_gap_s.
TEST(DogmFilter, EachRadarsScanRateIsMeasuredAndRestartsAfterASilence) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m1 = frontRadar(1), m2 = frontRadar(2, 0.5);
  const EgoState e = ego(0, 0, 0);
  std::vector<double> r1, r2;
  EXPECT_EQ(f.longestScanPeriodS(), 0.0);
  for (int k = 0; k < 60; ++k) {  // radar 1 at 20 Hz throughout; radar 2 at 10 Hz, silent 1-2.5 s
    const std::int64_t t = k * kStepUs;
    r1.push_back(f.update(scan(t, m1, e, {})).scan_rate_hz);
    const bool r2_on = k % 2 == 0 && (t < 1000000 || t >= 2500000);
    if (r2_on) r2.push_back(f.update(scan(t + 1000, m2, e, {})).scan_rate_hz);
    if (k == 1) {
      EXPECT_NEAR(f.longestScanPeriodS(), 0.05, 1e-12) << "radar 2 not measured yet";
    } else if (k == 18) {
      EXPECT_NEAR(f.longestScanPeriodS(), 0.1, 1e-12);
    } else if (k == 40) {
      EXPECT_NEAR(f.longestScanPeriodS(), 0.05, 1e-12) << "radar 2 silent 1.1 s";
    }
  }
  EXPECT_NEAR(f.longestScanPeriodS(), 0.1, 1e-12);
  EXPECT_EQ(r1[0], 0.0);
  EXPECT_NEAR(r1[1], 20.0, 1e-9);
  EXPECT_NEAR(r1.back(), 20.0, 1e-9);
  ASSERT_EQ(r2.size(), 10u + 5u);  // 0-0.9 s and 2.5-2.9 s
  EXPECT_EQ(r2[0], 0.0);
  EXPECT_NEAR(r2[9], 10.0, 1e-9);
  EXPECT_EQ(r2[10], 0.0);  // after 1.6 s of silence
  EXPECT_NEAR(r2[11], 10.0, 1e-9);
  EXPECT_NEAR(r2.back(), 10.0, 1e-9);
}

TEST(DogmFilter, EgoRotationBy90DegreesKeepsStaticWallInItsWorldCells) {
  DogmFilter f(DogmParams::defaults(), 1);
  const auto pts = linePoints(20.0, -4.0, 20.0, 4.0, 0.2);
  {
    const SensorMount front = frontRadar(1, 0.0);
    const EgoState e = ego(0, 0, 0);
    const auto wall = segment(e, front, 20.0, -5.0, 20.0, 5.0, 0.25);
    for (int k = 0; k < 3; ++k) f.update(scan(k * kStepUs, front, e, wall));
  }
  ASSERT_GE(fractionWithState(f, pts, kS), 0.95);
  // The vehicle turns left by 90 deg; its right-looking radar now sees the same wall. The wall
  // is at vehicle (y_w, -20): a filter ignoring the yaw would put it at world (y_w, -20).
  const SensorMount right = frontRadar(2, -kPi / 2);
  const EgoState e = ego(0, 0, kPi / 2);
  const auto wall = segment(e, right, 20.0, -5.0, 20.0, 5.0, 0.25);
  ASSERT_NEAR(wall.front().y_m, -20.0, 1e-9);
  for (int k = 3; k < 6; ++k) {
    ASSERT_EQ(f.update(scan(k * kStepUs, right, e, wall)).status, UpdateStatus::kOk);
  }
  EXPECT_GE(fractionWithState(f, pts, kS), 0.95);
  EXPECT_EQ(fractionWithState(f, linePoints(-4.0, -20.0, 4.0, -20.0, 0.2), kS), 0.0);
  EXPECT_EQ(fractionWithState(f, linePoints(-4.0, 20.0, 4.0, 20.0, 0.2), kS), 0.0);
  const int c = f.geometry().cellIndex(20.05, 0.05);
  EXPECT_GT(f.cells().p_static[c], 0.95f);
}

TEST(DogmFilter, EgoTranslationByFractionalCellsKeepsTheRemainder) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const double res = 0.2;
  const auto pts = linePoints(20.0, -4.0, 20.0, 4.0, 0.2);
  auto run = [&](double ex, int k) {
    const EgoState e = ego(ex, 0, 0);
    return f.update(scan(k * kStepUs, m, e, segment(e, m, 20.0, -5.0, 20.0, 5.0, 0.25)));
  };
  for (int k = 0; k < 3; ++k) run(0.0, k);
  const double x0 = f.geometry().origin_x_m;
  EXPECT_DOUBLE_EQ(x0, -50.0);
  const int wall_cell_before = f.geometry().cellIndex(20.05, 0.05);
  const float ps_before = f.cells().p_static[wall_cell_before];
  run(1.3 * res, 3);  // 1.3 cells: the grid moves by one whole cell
  EXPECT_NEAR(f.geometry().origin_x_m, x0 + 1 * res, 1e-9);
  EXPECT_EQ(f.geometry().cellIndex(20.05, 0.05), wall_cell_before - 1);
  EXPECT_GE(fractionWithState(f, pts, kS), 0.95);
  EXPECT_GE(f.cells().p_static[wall_cell_before - 1], ps_before * 0.99f);
  run(2.6 * res, 4);  // another 1.3 cells: 2.6 in total -> 3 cells, not 1 + 1
  EXPECT_NEAR(f.geometry().origin_x_m, x0 + 3 * res, 1e-9);
  EXPECT_GE(fractionWithState(f, pts, kS), 0.95);
  // The ego stays within half a cell of the grid centre.
  const double centre = f.geometry().origin_x_m + 0.5 * f.geometry().width * res;
  EXPECT_LE(std::fabs(centre - 2.6 * res), 0.5 * res + 1e-9);
}

TEST(DogmFilter, RecentreHysteresisShiftsOnlyBeyondItsThresholdAndThenExactly) {
  DogmParams p = DogmParams::defaults();
  p.grid.recentre_cells = 5;
  DogmFilter f(p, 1);
  const SensorMount m = frontRadar();
  const double res = 0.2;
  auto run = [&](double ex, int k) {
    const EgoState e = ego(ex, 0, 0);
    return f.update(scan(k * kStepUs, m, e, segment(e, m, 20.0, -5.0, 20.0, 5.0, 0.25)));
  };
  run(0.0, 0);
  run(4.3 * res, 1);  // 4 cells off-centre: below the threshold, no shift
  EXPECT_DOUBLE_EQ(f.geometry().origin_x_m, -50.0);
  run(6.2 * res, 2);  // 6 cells: recentre exactly (6 cells, the 0.2 cell remainder kept)
  EXPECT_NEAR(f.geometry().origin_x_m, -50.0 + 6 * res, 1e-9);
  EXPECT_EQ(argmaxAt(f, 20.05, 0.05), kS);
}

TEST(DogmFilter, NonFiniteDetectionsAreRejectedAndCountedTheRestUsed) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  auto d = segment(e, m, 20.0, -1.0, 20.0, 1.0, 0.5);  // 5 detections
  ASSERT_EQ(d.size(), 5u);
  Detection bad = d[0];
  bad.x_m = std::nan("");
  d.push_back(bad);
  bad = d[1];
  bad.range_rate_compensated_mps = std::numeric_limits<double>::infinity();
  d.push_back(bad);
  bad = d[2];
  bad.rcs_dbsm = -std::numeric_limits<double>::infinity();
  d.push_back(bad);
  const UpdateResult r = f.update(scan(0, m, e, d));
  EXPECT_EQ(r.status, UpdateStatus::kOk);
  EXPECT_EQ(r.detections_rejected, 3u);
  EXPECT_EQ(r.detections_used, 5u);
  EXPECT_EQ(invariantViolation(f), "");
  EXPECT_EQ(argmaxAt(f, 10.0, 0.0), kF);
  // Only non-finite detections: a valid empty update.
  std::vector<Detection> only_bad(3, bad);
  const UpdateResult r2 = f.update(scan(kStepUs, m, e, only_bad));
  EXPECT_EQ(r2.status, UpdateStatus::kEmptyScan);
  EXPECT_EQ(r2.detections_rejected, 3u);
  EXPECT_EQ(invariantViolation(f), "");
}

TEST(DogmFilter, TimestampGoingBackIsSkippedAndChangesNothing) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  const auto wall = segment(e, m, 20.0, -5.0, 20.0, 5.0, 0.25);
  f.update(scan(100000, m, e, wall));
  GridSnapshot before, after;
  f.snapshot(before);
  const UpdateResult r = f.update(scan(50000, m, e, {}));
  EXPECT_EQ(r.status, UpdateStatus::kSkippedTimeBackwards);
  EXPECT_NE(r.message.find("before"), std::string::npos);
  f.snapshot(after);
  EXPECT_EQ(f.lastTimestampUs(), 100000);
  EXPECT_EQ(before.p_static, after.p_static);
  EXPECT_EQ(before.p_free, after.p_free);
  // The next scan in order is used again.
  EXPECT_EQ(f.update(scan(150000, m, e, wall)).status, UpdateStatus::kOk);
  EXPECT_DOUBLE_EQ(f.update(scan(200000, m, e, wall)).dt_s, 0.05);
}

TEST(DogmFilter, TenSecondGapResetsTheFilterWithAClearMessage) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  for (int k = 0; k < 3; ++k) f.update(scan(k * kStepUs, m, e, segment(e, m, 20, -5, 20, 5, .25)));
  const int c = f.geometry().cellIndex(20.05, 0.05);
  ASSERT_EQ(f.cells().argmax(c), kS);
  // 10 s later, a radar looking backwards: the old wall must be gone (unknown), not remembered.
  const SensorMount back = frontRadar(2, kPi);
  const UpdateResult r = f.update(scan(2 * kStepUs + 10000000, back, e, {}));
  EXPECT_EQ(r.status, UpdateStatus::kResetTimeJump);
  EXPECT_NE(r.message.find("reset"), std::string::npos);
  EXPECT_NE(r.message.find("10 s"), std::string::npos);
  EXPECT_EQ(f.cells().argmax(c), kU);
  EXPECT_FLOAT_EQ(f.cells().p_unknown[c], 1.0f);
  EXPECT_EQ(argmaxAt(f, -10.0, 0.0), kF);  // the new scan was used after the reset
  EXPECT_EQ(invariantViolation(f), "");
}

TEST(DogmFilter, EmptyScanIsAValidUpdateFreeSpaceAndPredictionStillRun) {
  DogmParams p = DogmParams::defaults();
  DogmFilter f(p, 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  for (int k = 0; k < 3; ++k) f.update(scan(k * kStepUs, m, e, segment(e, m, 20, -5, 20, 5, .25)));
  const int wall = f.geometry().cellIndex(20.05, 0.05);
  const double ps = f.cells().p_static[wall], pu = f.cells().p_unknown[wall],
               pf = f.cells().p_free[wall], pd = f.cells().p_dynamic[wall];
  // An empty scan 50 ms later from a backward radar: the front is only predicted (eq. 17).
  const SensorMount back = frontRadar(2, kPi);
  const UpdateResult r = f.update(scan(3 * kStepUs, back, e, {}));
  EXPECT_EQ(r.status, UpdateStatus::kEmptyScan);
  EXPECT_DOUBLE_EQ(r.dt_s, 0.05);
  // eq. 17 over half a reference step: each decay as a power of dt / dt_ref
  const double ks = std::pow(1.0 - p.prediction.static_to_unknown, 0.05 / 0.1);
  const double kf = std::pow(1.0 - p.prediction.free_to_unknown, 0.05 / 0.1);
  const double kd = std::pow(1.0 - p.prediction.dynamic_to_unknown, 0.05 / 0.1);
  EXPECT_NEAR(f.cells().p_static[wall], ps * ks, 1e-6);
  EXPECT_NEAR(f.cells().p_unknown[wall], pu + ps * (1 - ks) + pf * (1 - kf) + pd * (1 - kd), 1e-6);
  // Behind the ego, never seen before: free with P_free = 1 (no detection), floored states.
  const int c = f.geometry().cellIndex(-10.05, 0.05);
  const double mp = p.time.min_state_probability;
  EXPECT_NEAR(f.cells().p_free[c], 1.0 / (1.0 + 3 * mp), 1e-6);
  EXPECT_NEAR(f.cells().p_unknown[c], mp / (1.0 + 3 * mp), 1e-6);
  EXPECT_EQ(argmaxAt(f, -35.0, 0.0), kU);  // beyond the implicit free range (30 m)
  EXPECT_EQ(invariantViolation(f), "");
}

TEST(DogmFilter, HugeScanIsDecimatedDeterministicallyWithBoundedWork) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar();
  const EgoState e = ego(0, 0, 0);
  std::vector<Detection> d;
  d.reserve(200000);
  Rng rng(5);
  for (int i = 0; i < 200000; ++i) {
    const double r = rng.uniform(5.0, 45.0), a = rng.uniform(-1.2, 1.2);
    d.push_back(detect(e, m, r * std::cos(a), r * std::sin(a), 0.0, rng.uniform(-3, 3)));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const UpdateResult r = f.update(scan(0, m, e, d));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.detections_used, DogmParams::defaults().time.max_detections);
  EXPECT_EQ(r.detections_decimated, 200000u - r.detections_used);
  // Bounded work, asserted as work (speed belongs to dogm_bench): every cell at most once.
  EXPECT_LE(r.measured_cells, static_cast<std::size_t>(f.geometry().numCells()));
  EXPECT_EQ(invariantViolation(f), "");
  std::cout << "200k-detection scan: " << s * 1e3 << " ms, " << r.measured_cells
            << " measured cells, " << r.num_particles << " particles\n";
}

TEST(DogmFilter, InvalidSensorOrEgoIsSkippedNotACrash) {
  DogmFilter f(DogmParams::defaults(), 1);
  SensorMount m = frontRadar();
  m.fov_half_rad = 0.0;
  const UpdateResult r = f.update(scan(0, m, ego(0, 0, 0), {}));
  EXPECT_EQ(r.status, UpdateStatus::kSkippedInvalid);
  EXPECT_NE(r.message.find("fov_half_rad"), std::string::npos);
  const UpdateResult r2 = f.update(scan(0, frontRadar(), ego(std::nan(""), 0, 0), {}));
  EXPECT_EQ(r2.status, UpdateStatus::kSkippedInvalid);
  EXPECT_FALSE(f.initialized());
}

// Three radars at their own rates, the ego driving and turning, a car and a wall: invariants hold
// after every single update, and the same seed gives the same state bit for bit.
void runMultiSensor(DogmFilter& f, bool check) {
  SensorMount front = frontRadar(1, 0.0), left = frontRadar(2, 1.0), right = frontRadar(3, -1.0);
  front.x_m = 3.5;
  left.x_m = right.x_m = 3.0;
  left.y_m = 0.8;
  right.y_m = -0.8;
  struct Src {
    SensorMount m;
    std::int64_t period_us, next_us;
  } src[3] = {{front, 50000, 0}, {left, 74000, 10000}, {right, 66000, 20000}};
  for (int n = 0; n < 90; ++n) {
    int s = 0;
    for (int k = 1; k < 3; ++k) {
      if (src[k].next_us < src[s].next_us) s = k;
    }
    const std::int64_t t = src[s].next_us;
    src[s].next_us += src[s].period_us;
    const double ts = t * 1e-6;
    const EgoState e = ego(5.0 * ts, 0.5 * ts * ts, 0.3 * ts);
    const SensorMount& m = src[s].m;
    auto d = segment(e, m, 40.0, -20.0, 40.0, 20.0, 0.3);
    append(d, segment(e, m, -10.0, 15.0, 60.0, 15.0, 0.3));
    const double cy = -8.0 + 6.0 * ts;
    append(d, segment(e, m, 20.0, cy - 2.0, 20.0, cy + 2.0, 0.25, 0.0, 6.0));
    const UpdateResult r = f.update(scan(t, m, e, d));
    EXPECT_EQ(r.status, UpdateStatus::kOk) << r.message;
    if (check) {
      ASSERT_EQ(invariantViolation(f), "") << "after update " << n;
    }
  }
}

TEST(DogmFilter, InvariantsHoldAfterEveryUpdateWithSensorsAtDifferentRates) {
  DogmFilter f(DogmParams::defaults(), 11);
  runMultiSensor(f, true);
  EXPECT_GT(f.numParticles(), 0u);
  // The car's side (world x = 20, centred at y = -8 + 6 t) is dynamic.
  const double cy = -8.0 + 6.0 * f.lastTimestampUs() * 1e-6;
  int dyn = 0, n = 0;
  for (double y = cy - 1.8; y <= cy + 1.8; y += 0.2, ++n) dyn += argmaxAt(f, 20.05, y) == kD;
  EXPECT_GE(dyn, n / 2) << "car centre y " << cy;
}

TEST(DogmFilter, SameSeedGivesIdenticalResultDifferentSeedDifferentParticles) {
  DogmFilter a(DogmParams::defaults(), 99), b(DogmParams::defaults(), 99),
      c(DogmParams::defaults(), 100);
  runMultiSensor(a, false);
  runMultiSensor(b, false);
  runMultiSensor(c, false);
  GridSnapshot sa, sb;
  a.snapshot(sa);
  b.snapshot(sb);
  EXPECT_EQ(sa.p_dynamic, sb.p_dynamic);
  EXPECT_EQ(sa.p_static, sb.p_static);
  EXPECT_EQ(sa.mean_vx, sb.mean_vx);
  EXPECT_EQ(a.particles().x_m, b.particles().x_m);
  EXPECT_EQ(a.particles().weight, b.particles().weight);
  EXPECT_NE(a.particles().x_m, c.particles().x_m);
  // reset() returns to the constructed state: the same run again gives the same result.
  a.reset();
  runMultiSensor(a, false);
  EXPECT_EQ(a.particles().vx_mps, b.particles().vx_mps);
}

TEST(DogmFilter, TwoThreadsGiveTheResultOfOneBitForBit) {
  // compute.threads 2 runs the prediction beside the ISM. The shipped config (the hold, the
  // Dynablox neighbour rule and the fitted births on), the ego driving and turning (grid shifts),
  // three radars: cells, history and particles equal to one thread's, bit for bit.
  DogmParams p = DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml");
  p.compute.threads = 1;
  DogmFilter one(p, 21);
  p.compute.threads = 2;
  DogmFilter two(p, 21);
  runMultiSensor(one, false);
  runMultiSensor(two, false);
  ASSERT_GT(two.numParticles(), 100u);
  const CellGrid &a = one.cells(), &b = two.cells();
  EXPECT_EQ(a.p_unknown, b.p_unknown);
  EXPECT_EQ(a.p_free, b.p_free);
  EXPECT_EQ(a.p_static, b.p_static);
  EXPECT_EQ(a.p_dynamic, b.p_dynamic);
  EXPECT_EQ(a.free_run, b.free_run);
  EXPECT_EQ(a.static_run, b.static_run);
  EXPECT_EQ(a.free_before, b.free_before);
  EXPECT_EQ(a.history_erased, b.history_erased);
  EXPECT_EQ(a.last_occupied_us, b.last_occupied_us);
  EXPECT_EQ(one.particles().x_m, two.particles().x_m);
  EXPECT_EQ(one.particles().vy_mps, two.particles().vy_mps);
  EXPECT_EQ(one.particles().weight, two.particles().weight);
  // and a different seed does differ (the comparison above can fail)
  DogmFilter other(p, 22);
  runMultiSensor(other, false);
  EXPECT_NE(one.particles().x_m, other.particles().x_m);
}

TEST(DogmFilter, SnapshotCarriesGeometryStateAndVelocityStatistics) {
  DogmFilter f(DogmParams::defaults(), 1);
  const SensorMount m = frontRadar(4);
  const EgoState e = ego(3.0, -2.0, 0.0);
  for (int k = 0; k < 4; ++k) {
    const double x = 15.0 + 5.0 * k * kStepUs * 1e-6;
    f.update(scan(k * kStepUs, m, e, segment(e, m, x, -1.0, x, 1.0, 0.2, 5.0, 0.0)));
  }
  GridSnapshot s;
  f.snapshot(s);
  EXPECT_EQ(s.width, 500);
  EXPECT_EQ(s.height, 500);
  EXPECT_DOUBLE_EQ(s.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(s.origin_x_m, 3.0 - 50.0);
  EXPECT_DOUBLE_EQ(s.origin_y_m, -2.0 - 50.0);
  EXPECT_EQ(s.timestamp_us, 3 * kStepUs);
  EXPECT_EQ(s.sensor_id, 4);
  EXPECT_EQ(s.p_dynamic.size(), 250000u);
  EXPECT_EQ(s.num_particles, f.numParticles());
  ASSERT_FALSE(s.vel_cells.empty());
  double mvx = 0.0;
  for (float v : s.mean_vx) mvx += v;
  EXPECT_NEAR(mvx / s.mean_vx.size(), 5.0, 1.5);
  EXPECT_EQ(s.var_vx.size(), s.vel_cells.size());
  for (float v : s.var_vy) EXPECT_GE(v, 0.0f);
}

TEST(DogmFilter, GarbageInputNeverCrashesAndKeepsTheInvariants) {
  for (const Mode mode : {Mode::kRadarCentric, Mode::kHsbofRs}) {
    DogmParams p = DogmParams::defaults();
    p.applyMode(mode);
    DogmFilter f(p, 17);
    Rng rng(23);
    std::int64_t t = 0;
    int used = 0;
    for (int k = 0; k < 150; ++k) {
      // mostly forward, sometimes backwards or far ahead
      const double u = rng.uniform();
      t += u < 0.1 ? -30000
                   : (u < 0.13 ? 3000000 : static_cast<std::int64_t>(rng.uniform(0, 80000)));
      SensorMount m = frontRadar(k % 4, rng.uniform(-4.0, 4.0));
      m.fov_half_rad = rng.uniform(0.05, 3.14159);
      m.max_range_m = rng.uniform() < 0.1 ? 1e9 : rng.uniform(5.0, 150.0);
      m.x_m = rng.uniform() < 0.05 ? 1e7 : rng.uniform(-2, 4);
      EgoState e = ego(rng.uniform(-5, 5) + (rng.uniform() < 0.05 ? 1e8 : 0.0), rng.uniform(-5, 5),
                       rng.uniform(-10, 10));
      std::vector<Detection> d;
      const int nd = static_cast<int>(rng.uniform(0, 300));
      for (int i = 0; i < nd; ++i) {
        Detection x;
        const double w = rng.uniform();
        const double big = w < 0.05 ? 1e12 : (w < 0.1 ? 0.0 : 1.0);
        x.x_m = rng.uniform(-60, 60) * big;
        x.y_m = rng.uniform(-60, 60) * big;
        x.range_rate_compensated_mps = rng.uniform(-80, 80);
        x.rcs_dbsm = rng.uniform(-40, 40);
        if (w > 0.97) x.y_m = std::nan("");
        d.push_back(x);
      }
      const UpdateResult r = f.update(scan(t, m, e, d));
      used += r.status == UpdateStatus::kOk || r.status == UpdateStatus::kEmptyScan ||
              r.status == UpdateStatus::kResetTimeJump;
      if (r.status == UpdateStatus::kSkippedTimeBackwards) t = f.lastTimestampUs();
    }
    EXPECT_GT(used, 100);
    EXPECT_EQ(invariantViolation(f), "") << modeName(mode);
  }
}
}  // namespace
}  // namespace rdogm::dogm
