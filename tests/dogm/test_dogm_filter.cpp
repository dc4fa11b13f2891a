// Behaviour of the whole filter on synthetic radar input: wall, moving and crossing targets,
// Radar-Dynablox, ego motion, the two modes, bad input and the invariants after every update.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "rdogm/dogm/dogm_filter.hpp"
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
// motion at 8.3 m/s: range rate exactly 0.
ArcOutcome runArc(Mode mode) {
  DogmParams p = DogmParams::defaults();
  p.applyMode(mode);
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

TEST(DogmFilter, TangentialTargetWithZeroRangeRateStaysDynamicOnlyInRadarCentric) {
  const ArcOutcome rc = runArc(Mode::kRadarCentric);
  const ArcOutcome hs = runArc(Mode::kHsbofRs);
  std::cout << "arc radar_centric dyn " << rc.dyn << " static " << rc.stat << "; hsbof_rs dyn "
            << hs.dyn << " static " << hs.stat << "\n";
  EXPECT_GE(rc.dyn, 0.7);
  EXPECT_LE(rc.stat, 0.1);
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

TEST(DogmFilter, CrossingTargetStaysDynamicThroughZeroRangeRateInRadarCentric) {
  const CrossingOutcome rc = runCrossing(Mode::kRadarCentric, true);
  const CrossingOutcome hs = runCrossing(Mode::kHsbofRs);
  std::cout << "radar_centric dyn " << rc.dyn_fraction_at_crossing << " static "
            << rc.static_fraction_at_crossing << "\nhsbof_rs dyn " << hs.dyn_fraction_at_crossing
            << " static " << hs.static_fraction_at_crossing << "\n";
  EXPECT_GE(rc.dyn_fraction_at_crossing, 0.9);
  EXPECT_LE(rc.static_fraction_at_crossing, 0.05);
  // The baseline keeps far less of the car dynamic where the range rate vanishes.
  EXPECT_GT(rc.dyn_fraction_at_crossing - hs.dyn_fraction_at_crossing, 0.4);
}

}  // namespace
}  // namespace rdogm::dogm
