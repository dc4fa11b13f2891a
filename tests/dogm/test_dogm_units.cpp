// Each step of the DOGM against values worked by hand (eqs. 5-17), and the config reader.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <random>

#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/cell_state_model.hpp"
#include "rdogm/dogm/detections.hpp"
#include "rdogm/dogm/ism.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm/dogm/particle_set.hpp"
#include "rdogm/dogm/prediction.hpp"
#include "rdogm/dogm/probability.hpp"
#include "rdogm/dogm/state_correction.hpp"
#include "synthetic_radar.hpp"
// internal (components/dogm/src): the vectorised state arithmetic against the scalar kernels
#include "cell_kernels.hpp"
#include "state_block.hpp"

namespace rdogm::dogm {
namespace {

using testing::detect;
using testing::ego;
using testing::frontRadar;

constexpr double kTol = 1e-6;

// ---------------------------------------------------------------- eqs. 5-12

TEST(CellStateModel, DistancePdfEq6AndFreeProbabilityEq7MatchHandValues) {
  CellStateModel m(DogmParams::defaults().state);            // sigma_d = 1.0
  EXPECT_NEAR(m.fd(0.0), 1.0 / std::sqrt(2.0 * kPi), kTol);  // 0.398942
  EXPECT_NEAR(m.fd(1.0), 0.241971, kTol);
  EXPECT_NEAR(m.fd(2.0), 0.053991, kTol);
  EXPECT_NEAR(m.pFree(1.0), 1.0 - 0.241971, kTol);
  EXPECT_NEAR(m.pFree(0.0), 0.601058, kTol);
  EXPECT_DOUBLE_EQ(m.fd(std::numeric_limits<double>::infinity()), 0.0);
}

TEST(CellStateModel, RangeRateMovingProbabilityIsSmoothAroundThreshold) {
  CellStateModel m(DogmParams::defaults().state);  // threshold 0.5 m/s
  EXPECT_NEAR(m.pMoving(0.5, 0.1), 0.5, kTol);
  EXPECT_NEAR(m.pMoving(-0.6, 0.1), 0.841345, kTol);  // Phi(1), sign does not matter
  EXPECT_NEAR(m.pMoving(0.4, 0.1), 0.158655, kTol);
  EXPECT_GT(m.pMoving(5.0, 0.1), 0.999999);
  EXPECT_LT(m.pMoving(0.0, 0.1), 1e-6);
  // The noise floor (0.1 m/s) widens a too-optimistic sensor sigma.
  EXPECT_NEAR(m.pMoving(0.6, 0.01), 0.841345, kTol);
}

TEST(CellStateModel, OccupiedSplitEqs8And9BlendMeasurementAndPrior) {
  // f_d = 0.4, P(v_r != 0) = 0.8, prior(static) = 0.3, prior(dyn) = 0.2
  const auto sd = CellStateModel::occupiedSplit(0.4, 0.8, 0.3, 0.2);
  EXPECT_NEAR(sd[1], 0.4 * 0.8 + 0.6 * 0.2, kTol);  // 0.44
  EXPECT_NEAR(sd[0], 0.4 * 0.2 + 0.6 * 0.3, kTol);  // 0.26
}

TEST(CellStateModel, RcsMinMaxNormalisationEq11) {
  const float rcs[3] = {-10.f, 0.f, 10.f};
  float out[3];
  CellStateModel::normaliseRcs(rcs, 3, out);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  EXPECT_FLOAT_EQ(out[1], 0.5f);
  EXPECT_FLOAT_EQ(out[2], 1.0f);
}

TEST(CellStateModel, AllEqualRcsGivesWeightOneWithoutDividingByZero) {
  const float rcs[4] = {5.f, 5.f, 5.f, 5.f};
  float out[4] = {0, 0, 0, 0};
  CellStateModel::normaliseRcs(rcs, 4, out);
  for (float v : out) EXPECT_FLOAT_EQ(v, 1.0f);
  const float one[1] = {-3.f};
  float o1[1] = {0.f};
  CellStateModel::normaliseRcs(one, 1, o1);
  EXPECT_FLOAT_EQ(o1[0], 1.0f);
}

TEST(CellStateModel, RcsBlendEq12AndItsMassForm) {
  const State4 p = {0.1, 0.2, 0.3, 0.4};
  const State4 q = CellStateModel::blendRcs(p, 0.5);
  EXPECT_NEAR(q[0], 0.30, kTol);
  EXPECT_NEAR(q[1], 0.35, kTol);
  EXPECT_NEAR(q[2], 0.40, kTol);
  EXPECT_NEAR(q[3], 0.45, kTol);
  const State4 m = CellStateModel::toMass(q);  // evidence scaled by rcs' = 0.5
  EXPECT_NEAR(m[kF], 0.10, kTol);
  EXPECT_NEAR(m[kS], 0.15, kTol);
  EXPECT_NEAR(m[kD], 0.20, kTol);
  EXPECT_NEAR(m[kU], 0.55, kTol);
  // rcs' = 1: unchanged; rcs' = 0: the 0.5 vector, i.e. no information at all.
  const State4 m1 = CellStateModel::toMass(CellStateModel::blendRcs(p, 1.0));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m1[k], p[k], kTol);
  const State4 m0 = CellStateModel::toMass(CellStateModel::blendRcs(p, 0.0));
  EXPECT_NEAR(m0[kU], 1.0, kTol);
  EXPECT_NEAR(m0[kS] + m0[kD] + m0[kF], 0.0, kTol);
}

TEST(CellStateModel, CellVectorsPerClassFollowEqs7To9) {
  CellStateModel m(DogmParams::defaults().state);
  const State4 prior = {0.5, 0.2, 0.2, 0.1};
  const State4 fr = m.cellVector(MeasClass::kFree, 1.0, 0.0, prior);
  EXPECT_NEAR(fr[kF], 0.758029, kTol);
  EXPECT_NEAR(fr[kU], 0.241971, kTol);
  EXPECT_EQ(fr[kS], 0.0);
  EXPECT_EQ(fr[kD], 0.0);
  // Empty-scan / far free cell: d = inf -> P_free = 1.
  const State4 far =
      m.cellVector(MeasClass::kFree, std::numeric_limits<double>::infinity(), 0.0, prior);
  EXPECT_NEAR(far[kF], 1.0, kTol);
  // Occupied at d = 0 by a 5 m/s target: f_d = 0.398942, P(v_r!=0) = 1.
  const double f0 = 0.398942280;
  const State4 oc = m.cellVector(MeasClass::kOccupied, 0.0, 1.0, prior);
  EXPECT_NEAR(oc[kD], f0 + (1 - f0) * 0.1, 1e-6);
  EXPECT_NEAR(oc[kS], (1 - f0) * 0.2, 1e-6);
  EXPECT_NEAR(oc[kU], 1.0 - oc[kD] - oc[kS], 1e-9);
  EXPECT_EQ(oc[kF], 0.0);
  // Unknown cell 1 m from a static detection: P_unk = 1 - f_d(1).
  const State4 un = m.cellVector(MeasClass::kUnknown, 1.0, 0.0, prior);
  EXPECT_NEAR(un[kU], 0.758029, kTol);
  EXPECT_NEAR(un[kS], 0.241971, kTol);
  EXPECT_NEAR(un[kD], 0.0, kTol);
}

TEST(BayesianUpdate, CombinationMatchesHandValuesWithConflictToUnknown) {
  const State4 prior = {0.5, 0.2, 0.2, 0.1};
  const State4 meas = {0.6, 0.4, 0.0, 0.0};
  const State4 o = combine(prior, meas, 0.0);
  // F = .2*.4 + .2*.6 + .5*.4 = .40, S = .2*.6 = .12, D = .1*.6 = .06, U = .5*.6 = .30,
  // conflict = 1 - .88 = .12 (static/dynamic prior vs free measurement) -> unknown
  EXPECT_NEAR(o[kF], 0.40, kTol);
  EXPECT_NEAR(o[kS], 0.12, kTol);
  EXPECT_NEAR(o[kD], 0.06, kTol);
  EXPECT_NEAR(o[kU], 0.42, kTol);
  // The no-information measurement leaves the cell unchanged.
  const State4 same = combine(prior, {1.0, 0.0, 0.0, 0.0}, 0.0);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(same[k], prior[k], kTol);
  // An unknown cell takes the measurement.
  const State4 fresh = combine({1.0, 0.0, 0.0, 0.0}, {0.3, 0.1, 0.6, 0.0}, 0.0);
  EXPECT_NEAR(fresh[kS], 0.6, kTol);
  // Agreeing evidence accumulates: 0.5 static twice gives 0.75.
  const State4 twice = combine({0.5, 0.0, 0.5, 0.0}, {0.5, 0.0, 0.5, 0.0}, 0.0);
  EXPECT_NEAR(twice[kS], 0.75, kTol);
  // Total conflict is ignorance; the floor keeps every state reachable.
  const State4 c = combine({0.0, 1.0, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}, 1e-3);
  EXPECT_GT(c[kU], 0.99);
  for (int k = 0; k < 4; ++k) EXPECT_GE(c[k], 1e-3 * 0.99);
  EXPECT_NEAR(c[0] + c[1] + c[2] + c[3], 1.0, 1e-12);
}

TEST(BayesianUpdate, ConflictShareZeroIsDempstersRuleAndHalfIsBetween) {
  const State4 prior = {0.5, 0.2, 0.2, 0.1};
  const State4 meas = {0.6, 0.4, 0.0, 0.0};
  // Same products as above (kept .88, conflict .12); Dempster divides them by .88.
  const State4 d = combine(prior, meas, 0.0, 0.0);
  EXPECT_NEAR(d[kF], 0.40 / 0.88, kTol);
  EXPECT_NEAR(d[kS], 0.12 / 0.88, kTol);
  EXPECT_NEAR(d[kD], 0.06 / 0.88, kTol);
  EXPECT_NEAR(d[kU], 0.30 / 0.88, kTol);
  // Half: .06 to unknown, .06 spread over the kept masses (factor 1 + .06/.88).
  const State4 h = combine(prior, meas, 0.0, 0.5);
  const double g = 1.0 + 0.06 / 0.88;
  EXPECT_NEAR(h[kF], 0.40 * g, kTol);
  EXPECT_NEAR(h[kU], 0.30 * g + 0.06, kTol);
  EXPECT_NEAR(h[0] + h[1] + h[2] + h[3], 1.0, 1e-12);
  // Total conflict stays ignorance under Dempster too (nothing to renormalise onto).
  const State4 c = combine({0.0, 1.0, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}, 1e-3, 0.0);
  EXPECT_GT(c[kU], 0.99);
  EXPECT_NEAR(c[0] + c[1] + c[2] + c[3], 1.0, 1e-12);
}

TEST(BayesianUpdate, FreeToDynamicGivesAMoverEnteringFreeSpaceItsConflict) {
  // A cell seen free (0.8) gets a moving detection's dynamic evidence (0.2). Yager: the conflict
  // .8 * .2 = .16 is ignorance, D = .2 * .2 = .04. With the whole share to dynamic: D = .04 + .16.
  const State4 prior = {0.2, 0.8, 0.0, 0.0};
  const State4 meas = {0.8, 0.0, 0.0, 0.2};
  const State4 y = combine(prior, meas, 0.0, 1.0, 0.0);
  EXPECT_NEAR(y[kD], 0.04, kTol);
  EXPECT_NEAR(y[kF], 0.64, kTol);
  EXPECT_NEAR(y[kU], 0.32, kTol);
  const State4 t = combine(prior, meas, 0.0, 1.0, 1.0);
  EXPECT_NEAR(t[kD], 0.20, kTol);
  EXPECT_NEAR(t[kF], 0.64, kTol);
  EXPECT_NEAR(t[kU], 0.16, kTol);
  const State4 h = combine(prior, meas, 0.0, 1.0, 0.5);
  EXPECT_NEAR(h[kD], 0.12, kTol);
  EXPECT_NEAR(h[kU], 0.24, kTol);
  // Only that pair: a static measurement in a free cell and free space over a dynamic cell
  // still conflict into unknown.
  const State4 s = combine(prior, {0.8, 0.0, 0.2, 0.0}, 0.0, 1.0, 1.0);
  EXPECT_NEAR(s[kS], 0.04, kTol);
  EXPECT_NEAR(s[kU], 0.32, kTol);
  const State4 f = combine({0.2, 0.0, 0.0, 0.8}, {0.8, 0.2, 0.0, 0.0}, 0.0, 1.0, 1.0);
  EXPECT_NEAR(f[kD], 0.64, kTol);
  EXPECT_NEAR(f[kU], 0.32, kTol);
}

// ---------------------------------------------------------------- eq. 14 and Dynablox

TEST(StateCorrection, Eq14ShiftsStaticToDynamicForAMovingCell) {
  double s = 0.6, d = 0.2;
  StateCorrection::correct(0.5, 0.5, 0.8, 0.2, s, d);
  EXPECT_NEAR(s, 0.4 * 0.0 + (1 - 0.5 * 0.8) * 0.6 + 0.5 * 0.2 * 0.2, kTol);  // 0.38
  EXPECT_NEAR(d, 0.5 * 0.8 * 0.6 + (1 - 0.5 * 0.2) * 0.2, kTol);              // 0.42
  EXPECT_NEAR(s + d, 0.8, kTol);  // columns sum to 1: mass preserved
  // A cell at rest moves dynamic evidence to static.
  s = 0.0;
  d = 0.6;
  StateCorrection::correct(0.5, 0.5, 0.0, 1.0, s, d);
  EXPECT_NEAR(s, 0.3, kTol);
  EXPECT_NEAR(d, 0.3, kTol);
}

TEST(StateCorrection, CellWithoutParticlesIsLeftUnchanged) {
  StateCorrection corr(DogmParams::defaults().correction);
  ParticleSet ps;
  ps.resetIndex(4);
  ps.push(0.1, 0.1, 8.0f, 0.0f, 0.5f, 0, 1);
  ps.sortByCell();
  MeasurementGrid mg;
  mg.push(0, MeasClass::kOccupied, 0, 0.0f);
  mg.push(1, MeasClass::kOccupied, 0, 0.0f);
  for (std::size_t k = 0; k < 2; ++k) {
    mg.m_u[k] = 0.4f;
    mg.m_s[k] = 0.6f;
    mg.m_d[k] = 0.0f;
  }
  EXPECT_EQ(corr.apply(mg, ps), 1u);
  EXPECT_FLOAT_EQ(mg.m_s[0], 0.6f);   // no particles: no velocity information
  EXPECT_NEAR(mg.m_s[1], 0.3, 1e-6);  // 8 m/s: P(v!=0) = 1 -> half goes to dynamic (s_l = 0.5)
  EXPECT_NEAR(mg.m_d[1], 0.3, 1e-6);
}

// correction.range_rate_gate_mps: a cell whose detection (range rate 0, straight ahead at 10 m)
// holds particles moving radially at 8 m/s is not corrected with a 0.5 m/s gate (those particles
// do not explain its range rate); one whose particles move tangentially at 8 m/s is (a tangential
// mover: range rate 0, yet moving); without the gate both are.
TEST(StateCorrection, RangeRateGateKeepsParticlesThatDoNotExplainTheCellsRangeRateOut) {
  ParticleSet ps;
  ps.resetIndex(4);
  ps.push(10.0, 0.0, 8.0f, 0.0f, 0.5f, 0, 1);  // radial
  ps.push(10.0, 0.2, 0.0f, 8.0f, 0.5f, 0, 2);  // tangential
  ps.sortByCell();
  DetectionSet dets;
  dets.push(10.0, 0.0, 10.0f, 0.0f, 0.0f, 0.0f);
  auto run = [&](double gate, float out_s[2]) {
    MeasurementGrid mg;
    for (int c = 1; c <= 2; ++c) {
      mg.push(c, MeasClass::kOccupied, 0, 0.0f);
      mg.m_u[c - 1] = 0.4f;
      mg.m_s[c - 1] = 0.6f;
      mg.m_d[c - 1] = 0.0f;
    }
    CorrectionParams p = DogmParams::defaults().correction;
    ASSERT_DOUBLE_EQ(p.range_rate_gate_mps, 0.5);  // shipped (docs/algorithm.md 8)
    p.range_rate_gate_mps = gate;
    for (std::size_t k = 0; k < 2; ++k) kernel::correctCell(p, mg, k, ps, &dets, 0.0, 0.0);
    out_s[0] = mg.m_s[0];
    out_s[1] = mg.m_s[1];
  };
  float s[2];
  run(0.0, s);
  EXPECT_NEAR(s[0], 0.3, 1e-6);  // P(v != 0) = 1: half to dynamic
  EXPECT_NEAR(s[1], 0.3, 1e-6);
  run(0.5, s);
  EXPECT_FLOAT_EQ(s[0], 0.6f);  // radial 8 m/s against a range rate of 0: no correction
  EXPECT_NEAR(s[1], 0.3, 1e-6);
}

void setCell(CellGrid& g, int c, float u, float f, float s, float d) {
  g.p_unknown[c] = u;
  g.p_free[c] = f;
  g.p_static[c] = s;
  g.p_dynamic[c] = d;
}

TEST(FalseStaticDetector, ConvertsAfterMoreThanTStaticCyclesOnlyAfterLongFree) {
  DynabloxParams p = DogmParams::defaults().dynablox;
  p.t_static_s = 0.2;
  p.t_free_observations = 4;  // the mechanism with short runs; the repository values are below
  p.free_confidence = 0.8;
  FalseStaticDetector fsd(p);
  fsd.setScanRate(20.0);  // 4 observations each
  ASSERT_EQ(fsd.counts().t_static, 4);
  ASSERT_EQ(fsd.counts().t_free, 4);
  CellGrid g;
  g.resize(2, 1);
  auto set = [&](int c, float u, float f, float s, float d) { setCell(g, c, u, f, s, d); };
  // Cell 0: 5 high-confidence free cycles, then static. Cell 1: static without free history.
  for (int i = 0; i < 5; ++i) {
    set(0, 0.05f, 0.95f, 0.0f, 0.0f);
    EXPECT_FALSE(fsd.observe(g, 0));
  }
  for (int i = 1; i <= 4; ++i) {
    set(0, 0.1f, 0.1f, 0.7f, 0.1f);
    set(1, 0.1f, 0.1f, 0.7f, 0.1f);
    EXPECT_FALSE(fsd.observe(g, 0)) << "static cycle " << i;
    EXPECT_FALSE(fsd.observe(g, 1));
  }
  set(0, 0.1f, 0.1f, 0.7f, 0.1f);
  EXPECT_TRUE(fsd.observe(g, 0));  // 5th static cycle: > T_static
  EXPECT_FLOAT_EQ(g.p_dynamic[0], 0.8f);
  EXPECT_FLOAT_EQ(g.p_static[0], 0.0f);
  EXPECT_EQ(g.argmax(0), kD);
  set(1, 0.1f, 0.1f, 0.7f, 0.1f);
  EXPECT_FALSE(fsd.observe(g, 1));  // never free: a real static object
  // Latched while the object stays: an unknown cycle does not release it, static converts again.
  set(0, 0.6f, 0.1f, 0.2f, 0.1f);
  EXPECT_FALSE(fsd.observe(g, 0));
  set(0, 0.1f, 0.1f, 0.7f, 0.1f);
  EXPECT_TRUE(fsd.observe(g, 0));
  // High-confidence free space releases it; a short free history is not enough afterwards.
  set(0, 0.05f, 0.95f, 0.0f, 0.0f);
  EXPECT_FALSE(fsd.observe(g, 0));
  for (int i = 0; i < 6; ++i) {
    set(0, 0.1f, 0.1f, 0.7f, 0.1f);
    EXPECT_FALSE(fsd.observe(g, 0)) << i;
  }
}

// Radar-Dynablox's times become observation counts at the scan's radar rate: T_static 0.2 s and
// the neighbour rule's 0.5 s are 4 / 10 observations at 20 Hz, 3 / 7 at RadarScenes' 13.5 Hz and
// 1 / 1 at nuScenes' 2 Hz key frames; T_free stays 12 observations at every rate. Before a radar's
// rate is known nothing converts and the neighbour rule is off.
TEST(FalseStaticDetector, TimesAreObservationCountsAtTheScanRate) {
  const DynabloxParams p = DogmParams::defaults().dynablox;
  struct Case {
    double hz;
    int t_static, t_free, neighbour;
  };
  for (const Case k :
       {Case{20.0, 4, 12, 10}, Case{13.5, 3, 12, 7}, Case{2.0, 1, 12, 1}, Case{0.0, 255, 12, 0}}) {
    const FalseStaticDetector::Counts n = FalseStaticDetector::countsAt(p, k.hz);
    EXPECT_EQ(n.t_static, k.t_static) << k.hz;
    EXPECT_EQ(n.t_free, k.t_free) << k.hz;
    EXPECT_EQ(n.neighbour_static, k.neighbour) << k.hz;
    EXPECT_EQ(n.neighbour_keeps_free, 0) << k.hz;
  }
  DynabloxParams q = p;
  q.neighbour_keeps_free_s = 1.2;
  q.t_free_observations = 0;
  EXPECT_EQ(FalseStaticDetector::countsAt(q, 20.0).neighbour_keeps_free, 24);
  EXPECT_EQ(FalseStaticDetector::countsAt(q, 20.0).t_free, 0);
  EXPECT_EQ(FalseStaticDetector::countsAt(q, 1000.0).neighbour_keeps_free, 250);  // counter bound
  // Unknown rate: a cell free long and then static is not converted.
  FalseStaticDetector fsd(p);
  CellGrid g;
  g.resize(1, 1);
  int conversions = 0;
  for (int i = 0; i < 30; ++i) {
    setCell(g, 0, 0.02f, 0.98f, 0.0f, 0.0f);
    conversions += fsd.observe(g, 0);
  }
  for (int i = 0; i < 10; ++i) {
    setCell(g, 0, 0.1f, 0.1f, 0.7f, 0.1f);
    conversions += fsd.observe(g, 0);
  }
  EXPECT_EQ(conversions, 0);
}

// ---------------------------------------------------------------- eqs. 16, 17

TEST(ParticleWeight, Eq16HandValueAndRangeRatePdf) {
  EXPECT_NEAR(particleWeightEq16(0.3, 0.5, 0.01, 2.0), 0.3 * 0.5 * 0.7 * 0.99 * 2.0, 1e-12);
  EXPECT_NEAR(rangeRatePdf(0.0, 0.5), 0.797885, kTol);
  EXPECT_NEAR(rangeRatePdf(0.5, 0.5), 0.483941, kTol);
  // A particle whose range rate matches gets more weight than one 1 m/s off.
  EXPECT_GT(particleWeightEq16(0.3, rangeRatePdf(0.0, 0.5), 0.01, 1.0),
            4.0 * particleWeightEq16(0.3, rangeRatePdf(1.0, 0.5), 0.01, 1.0));
}

TEST(OccupancyPrediction, Eq17AtTheReferenceStepMatchesThePaper) {
  OccupancyPrediction pred(DogmParams::defaults().prediction);  // dt_ref = 0.1 s
  const Matrix4 m = pred.transition(0.1, 0.3, 0.7);
  const double expect[4][4] = {
      {1.0, 0.1, 0.1, 0.05}, {0.0, 0.9, 0.0, 0.0}, {0.0, 0.0, 0.6, 0.7}, {0.0, 0.0, 0.3, 0.25}};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(m[r][c], expect[r][c], kTol) << r << "," << c;
  }
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(m[0][c] + m[1][c] + m[2][c] + m[3][c], 1.0, 1e-12) << "column " << c;
  }
  // Limited by the part that goes to unknown: P(v!=0) = 1 -> 0.9, P(v=0) = 1 -> 0.95.
  const Matrix4 lim = pred.transition(0.1, 1.0, 1.0);
  EXPECT_NEAR(lim[kD][kS], 0.9, kTol);
  EXPECT_NEAR(lim[kS][kS], 0.0, kTol);
  EXPECT_NEAR(lim[kS][kD], 0.95, kTol);
  EXPECT_NEAR(lim[kD][kD], 0.0, kTol);
}

TEST(OccupancyPrediction, MovingShareWeighsPMovingByTheParticlesShareOfOccupancy) {
  // A static cell (S .9) that one stray particle reached (D .05): eq. 17 turns static into dynamic
  // at .05 / .95 of P(v != 0); a cell the particles hold (D .8, S .1) at 8 / 9 of it.
  EXPECT_NEAR(OccupancyPrediction::movingShare(0.9, {0.05, 0.0, 0.9, 0.05}), 0.9 * 0.05 / 0.95,
              kTol);
  EXPECT_NEAR(OccupancyPrediction::movingShare(0.9, {0.1, 0.0, 0.1, 0.8}), 0.9 * 0.8 / 0.9, kTol);
  EXPECT_NEAR(OccupancyPrediction::movingShare(0.9, {0.5, 0.5, 0.0, 0.0}), 0.9, kTol);  // no S, D
  // Applied through eq. 17 at the reference step: the static mass moved to dynamic.
  const OccupancyPrediction pred(PredictionParams{});
  const State4 x = {0.05, 0.0, 0.9, 0.05};
  const State4 plain = OccupancyPrediction::apply(pred.transition(0.1, 0.9, 0.1), x);
  const State4 weighed = OccupancyPrediction::apply(
      pred.transition(0.1, OccupancyPrediction::movingShare(0.9, x), 0.1), x);
  EXPECT_GT(plain[kD], 0.5);
  EXPECT_LT(weighed[kD], 0.15);
  EXPECT_GT(weighed[kS], 0.7);
}

TEST(OccupancyPrediction, TwoHalfStepsEqualOneStepAndZeroDtIsIdentity) {
  OccupancyPrediction pred(DogmParams::defaults().prediction);
  const State4 x = {0.1, 0.5, 0.3, 0.1};
  const State4 one = OccupancyPrediction::apply(pred.transition(0.1, 0.0, 0.0), x);
  const Matrix4 half = pred.transition(0.05, 0.0, 0.0);
  const State4 two = OccupancyPrediction::apply(half, OccupancyPrediction::apply(half, x));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(one[k], two[k], 1e-12);
  EXPECT_NEAR(one[kF], 0.45, kTol);  // 0.9 * 0.5
  const State4 same = OccupancyPrediction::apply(pred.transition(0.0, 0.7, 0.3), x);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(same[k], x[k], 1e-12);
}

TEST(OccupancyPrediction, ConstantVelocityMotionInMetres) {
  Rng rng(3);
  double x = 1.0, y = 2.0;
  float vx = 3.0f, vy = -4.0f;
  moveParticle(0.5, 0.0, 0.0, 30.0, rng, x, y, vx, vy);
  EXPECT_DOUBLE_EQ(x, 2.5);
  EXPECT_DOUBLE_EQ(y, 0.0);
  float fx = 40.0f, fy = 0.0f;
  moveParticle(0.1, 0.0, 0.0, 30.0, rng, x, y, fx, fy);
  EXPECT_NEAR(fx, 30.0f, 1e-4);  // bounded by the maximum speed
}

// ---------------------------------------------------------------- grid, particles

TEST(CellGrid, ShiftMovesContentAndEnteringCellsAreUnknown) {
  CellGrid g;
  g.resize(3, 2);
  for (int c = 0; c < 6; ++c) {
    g.p_unknown[c] = 0.0f;
    g.p_static[c] = 1.0f;
    g.free_run[c] = static_cast<std::uint8_t>(c + 1);
  }
  g.shift(1, 0);  // new (c, r) = old (c + 1, r)
  EXPECT_EQ(g.free_run[0], 2);
  EXPECT_EQ(g.free_run[1], 3);
  EXPECT_EQ(g.free_run[2], 0);
  EXPECT_FLOAT_EQ(g.p_unknown[2], 1.0f);
  EXPECT_FLOAT_EQ(g.p_static[2], 0.0f);
  EXPECT_EQ(g.free_run[3], 5);
  g.shift(0, -1);  // new row 1 = old row 0
  EXPECT_EQ(g.free_run[3], 2);
  EXPECT_FLOAT_EQ(g.p_unknown[0], 1.0f);
}

TEST(CellGrid, InPlaceShiftsMatchACopyingReferenceInEveryDirection) {
  // The shifts work in place (rows in an order that reads every source before it is written).
  // Reference: a copy, new (c, r) = old (c + dcol, r + drow), entering cells unknown. Every
  // direction, shifts by more than one cell and by more than the grid; decayAndShift() must give
  // decay() followed by the reference shift, bit for bit.
  const int w = 7, h = 5;
  const auto fillGrid = [&](CellGrid& g) {
    g.resize(w, h);
    g.enableOccupiedHold();
    for (int c = 0; c < w * h; ++c) {
      const float f = 0.01f * static_cast<float>(c);
      g.p_unknown[c] = 0.1f + f;
      g.p_free[c] = 0.2f;
      g.p_static[c] = 0.3f - 0.5f * f;
      g.p_dynamic[c] = 0.4f - 0.5f * f;
      g.free_run[c] = static_cast<std::uint8_t>(c + 1);
      g.static_run[c] = static_cast<std::uint8_t>(2 * c + 1);
      g.free_before[c] = static_cast<std::uint8_t>(3 * c + 1);
      g.last_occupied_us[c] = 1000 + c;
      g.last_occupied_vr[c] = 0.5f * static_cast<float>(c);
    }
  };
  CellGrid ref0;
  fillGrid(ref0);
  const float uf = 0.05f, us = 0.02f, ud = 0.3f;
  for (int dr = -6; dr <= 6; ++dr) {
    for (int dc = -8; dc <= 8; ++dc) {
      if (dr == 0 && dc == 0) continue;
      CellGrid g, d, decayed;
      fillGrid(g);
      fillGrid(d);
      fillGrid(decayed);
      decayed.decay(uf, us, ud);
      g.shift(dc, dr);
      d.decayAndShift(uf, us, ud, dc, dr);
      for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
          const int n = r * w + c;
          const int sc = c + dc, sr = r + dr;
          const bool in = sc >= 0 && sc < w && sr >= 0 && sr < h;
          const int o = sr * w + sc;
          SCOPED_TRACE(::testing::Message()
                       << "shift " << dc << "," << dr << " cell " << c << "," << r);
          EXPECT_EQ(g.free_run[n], in ? ref0.free_run[o] : 0);
          EXPECT_EQ(g.static_run[n], in ? ref0.static_run[o] : 0);
          EXPECT_EQ(d.free_before[n], in ? ref0.free_before[o] : 0);
          EXPECT_EQ(g.last_occupied_us[n], in ? ref0.last_occupied_us[o] : CellGrid::kNeverUs);
          EXPECT_EQ(d.last_occupied_vr[n], in ? ref0.last_occupied_vr[o] : 0.0f);
          EXPECT_EQ(g.p_static[n], in ? ref0.p_static[o] : 0.0f);
          // bit for bit: decay then shift
          EXPECT_EQ(d.p_unknown[n], in ? decayed.p_unknown[o] : 1.0f);
          EXPECT_EQ(d.p_free[n], in ? decayed.p_free[o] : 0.0f);
          EXPECT_EQ(d.p_static[n], in ? decayed.p_static[o] : 0.0f);
          EXPECT_EQ(d.p_dynamic[n], in ? decayed.p_dynamic[o] : 0.0f);
        }
      }
    }
  }
}

TEST(StateBlock, FourCellArithmeticEqualsTheScalarKernelsBitForBit) {
  // block::masses / block::combine (AVX2 four cells at a time where the CPU has it, the scalar
  // kernels for the rest) against kernel::massesOf / kernel::combine cell by cell: every class
  // (and an out-of-range one: the unknown branch), f_d 0 and > 0, RCS 0..1, weights, priors at the
  // floor and zero, Yager, Dempster and a mix, min_p 0, free-to-dynamic share 0, 1 and between.
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const double ctu : {1.0, 0.0, 0.3}) {
    for (const double min_p : {1e-4, 0.0}) {
      const double ftd = ctu == 1.0 ? (min_p > 0.0 ? 1.0 : 0.0) : (ctu == 0.3 ? 0.5 : 0.0);
      StateParams sp;
      sp.free_mass_max = ctu == 0.3 ? 0.7 : 1.0;
      const int n = 203;  // not a multiple of four: the scalar tail runs too
      MeasurementGrid meas;
      meas.reserve(n);
      block::Scratch s{};
      std::vector<float> prior(4 * n);
      for (int i = 0; i < n; ++i) {
        const int cls = i % 7 == 6 ? 3 : i % 3;
        meas.push(i, static_cast<MeasClass>(cls), i % 5 == 0 ? -1 : i, 1.0f,
                  i % 4 == 0 ? 0.6f : 1.0f);
        s.f[i] = i % 5 == 0 ? 0.0 : 0.4 * u01(gen);
        s.pm[i] = i % 5 == 0 ? 0.0 : u01(gen);
        s.r[i] = i % 5 == 0 ? 1.0 : (i % 11 == 0 ? 0.0 : u01(gen));
        float q[4] = {static_cast<float>(u01(gen)), static_cast<float>(u01(gen)),
                      i % 9 == 0 ? 0.0f : static_cast<float>(u01(gen)),
                      i % 13 == 0 ? 1e-4f : static_cast<float>(u01(gen))};
        const float sum = q[0] + q[1] + q[2] + q[3];
        for (int k = 0; k < 4; ++k) prior[4 * i + k] = q[k] / sum;
        s.pu[i] = prior[4 * i];
        s.pf[i] = prior[4 * i + 1];
        s.ps[i] = prior[4 * i + 2];
        s.pd[i] = prior[4 * i + 3];
      }
      block::masses(sp, meas, 0, n, s);
      std::vector<float> mass(4 * n);
      for (int i = 0; i < n; ++i) {
        float m[4];
        kernel::massesOf(s.f[i], meas.cls[i], s.pm[i], s.r[i], s.ps[i], s.pd[i], meas.weight[i],
                         sp.free_mass_max, m);
        SCOPED_TRACE(::testing::Message() << "cell " << i << " ctu " << ctu);
        ASSERT_EQ(meas.m_u[i], m[kU]);
        ASSERT_EQ(meas.m_f[i], m[kF]);
        ASSERT_EQ(meas.m_s[i], m[kS]);
        ASSERT_EQ(meas.m_d[i], m[kD]);
      }
      block::combine(meas, 0, n, s, min_p, ctu, ftd);
      int conflicting = 0;
      for (int i = 0; i < n; ++i) {
        const State4 p = {prior[4 * i], prior[4 * i + 1], prior[4 * i + 2], prior[4 * i + 3]};
        const State4 m = {meas.m_u[i], meas.m_f[i], meas.m_s[i], meas.m_d[i]};
        const State4 o = kernel::combine(p, m, min_p, ctu, ftd);
        conflicting += p[kU] * m[kU] + p[kF] * (m[kF] + m[kU]) + p[kU] * m[kF] < 0.99;
        SCOPED_TRACE(::testing::Message() << "cell " << i << " ctu " << ctu);
        ASSERT_EQ(s.pu[i], static_cast<float>(o[kU]));
        ASSERT_EQ(s.pf[i], static_cast<float>(o[kF]));
        ASSERT_EQ(s.ps[i], static_cast<float>(o[kS]));
        ASSERT_EQ(s.pd[i], static_cast<float>(o[kD]));
      }
      EXPECT_GT(conflicting, n / 4);  // the conflict branches were taken
    }
  }
}

TEST(GridGeometry, CellWorldConversionsRoundTrip) {
  GridGeometry g;
  g.width = 500;
  g.height = 500;
  g.resolution_m = 0.2;
  g.origin_x_m = -50.0;
  g.origin_y_m = -50.0;
  EXPECT_EQ(g.cellIndex(-50.0, -50.0), 0);
  EXPECT_EQ(g.cellIndex(49.99, 49.99), 500 * 500 - 1);
  EXPECT_EQ(g.cellIndex(50.0, 0.0), -1);
  EXPECT_EQ(g.cellIndex(std::nan(""), 0.0), -1);
  const int idx = g.cellIndex(1.05, -0.3);
  double x = 0, y = 0;
  g.cellCenter(idx, x, y);
  EXPECT_NEAR(x, 1.1, 1e-9);
  EXPECT_NEAR(y, -0.3, 1e-9);
}

TEST(ParticleSet, CountingSortBucketsByCellAndDropsOutside) {
  ParticleSet ps;
  ps.resetIndex(5);
  const int cells[6] = {3, 1, -1, 3, 0, 1};
  for (int i = 0; i < 6; ++i) ps.push(i, 0, 0, 0, 0.1f * (i + 1), i, cells[i]);
  ps.sortByCell();
  ASSERT_EQ(ps.size(), 5u);
  EXPECT_EQ(ps.cellCount(0), 1u);
  EXPECT_EQ(ps.cellCount(1), 2u);
  EXPECT_EQ(ps.cellCount(2), 0u);
  EXPECT_EQ(ps.cellCount(3), 2u);
  EXPECT_EQ(ps.cellCount(4), 0u);
  // stable: particle 1 before particle 5 in cell 1
  EXPECT_DOUBLE_EQ(ps.x_m[ps.cellBegin(1)], 1.0);
  EXPECT_DOUBLE_EQ(ps.x_m[ps.cellBegin(1) + 1], 5.0);
  for (int c = 0; c < 5; ++c) {
    for (auto i = ps.cellBegin(c); i < ps.cellEnd(c); ++i) EXPECT_EQ(ps.cell[i], c);
  }
}

TEST(ParticleSet, SystematicResamplingKeepsCellMassAndPrefersHeavyParticles) {
  ParticleSet ps;
  ps.resetIndex(3);
  // cell 0: one heavy (vx = 1) and three light (vx = 9); cell 1: 40 particles; cell 2: 2 particles
  ps.push(0, 0, 1.f, 0, 0.97f, 0, 0);
  for (int i = 0; i < 3; ++i) ps.push(0, 0, 9.f, 0, 0.01f, 0, 0);
  for (int i = 0; i < 40; ++i) ps.push(0, 0, 0, 0, 1.f, 0, 1);
  for (int i = 0; i < 2; ++i) ps.push(0, 0, 0, 0, 1.f, 0, 2);
  ps.sortByCell();
  const float mass[3] = {0.6f, 0.8f, 0.01f};
  Rng rng(7);
  ps.resamplePerCell(mass, 32, 0.05, rng);
  EXPECT_EQ(ps.cellCount(0), 4u);
  EXPECT_EQ(ps.cellCount(1), 32u);  // capped
  EXPECT_EQ(ps.cellCount(2), 0u);   // below min mass: removed
  EXPECT_NEAR(ps.cellWeight(0), 0.6, 1e-6);
  EXPECT_NEAR(ps.cellWeight(1), 0.8, 1e-5);
  int heavy = 0;
  for (auto i = ps.cellBegin(0); i < ps.cellEnd(0); ++i) heavy += ps.vx_mps[i] == 1.f;
  EXPECT_EQ(heavy, 4);  // 0.97 of the weight: every systematic pick lands on it
}

TEST(ParticleSet, GlobalResamplingGivesCellsParticlesInProportionToWeightAndKeepsTheirMass) {
  ParticleSet ps;
  ps.resetIndex(4);
  // cell 2 holds 0.6 of the weight in 3 particles, cell 0 0.3 in 30, cell 3 0.1 in one;
  // cell 1 has particles without weight. Pushed out of order (births appended).
  for (int i = 0; i < 30; ++i) ps.push(0, 0, 0, 0, 0.01f, 0, 0);
  ps.push(0, 0, 5.f, 0, 0.1f, 0, 3);
  for (int i = 0; i < 3; ++i) ps.push(0, 0, 2.f, 0, 0.2f, 0, 2);
  for (int i = 0; i < 5; ++i) ps.push(0, 0, 0, 0, 0.0f, 0, 1);
  const float mass[4] = {0.5f, 0.4f, 0.7f, 0.05f};
  Rng rng(3);
  ps.resampleGlobal(mass, 1000, rng);
  ASSERT_EQ(ps.size(), 1000u);
  EXPECT_NEAR(ps.cellCount(0), 300.0, 1.0);
  EXPECT_EQ(ps.cellCount(1), 0u);
  EXPECT_NEAR(ps.cellCount(2), 600.0, 1.0);
  EXPECT_NEAR(ps.cellCount(3), 100.0, 1.0);
  EXPECT_NEAR(ps.cellWeight(0), 0.5, 1e-5);  // each cell keeps its target mass
  EXPECT_NEAR(ps.cellWeight(2), 0.7, 1e-5);
  EXPECT_NEAR(ps.cellWeight(3), 0.05, 1e-6);
  for (auto i = ps.cellBegin(3); i < ps.cellEnd(3); ++i) ASSERT_EQ(ps.vx_mps[i], 5.f);
  // no weight at all: no particle
  const float none[4] = {0, 0, 0, 0};
  for (float& w : ps.weight) w = 0.0f;
  ps.resampleGlobal(none, 1000, rng);
  EXPECT_EQ(ps.size(), 0u);
}

// sortAndResample() must give exactly sortByCell() + resamplePerCell(), whether the particles added
// since the last sort come in ascending cell order (merged path) or not (general path).
TEST(ParticleSet, SortAndResampleEqualsSortThenResample) {
  for (const bool ascending : {true, false}) {
    Rng gen(11);
    ParticleSet a;
    a.resetIndex(64);
    for (int i = 0; i < 400; ++i) {
      a.push(gen.uniform(), gen.uniform(), static_cast<float>(gen.uniform()), 0.0f,
             static_cast<float>(gen.uniform()), i, static_cast<std::int32_t>(gen.uniform() * 64));
    }
    a.sortByCell();
    a.weight[3] = 0.0f;  // weights may change after the sort
    // births: ascending cells (as the Radar-FOV ISM gives them) or scattered
    for (int i = 0; i < 120; ++i) {
      const int c = ascending ? i / 2 : (i * 37) % 64;
      a.push(-1.0 - i, 0.0, 1.0f, 2.0f, 0.01f * (i % 7), 1000 + i, c);
    }
    ParticleSet b = a;
    float mass[64];
    for (int c = 0; c < 64; ++c) mass[c] = c % 5 == 0 ? 0.01f : 0.1f + 0.01f * c;
    Rng ra(3), rb(3);
    a.sortAndResample(mass, 6, 0.05, ra);
    b.sortByCell();
    b.resamplePerCell(mass, 6, 0.05, rb);
    ASSERT_GT(a.size(), 0u);
    EXPECT_EQ(a.x_m, b.x_m);
    EXPECT_EQ(a.y_m, b.y_m);
    EXPECT_EQ(a.vx_mps, b.vx_mps);
    EXPECT_EQ(a.weight, b.weight);
    EXPECT_EQ(a.birth_us, b.birth_us);
    EXPECT_EQ(a.cell, b.cell);
    EXPECT_EQ(a.occupiedCells(), b.occupiedCells());
    EXPECT_EQ(ra.next(), rb.next());  // the same random numbers were used
  }
}

// ---------------------------------------------------------------- ISMs

struct IsmFixture : ::testing::Test {
  GridGeometry geom;
  SensorMount mount = frontRadar();
  EgoState e = ego(0, 0, 0);
  DetectionSet dets;
  DetectionIndex index;
  MeasurementGrid meas;
  void SetUp() override {
    geom.width = geom.height = 500;
    geom.resolution_m = 0.2;
    geom.origin_x_m = geom.origin_y_m = -50.0;
  }
  void add(double x, double y, double sensor_yaw = 0.0) {
    const double r = std::hypot(x, y);
    dets.push(x, y, static_cast<float>(r), static_cast<float>(std::atan2(y, x) - sensor_yaw), 0.f,
              0.f);
  }
  void build() { index.build(dets, -50, -50, 100, 3.0); }
  int classAt(double x, double y) const {  // -1 when not in C_meas
    const int c = geom.cellIndex(x, y);
    for (std::size_t k = 0; k < meas.size(); ++k) {
      if (meas.cell[k] == c) return static_cast<int>(meas.cls[k]);
    }
    return -1;
  }
};

TEST_F(IsmFixture, RadarFovIsmFreeBeforeOccupiedAtUnknownBehindNothingOutsideFov) {
  add(20.1, 0.1);
  build();
  RadarFovIsm ism(DogmParams::defaults().ism);
  ism.compute(geom, {0, 0, 0}, mount, dets, index, meas);
  EXPECT_EQ(classAt(10.1, 0.1), static_cast<int>(MeasClass::kFree));
  EXPECT_EQ(classAt(20.1, 0.1), static_cast<int>(MeasClass::kOccupied));
  // angular uncertainty: +-2 sigma (2 deg) at 20 m is +-0.7 m, plus half a cell
  EXPECT_EQ(classAt(20.1, 0.7), static_cast<int>(MeasClass::kOccupied));
  EXPECT_EQ(classAt(21.5, 0.1), static_cast<int>(MeasClass::kUnknown));  // shadow, near
  EXPECT_EQ(classAt(30.1, 0.1), -1);                                     // shadow, far: no evidence
  // implicit free space in sectors without a detection: the neighbour's range held to the edge
  EXPECT_EQ(classAt(10.1, 10.1), static_cast<int>(MeasClass::kFree));
  EXPECT_EQ(classAt(-5.1, 0.1), -1);  // behind the sensor: outside the FOV
  EXPECT_EQ(classAt(2.1, 8.1), -1);   // 75 deg off boresight
  EXPECT_EQ(classAt(0.1, 0.1), -1);   // blind zone
  // work proportional to the FOV part, not the grid
  EXPECT_LT(meas.size(), 250000u / 4);
}

TEST_F(IsmFixture, RadarFovIsmInterpolatesFreeRangeBetweenDetections) {
  // Detections at -20 deg / 10 m and +20 deg / 20 m; straight ahead the free range is ~15 m.
  const double a = 20.0 * kPi / 180.0;
  add(10 * std::cos(a), -10 * std::sin(a));
  add(20 * std::cos(a), 20 * std::sin(a));
  build();
  RadarFovIsm ism(DogmParams::defaults().ism);
  ism.compute(geom, {0, 0, 0}, mount, dets, index, meas);
  EXPECT_EQ(classAt(13.9, 0.1), static_cast<int>(MeasClass::kFree));
  EXPECT_NE(classAt(16.5, 0.1), static_cast<int>(MeasClass::kFree));
}

TEST_F(IsmFixture, RadarFovIsmEmptyScanIsFreeUpToTheImplicitRange) {
  build();
  RadarFovIsm ism(DogmParams::defaults().ism);  // implicit_free_max_range_m = 30
  ism.compute(geom, {0, 0, 0}, mount, dets, index, meas);
  EXPECT_EQ(classAt(25.1, 0.1), static_cast<int>(MeasClass::kFree));
  EXPECT_EQ(classAt(5.1, 8.1), static_cast<int>(MeasClass::kFree));
  EXPECT_EQ(classAt(35.1, 0.1), -1);
  for (std::size_t k = 0; k < meas.size(); ++k) ASSERT_EQ(meas.cls[k], MeasClass::kFree);
}

TEST_F(IsmFixture, RadarFovIsmFollowsTheSensorYaw) {
  add(0.1, 20.1, kPi / 2);  // sensor looking along +y
  build();
  RadarFovIsm ism(DogmParams::defaults().ism);
  ism.compute(geom, {0, 0, kPi / 2}, mount, dets, index, meas);
  EXPECT_EQ(classAt(0.1, 20.1), static_cast<int>(MeasClass::kOccupied));
  EXPECT_EQ(classAt(0.1, 10.1), static_cast<int>(MeasClass::kFree));
  EXPECT_EQ(classAt(10.1, 0.1), -1);
}

TEST_F(IsmFixture, RayCastIsmOccupiesTheFootprintWithItsEvidenceAndFreesOnlyTheRay) {
  add(20.1, 0.1);
  build();
  IsmParams ip = DogmParams::defaults().ism;
  ASSERT_DOUBLE_EQ(ip.ray_cast_p_occ, 0.8);
  ASSERT_DOUBLE_EQ(ip.ray_cast_p_free, 0.35);
  RayCastIsm ism(ip);
  ism.compute(geom, {0, 0, 0}, mount, dets, meas);
  EXPECT_EQ(classAt(10.1, 0.1), static_cast<int>(MeasClass::kFree));
  EXPECT_EQ(classAt(20.1, 0.1), static_cast<int>(MeasClass::kOccupied));
  // the footprint of the FOV ISM: +-2 sigma (2 deg) at 20 m is +-0.7 m, plus half a cell
  EXPECT_EQ(classAt(20.1, 0.7), static_cast<int>(MeasClass::kOccupied));
  EXPECT_EQ(classAt(20.1, 1.3), -1);
  EXPECT_EQ(classAt(10.1, 1.1), -1);   // no free space beside the ray
  EXPECT_EQ(classAt(10.1, 10.1), -1);  // none in sectors without a return
  EXPECT_EQ(classAt(22.1, 0.1), -1);   // nothing behind the footprint
  std::size_t occ = 0, fre = 0;
  for (std::size_t k = 0; k < meas.size(); ++k) {
    ASSERT_NE(meas.cls[k], MeasClass::kUnknown);
    // f of eqs. 7-9: P_occ in the footprint, 1 - P_free on the ray
    if (meas.cls[k] == MeasClass::kOccupied) {
      ++occ;
      EXPECT_FLOAT_EQ(meas.f_ism[k], 0.8f);
    } else {
      ++fre;
      EXPECT_FLOAT_EQ(meas.f_ism[k], 0.65f);
    }
  }
  EXPECT_GE(occ, 15u);  // ~7 cells across, 3 deep
  EXPECT_GE(fre, 95u);  // the ray up to the footprint's near edge, ~19.5 m
  EXPECT_LE(fre, 100u);
  // One hit of a detection at full RCS weight: occupied mass 0.8, so the cell is most likely
  // occupied after one scan (eqs. 8-9 split it; a detection at rest gives static).
  CellStateModel model(DogmParams::defaults().state);
  CellGrid g;
  g.resize(geom.width, geom.height);
  g.fillUnknown();
  dets.rcs_norm.assign(dets.size(), 1.0f);
  model.compute(meas, dets, g, 0.1);
  updateGrid(meas, g, 1e-4, 1.0);
  EXPECT_EQ(g.argmax(geom.cellIndex(20.1, 0.1)), kS);
  EXPECT_NEAR(g.p_static[geom.cellIndex(20.1, 0.1)], 0.8, 0.01);
  EXPECT_NEAR(g.p_free[geom.cellIndex(10.1, 0.1)], 0.35, 0.01);
}

// ---------------------------------------------------------------- config

TEST(FalseStaticDetector, RepositoryValuesIgnoreWallEdgeFlickerAndConvertAPedestrianOnTheRoad) {
  // Seen in the simulated crossing scenes (tools of docs/evaluation.md): a cell at the near edge of
  // a wall's range footprint alternates ~5 observations of free (P_free 0.8-0.93) with ~5 of
  // static, because the footprint's near edge moves with the range noise. With T_free = 4
  // observations and 0.8 confidence that pattern was converted (243 false dynamic cells per frame
  // in the standing pedestrian scene); with the repository's T_free = 12 and 0.95 it is not. A cell
  // of the road free for 30 observations that then turns static (an object arrived) still is.
  const DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
  ASSERT_EQ(p.t_free_observations, 12);
  ASSERT_DOUBLE_EQ(p.free_confidence, 0.95);
  FalseStaticDetector fsd(p);
  fsd.setScanRate(20.0);  // T_static 4 observations
  ASSERT_EQ(fsd.counts().t_free, 12);
  CellGrid g;
  g.resize(2, 1);
  auto set = [&](int c, float u, float f, float s, float d) { setCell(g, c, u, f, s, d); };
  int wall_conversions = 0;
  for (int period = 0; period < 20; ++period) {
    for (int i = 0; i < 6; ++i) {  // free, building up to 0.93
      const float f = 0.80f + 0.025f * static_cast<float>(i);
      set(0, 1.0f - f, f, 0.0f, 0.0f);
      wall_conversions += fsd.observe(g, 0);
    }
    for (int i = 0; i < 6; ++i) {
      set(0, 0.2f, 0.1f, 0.7f, 0.0f);
      wall_conversions += fsd.observe(g, 0);
    }
  }
  EXPECT_EQ(wall_conversions, 0);
  for (int i = 0; i < 30; ++i) {
    set(1, 0.02f, 0.98f, 0.0f, 0.0f);
    EXPECT_FALSE(fsd.observe(g, 1));
  }
  int ped_conversions = 0;
  for (int i = 0; i < 6; ++i) {
    set(1, 0.2f, 0.1f, 0.7f, 0.0f);
    ped_conversions += fsd.observe(g, 1);
  }
  EXPECT_EQ(ped_conversions, 2);  // 5th and 6th static observation (> T_static = 4)
  EXPECT_EQ(g.argmax(1), kD);
}

TEST(FalseStaticDetector, LongStaticCellClearsTheFreeHistoryOfItsNeighboursOnly) {
  // Dynablox's ever-free rule (docs/algorithm.md 9): the crossing-car scene's remaining false
  // dynamic objects were the ends of parked cars and walls near the moving ego, whose cells
  // alternate between confident free and static. A cell static for neighbour_static_s (0.5 s: 10
  // observations at 20 Hz; a wall) clears the free history within neighbour_radius_cells, so a
  // cell 3 cells from it is not converted; the same history 11 cells away (a pedestrian on the
  // road) is.
  const DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
  ASSERT_DOUBLE_EQ(p.neighbour_static_s, 0.5);
  ASSERT_EQ(p.neighbour_radius_cells, 5);
  ASSERT_DOUBLE_EQ(p.neighbour_keeps_free_s, 0.0);
  // neighbour_keeps_free_s 1.2 (24 observations) changes nothing here: next to a structure that
  // stands throughout, a free history is cleared before it is that long.
  struct Variant {
    bool rule_on;
    double keep_s;
  };
  for (const Variant v : {Variant{true, 0.0}, Variant{false, 0.0}, Variant{true, 1.2}}) {
    const bool cleared = v.rule_on;
    DynabloxParams q = p;
    if (!v.rule_on) q.neighbour_static_s = 0.0;
    q.neighbour_keeps_free_s = v.keep_s;
    FalseStaticDetector fsd(q);
    fsd.setScanRate(20.0);
    ASSERT_EQ(fsd.counts().neighbour_static, v.rule_on ? 10 : 0);
    CellGrid g;
    g.resize(12, 3);
    const int wall = 1 * 12 + 0, near = 1 * 12 + 3, far = 1 * 12 + 11;
    auto set = [&](int c, float u, float f, float s, float d) { setCell(g, c, u, f, s, d); };
    int near_conv = 0, far_conv = 0, wall_conv = 0;
    for (int i = 0; i < 40; ++i) {  // the wall is static throughout; the others free 30, static 10
      set(wall, 0.1f, 0.05f, 0.85f, 0.0f);
      wall_conv += fsd.observe(g, wall);
      const bool free_phase = i < 30;
      for (const int c : {near, far}) {
        if (free_phase) {
          set(c, 0.02f, 0.98f, 0.0f, 0.0f);
        } else {
          set(c, 0.2f, 0.1f, 0.7f, 0.0f);
        }
      }
      near_conv += fsd.observe(g, near);
      far_conv += fsd.observe(g, far);
    }
    EXPECT_EQ(wall_conv, 0);
    EXPECT_EQ(far_conv, 6) << "static observations 5..10 (> T_static = 4), rule on: " << v.rule_on
                           << ", keep " << v.keep_s;
    EXPECT_EQ(near_conv, cleared ? 0 : 6) << "rule on: " << v.rule_on << ", keep " << v.keep_s;
    EXPECT_EQ(g.argmax(far), kD);
  }
}

// n observed cycles of cell c as high-confidence free space / as static (not converted before);
// returns the conversions among them.
int observeFree(const FalseStaticDetector& fsd, CellGrid& g, int c, int n) {
  int conversions = 0;
  for (int i = 0; i < n; ++i) {
    setCell(g, c, 0.02f, 0.98f, 0.0f, 0.0f);
    conversions += fsd.observe(g, c);
  }
  return conversions;
}
int observeStatic(const FalseStaticDetector& fsd, CellGrid& g, int c, int n) {
  int conversions = 0;
  for (int i = 0; i < n; ++i) {
    setCell(g, c, 0.2f, 0.1f, 0.7f, 0.0f);
    conversions += fsd.observe(g, c);
  }
  return conversions;
}

TEST(FalseStaticDetector, NeighbourRuleKeepsALongFreeHistoryWhenConfigured) {
  // A slow walker: the road ahead of it (cell 2) has been free for 30 observations when the
  // walker's footprint (cell 0, 0.4 m away) has been static for 10 and more; then the walker
  // reaches cell 2. With the rule as shipped the footprint clears cell 2's history and the
  // walker is never converted there; neighbour_keeps_free_s 1.2 (24 observations at 20 Hz) keeps
  // it.
  for (const double keep : {0.0, 1.2}) {
    DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
    p.neighbour_keeps_free_s = keep;
    FalseStaticDetector fsd(p);
    fsd.setScanRate(20.0);
    CellGrid g;
    g.resize(3, 1);
    observeFree(fsd, g, 2, 30);
    // the footprint: static, never free before (not converted)
    EXPECT_EQ(observeStatic(fsd, g, 0, 15), 0);
    EXPECT_EQ(observeStatic(fsd, g, 2, 6), keep == 0.0 ? 0 : 2) << "keep " << keep;
  }
}

TEST(FalseStaticDetector, NeighbourRuleStopsAtCellsWhoseHistoryItClearedUnlessItChains) {
  // A slow walker on a 1 x 12 row (radius 5 cells): it stood at cell 0 from the start (never
  // free), then walks through cell 4 (within 0's radius) to cell 8 (beyond it, within 4's); the
  // road at 4 and 8 had been free for 30 observations. Cell 0 clears 4's history, so 4 is not
  // converted either way. Chaining, 4 then clears 8's and the walker is never converted; without
  // chaining 4 passes nothing on and the walker is converted at 8 after T_static.
  for (const bool chains : {true, false}) {
    DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
    p.neighbour_rule_chains = chains;
    FalseStaticDetector fsd(p);
    fsd.setScanRate(20.0);  // T_static 4, neighbour rule after 10 static observations
    CellGrid g;
    g.resize(12, 1);
    observeFree(fsd, g, 4, 30);
    observeFree(fsd, g, 8, 30);
    EXPECT_EQ(observeStatic(fsd, g, 0, 15), 0);
    EXPECT_EQ(g.free_run[4], 0);
    EXPECT_EQ(g.free_run[8], 30);
    EXPECT_EQ(g.history_erased[4], chains ? 0 : 1);
    EXPECT_EQ(observeStatic(fsd, g, 4, 15), 0) << "chains " << chains;
    EXPECT_EQ(observeStatic(fsd, g, 8, 6), chains ? 0 : 2) << "chains " << chains;
    // Free again for longer than T_free, cell 4 is ordinary road again.
    observeFree(fsd, g, 4, 13);
    EXPECT_EQ(g.history_erased[4], 0);
  }
}

TEST(FalseStaticDetector, NeighbourRuleMarksExactlyTheClearedHistoriesLongerThanTFree) {
  // One row of 40 cells, the rule's trigger at 20 (its neighbourhood 15..25, 11 cells), each
  // other cell with the same history length (in free_run, then in free_before): T_free (12), 13,
  // 127, 128, 255. Marked: the neighbourhood's cells, when that length is above T_free.
  DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
  ASSERT_FALSE(p.neighbour_rule_chains);
  FalseStaticDetector fsd(p);
  fsd.setScanRate(20.0);
  ASSERT_EQ(fsd.counts().t_free, 12);
  for (const int v : {12, 13, 127, 128, 255}) {
    for (const bool in_free_run : {true, false}) {
      CellGrid g;
      g.resize(40, 1);
      for (int c = 0; c < 40; ++c) {
        if (c != 20) (in_free_run ? g.free_run : g.free_before)[c] = static_cast<std::uint8_t>(v);
      }
      observeStatic(fsd, g, 20, 12);
      for (int c = 0; c < 40; ++c) {
        const bool inside = c >= 15 && c <= 25 && c != 20;
        EXPECT_EQ(g.history_erased[c], inside && v > 12 ? 1 : 0)
            << "cell " << c << ", length " << v << (in_free_run ? " free_run" : " free_before");
        if (inside) {
          EXPECT_EQ(g.free_run[c] + g.free_before[c], 0) << c;
        }
      }
    }
  }
}

TEST(FalseStaticDetector, ADynamicCycleKeepsTheFreeHistoryWhenConfigured) {
  // A slow walker's particles reach the road ahead of it before its detections do: the cell,
  // free for 30 observations, is dynamic for 2, then static under the walker's near-zero range
  // rate. Keeping the free history through the dynamic cycles (shipped), the 5th static one
  // converts; clearing it, none does.
  for (const bool keeps : {true, false}) {
    DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
    p.dynamic_keeps_free_history = keeps;
    FalseStaticDetector fsd(p);
    fsd.setScanRate(20.0);
    CellGrid g;
    g.resize(1, 1);
    observeFree(fsd, g, 0, 30);
    for (int i = 0; i < 2; ++i) {
      setCell(g, 0, 0.2f, 0.1f, 0.1f, 0.6f);
      EXPECT_FALSE(fsd.observe(g, 0));
    }
    EXPECT_EQ(g.free_run[0], keeps ? 30 : 0);
    EXPECT_EQ(observeStatic(fsd, g, 0, 6), keeps ? 2 : 0) << "keeps " << keeps;
  }
}

TEST(FalseStaticDetector, ConvertedCellsDoNotClearTheirNeighbours) {
  // A pedestrian that stops on the road: its converted cells stay static-like for long, but they
  // are latched as dynamic and must not take the free history of the pedestrian's other cells.
  DynabloxParams p = DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml").dynablox;
  FalseStaticDetector fsd(p);
  fsd.setScanRate(20.0);
  CellGrid g;
  g.resize(3, 1);
  auto set = [&](int c, float u, float f, float s, float d) { setCell(g, c, u, f, s, d); };
  for (int i = 0; i < 30; ++i) {
    for (const int c : {0, 2}) {
      set(c, 0.02f, 0.98f, 0.0f, 0.0f);
      fsd.observe(g, c);
    }
  }
  int conv0 = 0;
  for (int i = 0; i < 40; ++i) {  // cell 0 stands: static (before conversion) for 40 observations
    set(0, 0.2f, 0.1f, 0.7f, 0.0f);
    conv0 += fsd.observe(g, 0);
  }
  EXPECT_EQ(conv0, 36);  // from the 5th observation on
  int conv2 = 0;
  for (int i = 0; i < 6; ++i) {
    set(2, 0.2f, 0.1f, 0.7f, 0.0f);
    conv2 += fsd.observe(g, 2);
  }
  EXPECT_EQ(conv2, 2);
}

TEST(CellStateModel, FreeEvidenceIsBoundedByFreeMassMaxAndTheIsmWeight) {
  StateParams sp = DogmParams::defaults().state;
  ASSERT_DOUBLE_EQ(sp.free_mass_max, 1.0);  // default: eq. 7 as printed
  sp.free_mass_max = 0.6;
  CellStateModel m(sp);
  CellGrid g;
  g.resize(3, 1);
  g.fillUnknown();
  DetectionSet dets;
  dets.push(0.0, 0.0, 10.0f, 0.0f, 5.0f, 10.0f);
  dets.rcs_norm[0] = 1.0f;
  MeasurementGrid meas;
  meas.reserve(8);
  const float inf = std::numeric_limits<float>::infinity();
  meas.push(0, MeasClass::kFree, -1, inf);        // explicit free, far from detections
  meas.push(1, MeasClass::kFree, -1, inf, 0.5f);  // implicit free space, ISM weight 0.5
  meas.push(2, MeasClass::kOccupied, 0, 0.0f);    // occupied: not affected
  m.compute(meas, dets, g, 0.1);
  EXPECT_NEAR(meas.m_f[0], 0.6, 1e-6);
  EXPECT_NEAR(meas.m_u[0], 0.4, 1e-6);
  EXPECT_NEAR(meas.m_f[1], 0.3, 1e-6);
  EXPECT_NEAR(meas.m_u[1], 0.7, 1e-6);
  EXPECT_NEAR(meas.m_d[2], 0.398942, 1e-5);  // f_d(0) * P(v_r != 0) = 1, eq. 8 with prior 0
  EXPECT_EQ(meas.m_f[2], 0.0f);
}

TEST_F(IsmFixture, RadarFovIsmGivesImplicitFreeSpaceItsWeightAndExplicitFreeSpaceOne) {
  add(20.1, 0.1);
  build();
  IsmParams ip = DogmParams::defaults().ism;
  ip.implicit_free_weight = 0.25;
  RadarFovIsm ism(ip);
  ism.compute(geom, {0, 0, 0}, mount, dets, index, meas);
  auto weightAt = [&](double x, double y) {
    const int c = geom.cellIndex(x, y);
    for (std::size_t k = 0; k < meas.size(); ++k) {
      if (meas.cell[k] == c) return meas.weight[k];
    }
    return -1.0f;
  };
  EXPECT_EQ(classAt(10.1, 0.1), static_cast<int>(MeasClass::kFree));
  EXPECT_FLOAT_EQ(weightAt(10.1, 0.1), 1.0f);  // the sector of the detection
  EXPECT_EQ(classAt(10.1, 10.1), static_cast<int>(MeasClass::kFree));
  EXPECT_FLOAT_EQ(weightAt(10.1, 10.1), 0.25f);  // 45 deg off: no return in that sector
  EXPECT_FLOAT_EQ(weightAt(20.1, 0.1), 1.0f);    // occupied footprint
  auto implicitAt = [&](double x, double y) {
    const int c = geom.cellIndex(x, y);
    for (std::size_t k = 0; k < meas.size(); ++k) {
      if (meas.cell[k] == c) return static_cast<int>(meas.implicit[k]);
    }
    return -1;
  };
  EXPECT_EQ(implicitAt(10.1, 0.1), 0);
  EXPECT_EQ(implicitAt(10.1, 10.1), 1);
  EXPECT_EQ(implicitAt(20.1, 0.1), 0);
}

TEST(FalseStaticDetector, ImplicitFreeSpaceIsNoFreeHistoryUnlessConfigured) {
  // A target the radar missed for a while (its sector had no return, so it was implicit free
  // space) and then saw: with the repository value it keeps being static, with
  // implicit_free_counts it would be converted like an object that appeared in measured free space.
  for (const bool counts : {false, true}) {
    DynabloxParams p = DogmParams::defaults().dynablox;
    EXPECT_FALSE(p.implicit_free_counts);
    p.implicit_free_counts = counts;
    FalseStaticDetector fsd(p);
    fsd.setScanRate(20.0);
    CellGrid g;
    g.resize(2, 1);
    int conversions_implicit = 0, conversions_explicit = 0;
    for (int i = 0; i <= fsd.counts().t_free + 1; ++i) {
      setCell(g, 0, 0.02f, 0.98f, 0.0f, 0.0f);
      setCell(g, 1, 0.02f, 0.98f, 0.0f, 0.0f);
      conversions_implicit += fsd.observe(g, 0, /*implicit_free=*/true);
      conversions_explicit += fsd.observe(g, 1, /*implicit_free=*/false);
    }
    for (int i = 0; i <= fsd.counts().t_static + 1; ++i) {
      setCell(g, 0, 0.1f, 0.1f, 0.7f, 0.1f);
      setCell(g, 1, 0.1f, 0.1f, 0.7f, 0.1f);
      conversions_implicit += fsd.observe(g, 0);
      conversions_explicit += fsd.observe(g, 1);
    }
    EXPECT_EQ(conversions_explicit, 2) << counts;  // cycles T_static + 1 and T_static + 2
    EXPECT_EQ(conversions_implicit, counts ? 2 : 0) << counts;
  }
}

TEST(Config, DefaultsAreThePaperValues) {
  const DogmParams p = DogmParams::defaults();
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.gridCells(), 500);
  EXPECT_DOUBLE_EQ(p.grid.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(p.state.sigma_d_m, 1.0);
  EXPECT_DOUBLE_EQ(p.state.vr_threshold_mps, 0.5);
  EXPECT_DOUBLE_EQ(p.correction.s_l, 0.5);
  EXPECT_DOUBLE_EQ(p.correction.d_l, 0.5);
  EXPECT_DOUBLE_EQ(p.dynablox.t_static_s, 0.2);  // the paper's "e.g., 4 cycles" at 20 Hz
  EXPECT_EQ(p.mode, Mode::kRadarCentric);
  EXPECT_EQ(p.ism.type, IsmType::kRadarFov);
}

TEST(Config, RepositoryFileLoadsAndMatchesDefaults) {
  const DogmParams p = DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml");
  const DogmParams d = DogmParams::defaults();
  EXPECT_EQ(p.mode, d.mode);
  EXPECT_EQ(p.gridCells(), d.gridCells());
  EXPECT_DOUBLE_EQ(p.state.sigma_d_m, d.state.sigma_d_m);
  EXPECT_DOUBLE_EQ(p.ism.angular_bin_rad, d.ism.angular_bin_rad);
  EXPECT_EQ(p.particles.max_particles, d.particles.max_particles);
  EXPECT_DOUBLE_EQ(p.prediction.dynamic_to_unknown, d.prediction.dynamic_to_unknown);
  EXPECT_DOUBLE_EQ(p.time.max_gap_s, d.time.max_gap_s);
  EXPECT_EQ(p.dynablox.t_free_observations, d.dynablox.t_free_observations);
}

std::string errorOf(const std::string& yaml) {
  try {
    DogmParams::fromYaml(YAML::Load(yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, BadValuesAreRefusedNamingTheKey) {
  EXPECT_NE(errorOf("grid: {resolution_m: -0.2}").find("grid.resolution_m"), std::string::npos);
  EXPECT_NE(errorOf("grid: {size_m: 100.1}").find("grid.size_m"), std::string::npos);
  EXPECT_NE(errorOf("correction: {s_l: 1.5}").find("correction.s_l"), std::string::npos);
  EXPECT_NE(errorOf("state: {sigma_d_m: abc}").find("state.sigma_d_m"), std::string::npos);
  EXPECT_NE(errorOf("state: {conflict_to_unknown: 2}").find("state.conflict_to_unknown"),
            std::string::npos);
  EXPECT_NE(errorOf("state: {free_mass_max: 1.5}").find("state.free_mass_max"), std::string::npos);
  EXPECT_NE(errorOf("state: {occupied_hold_s: -0.1}").find("state.occupied_hold_s"),
            std::string::npos);
  EXPECT_NE(errorOf("dynablox: {neighbour_static_s: -1}").find("dynablox.neighbour_static_s"),
            std::string::npos);
  EXPECT_NE(
      errorOf("dynablox: {neighbour_radius_cells: 0}").find("dynablox.neighbour_radius_cells"),
      std::string::npos);
  EXPECT_NE(errorOf("ism: {implicit_free_weight: -0.1}").find("ism.implicit_free_weight"),
            std::string::npos);
  EXPECT_NE(errorOf("dynablox: {t_static_s: 0}").find("dynablox.t_static_s"), std::string::npos);
  EXPECT_NE(errorOf("particles: {max_particles: -5}").find("particles.max_particles"),
            std::string::npos);
  EXPECT_NE(errorOf("particles: {birth_fit_share: 1.5}").find("particles.birth_fit_share"),
            std::string::npos);
  EXPECT_NE(
      errorOf("particles: {birth_fit_max_sigma_mps: -1}").find("particles.birth_fit_max_sigma_mps"),
      std::string::npos);
  EXPECT_NE(errorOf("mode: lidar").find("mode"), std::string::npos);
  EXPECT_NE(errorOf("modifications: {ism: bresenham}").find("modifications.ism"),
            std::string::npos);
  EXPECT_NE(errorOf("grid: {size_mm: 3}").find("grid.size_mm"), std::string::npos);
  EXPECT_NE(errorOf("gird: {size_m: 3}").find("gird"), std::string::npos);
  EXPECT_NE(errorOf("grid: 5").find("grid"), std::string::npos);
  EXPECT_NE(errorOf("time: {max_gap_s: .nan}").find("time.max_gap_s"), std::string::npos);
  EXPECT_NE(errorOf("compute: {threads: 3}").find("compute.threads"), std::string::npos);
  EXPECT_NE(errorOf("compute: {threads: 0}").find("compute.threads"), std::string::npos);
  EXPECT_EQ(errorOf("compute: {threads: 2}"), "");
  EXPECT_EQ(errorOf("grid: {size_m: 50}"), "");
  EXPECT_THROW(DogmParams::fromYamlFile("/nonexistent/dogm.yaml"), ConfigError);
}

TEST(Config, ModeSelectsPresetAndSwitchesOverride) {
  const DogmParams h = DogmParams::fromYaml(YAML::Load("mode: hsbof_rs"));
  EXPECT_EQ(h.mode, Mode::kHsbofRs);
  EXPECT_EQ(h.ism.type, IsmType::kRayCast);
  EXPECT_FALSE(h.correction.enabled);
  EXPECT_FALSE(h.dynablox.enabled);
  EXPECT_TRUE(h.state.rcs_weighting);
  EXPECT_FALSE(h.particles.range_rate_sampling);
  EXPECT_EQ(h.particles.scheme, ParticleScheme::kGlobalBudget);
  EXPECT_FALSE(h.prediction.moving_share_of_occupancy);  // the baseline keeps eq. 17 as printed
  EXPECT_EQ(DogmParams::defaults().particles.scheme, ParticleScheme::kDynamicCells);
  EXPECT_TRUE(DogmParams::defaults().prediction.moving_share_of_occupancy);
  const DogmParams he = DogmParams::fromYaml(
      YAML::Load("mode: hsbof_rs\nmodifications: {eq17_particle_share: true}"));
  EXPECT_TRUE(he.prediction.moving_share_of_occupancy);
  EXPECT_EQ(he.modificationsOffPreset(), std::vector<std::string>{"eq17_particle_share"});
  const DogmParams hp =
      DogmParams::fromYaml(YAML::Load("mode: hsbof_rs\nmodifications: {particles: dynamic_cells}"));
  EXPECT_EQ(hp.particles.scheme, ParticleScheme::kDynamicCells);
  EXPECT_EQ(hp.modificationsOffPreset(), std::vector<std::string>{"particles"});
  EXPECT_THROW(DogmParams::fromYaml(YAML::Load("modifications: {particles: per_cell}")),
               ConfigError);
  EXPECT_THROW(DogmParams::fromYaml(YAML::Load("particles: {max_particles: 100}")), ConfigError)
      << "global_budget 1500 above max_particles";
  const DogmParams a = DogmParams::fromYaml(
      YAML::Load("mode: radar_centric\nmodifications: {false_static_detection: false, ism: "
                 "ray_cast}"));
  EXPECT_FALSE(a.dynablox.enabled);
  EXPECT_TRUE(a.correction.enabled);
  EXPECT_EQ(a.ism.type, IsmType::kRayCast);
  // The ablation is named (dogm_eval / dogm_node warn with these when --mode would reset them).
  EXPECT_EQ(a.modificationsOffPreset(),
            (std::vector<std::string>{"ism", "false_static_detection"}));
  EXPECT_TRUE(h.modificationsOffPreset().empty());
  EXPECT_EQ(a.modeResetWarning("tool", "hsbof_rs"),
            "tool: warning: --mode hsbof_rs resets the config's modifications: switches that "
            "differ from its mode's preset (ism, false_static_detection); leave out --mode to run "
            "the config as written");
  EXPECT_EQ(h.modeResetWarning("tool", "radar_centric"), "");
  EXPECT_TRUE(DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml")
                  .modificationsOffPreset()
                  .empty());  // the shipped config spells out the radar-centric preset
  DogmParams b = a;
  b.applyMode(Mode::kHsbofRs);
  EXPECT_TRUE(b.modificationsOffPreset().empty());
  const DogmParams c =
      DogmParams::fromYaml(YAML::Load("mode: hsbof_rs\nmodifications: {rcs_weighting: false}"));
  EXPECT_EQ(c.modificationsOffPreset(), std::vector<std::string>{"rcs_weighting"});
}

}  // namespace
}  // namespace rdogm::dogm
