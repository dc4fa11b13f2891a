// nuScenes centre-distance AP (golden values of nuscenes_ap.md), Table I matching, the Evaluator,
// metrics.json and report.md.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "rdogm/eval/center_distance_ap.hpp"
#include "rdogm/eval/evaluator.hpp"
#include "rdogm/eval/matching.hpp"
#include "rdogm/eval/metrics_json.hpp"
#include "rdogm/eval/report.hpp"

namespace rdogm::eval {
namespace {

constexpr double kTol = 1e-9;
constexpr std::size_t k2m = 2;  // index of 2 m in the default thresholds

GtObject gt(double x, double y, ObjectClass c = ObjectClass::kCar) {
  GtObject g;
  g.track_id = "t";
  g.cls = c;
  g.x_m = x;
  g.y_m = y;
  return g;
}

ObjectState pred(double x, double y, double score, ObjectClass c = ObjectClass::kCar) {
  ObjectState p;
  p.cls = c;
  p.x_m = x;
  p.y_m = y;
  p.score = score;
  return p;
}

const GtObject kGtCar1 = gt(1, 1);
const GtObject kGtCar2 = gt(3, 3);
const ObjectState kPredCar1 = pred(1, 1, 1.0);
const ObjectState kPredCar2 = pred(3, 3, 0.7);

double ap2m(const std::vector<std::pair<std::vector<GtObject>, std::vector<ObjectState>>>& frames) {
  CenterDistanceAp ap;
  for (const auto& [g, p] : frames) ap.addFrame(g, p);
  return ap.ap(ObjectClass::kCar, k2m);
}

TEST(CenterDistanceApGolden, PerfectSinglePredictionIsOne) {
  EXPECT_NEAR(ap2m({{{kGtCar1}, {kPredCar1}}}), 1.0, kTol);
}

TEST(CenterDistanceApGolden, HalfTheGroundTruthFoundIsFourNinths) {
  EXPECT_NEAR(ap2m({{{kGtCar1, kGtCar2}, {kPredCar1}}}), 0.4444444444, 1e-10);
  EXPECT_NEAR(ap2m({{{kGtCar1, kGtCar2}, {kPredCar1}}}), 4.0 / 9.0, kTol);
}

TEST(CenterDistanceApGolden, TrailingFalsePositiveIsNotExactlyOne) {
  EXPECT_NEAR(ap2m({{{kGtCar1}, {kPredCar1, kPredCar2}}}), 0.9938271605, 1e-10);
  EXPECT_NEAR(ap2m({{{kGtCar1}, {kPredCar1, kPredCar2}}}), 80.5 / 81.0, kTol);
}

TEST(CenterDistanceApGolden, LeadingFalsePositiveIsOneFifth) {
  EXPECT_NEAR(ap2m({{{kGtCar2}, {kPredCar1, kPredCar2}}}), 0.2, kTol);
}

TEST(CenterDistanceApGolden, TwoFramesOneGroundTruthMissedIsFourNinths) {
  EXPECT_NEAR(ap2m({{{kGtCar1}, {kPredCar1}}, {{kGtCar1}, {}}}), 4.0 / 9.0, kTol);
}

TEST(CenterDistanceApGolden, MeanOverThresholdsWithOffsetPredictionIsThreeQuarters) {
  CenterDistanceAp ap;
  ap.addFrame({gt(0, 0)}, {pred(0.7, 0, 0.9)});
  EXPECT_NEAR(ap.ap(ObjectClass::kCar, 0), 0.0, kTol);  // 0.7 m is not < 0.5 m
  EXPECT_NEAR(ap.ap(ObjectClass::kCar, 1), 1.0, kTol);
  EXPECT_NEAR(ap.classAp(ObjectClass::kCar), 0.75, kTol);
}

TEST(CenterDistanceAp, DistanceEqualToThresholdIsAFalsePositive) {
  EXPECT_NEAR(ap2m({{{gt(0, 0)}, {pred(2.0, 0, 1.0)}}}), 0.0, kTol);
  EXPECT_NEAR(ap2m({{{gt(0, 0)}, {pred(1.999, 0, 1.0)}}}), 1.0, kTol);
}

TEST(CenterDistanceAp, EqualScoresPutTheLaterPredictionFirst) {
  // The later (index 1) far prediction is walked first: FP then TP, as the 0.2 golden case.
  EXPECT_NEAR(ap2m({{{kGtCar1}, {pred(1, 1, 0.5), pred(5, 5, 0.5)}}}), 0.2, kTol);
  EXPECT_NEAR(ap2m({{{kGtCar1}, {pred(5, 5, 0.5), pred(1, 1, 0.5)}}}), 80.5 / 81.0, kTol);
  // Across frames too: the original index runs over all frames.
  EXPECT_NEAR(ap2m({{{kGtCar1}, {pred(1, 1, 0.5)}}, {{}, {pred(9, 9, 0.5)}}}), 0.2, kTol);
}

TEST(CenterDistanceAp, HigherScoreClaimsTheGroundTruth) {
  // Both predictions are within 2 m of the only gt; the higher-scored one is the TP.
  CenterDistanceAp ap;
  ap.addFrame({gt(0, 0)}, {pred(0.1, 0, 0.2), pred(1.5, 0, 0.9)});
  EXPECT_EQ(ap.truePositives(ObjectClass::kCar, k2m), 1u);
  EXPECT_NEAR(ap.ap(ObjectClass::kCar, k2m), 80.5 / 81.0, kTol);  // TP then FP
  EXPECT_NEAR(ap.ap(ObjectClass::kCar, 1), 0.2, kTol);            // at 1 m: FP then TP
}

TEST(CenterDistanceAp, ClassesAreMatchedSeparately) {
  CenterDistanceAp ap;
  ap.addFrame({gt(0, 0, ObjectClass::kPedestrian)}, {pred(0, 0, 1.0, ObjectClass::kCar)});
  EXPECT_EQ(ap.numGt(ObjectClass::kPedestrian), 1u);
  EXPECT_EQ(ap.numPredictions(ObjectClass::kCar), 1u);
  EXPECT_NEAR(ap.classAp(ObjectClass::kPedestrian), 0.0, kTol);
  EXPECT_NEAR(ap.classAp(ObjectClass::kCar), 0.0, kTol);  // npos = 0
  EXPECT_NEAR(ap.meanAp(), 0.0, kTol);
}

TEST(CenterDistanceAp, MapIsTheMeanOverFiveClasses) {
  CenterDistanceAp ap;
  ap.addFrame({gt(0, 0, ObjectClass::kCar), gt(10, 0, ObjectClass::kTwoWheeler)},
              {pred(0, 0, 1.0, ObjectClass::kCar), pred(10, 0, 1.0, ObjectClass::kTwoWheeler)});
  EXPECT_NEAR(ap.meanAp(), 2.0 / 5.0, kTol);
}

TEST(CenterDistanceAp, NonFiniteScoreIsRefused) {
  CenterDistanceAp ap;
  EXPECT_THROW(ap.addFrame({}, {pred(0, 0, std::nan(""))}), std::invalid_argument);
}

TEST(ApFromCurve, PlateauTakesTheLowestPrecisionAndInterpolatesLinearly) {
  // rec repeats at the FP: r = 0.5 takes prec[1] = 0.5 (last index with rec ≤ r).
  const std::vector<double> rec{0.5, 0.5, 1.0}, prec{1.0, 0.5, 2.0 / 3.0};
  double sum = 0.0;
  for (int k = 11; k <= 100; ++k) {
    const double r = k / 100.0;
    double p;
    if (r < 0.5) {
      p = 1.0;
    } else if (k == 50) {
      p = 0.5;
    } else {
      p = 0.5 + (2.0 / 3.0 - 0.5) * (r - 0.5) / 0.5;
    }
    sum += std::max(p - 0.1, 0.0);
  }
  EXPECT_NEAR(apFromCurve(rec, prec), sum / 90.0 / 0.9, kTol);
}

TEST(ApFromCurve, RecallBeyondTheCurveIsZeroAndEmptyIsZero) {
  EXPECT_NEAR(apFromCurve({0.1}, {1.0}), 0.0, kTol);  // only r ≤ 0.1 covered, all dropped
  EXPECT_NEAR(apFromCurve({}, {}), 0.0, kTol);
}

TEST(GreedyCentreMatching, SmallestDistancesFirstOneToOne) {
  // gt0 at 0, gt1 at 1.5; p0 at 0.9 (0.9 from gt0, 0.6 from gt1), p1 at 2.0 (0.5 from gt1).
  const std::vector<GtObject> g{gt(0, 0), gt(1.5, 0)};
  const std::vector<ObjectState> p{pred(0.9, 0, 1), pred(2.0, 0, 1)};
  const auto m = greedyCentreMatching(g, p, 2.0);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].gt, 1u);
  EXPECT_EQ(m[0].pred, 1u);
  EXPECT_NEAR(m[0].distance_m, 0.5, kTol);
  EXPECT_EQ(m[1].gt, 0u);
  EXPECT_EQ(m[1].pred, 0u);
  EXPECT_NEAR(m[1].distance_m, 0.9, kTol);
}

TEST(GreedyCentreMatching, GateIsStrictAndClassAgnostic) {
  const std::vector<GtObject> g{gt(0, 0, ObjectClass::kPedestrian)};
  EXPECT_TRUE(greedyCentreMatching(g, {pred(2.0, 0, 1)}, 2.0).empty());
  EXPECT_EQ(greedyCentreMatching(g, {pred(1.99, 0, 1)}, 2.0).size(), 1u);
}

EvalFrame frame(const std::string& seq, std::int64_t t, std::vector<GtObject> g,
                std::vector<ObjectState> p, double particles) {
  EvalFrame f;
  f.sequence = seq;
  f.timestamp_us = t;
  f.gt = std::move(g);
  f.predictions = std::move(p);
  f.num_particles = particles;
  return f;
}

TEST(Evaluator, TableOnePoolsOverFrames) {
  Evaluator ev;
  GtObject g0 = gt(0, 0);
  g0.vx_mps = 8.0;
  ObjectState p0 = pred(0.3, 0.4, 0.9);  // 0.5 m off
  p0.vx_mps = 7.0;
  p0.vy_mps = 1.0;  // |Δv| = √2
  ObjectState fp = pred(30, 0, 0.5);
  ev.addFrame(frame("sequence_1", 0, {g0}, {p0, fp}, 1000));
  ev.addFrame(frame("sequence_1", 100000, {g0, gt(50, 50)}, {}, 3000));
  const Metrics m = ev.metrics();
  EXPECT_EQ(m.frames, 2);
  EXPECT_EQ(m.sequences, std::vector<std::string>{"sequence_1"});
  EXPECT_NEAR(m.table1.recall, 1.0 / 3.0, kTol);
  EXPECT_NEAR(m.table1.precision, 0.5, kTol);
  EXPECT_NEAR(m.table1.dx_m, 0.5, kTol);
  EXPECT_NEAR(m.table1.dv_mps, std::sqrt(2.0), kTol);
  EXPECT_NEAR(m.table1.mean_particles, 2000.0, kTol);
  EXPECT_EQ(m.table1.num_matched, 1u);
}

TEST(Evaluator, UnknownGroundTruthVelocityIsLeftOutOfDv) {
  Evaluator ev;
  GtObject g0 = gt(0, 0);
  g0.velocity_known = false;
  ObjectState p0 = pred(0, 0, 1);
  p0.vx_mps = 5.0;
  ev.addFrame(frame("s", 0, {g0}, {p0}, 0));
  const Metrics m = ev.metrics();
  EXPECT_NEAR(m.table1.dx_m, 0.0, kTol);
  EXPECT_NEAR(m.table1.dv_mps, 0.0, kTol);
  EXPECT_EQ(m.table1.num_matched_with_velocity, 0u);
}

TEST(Evaluator, TableTwoRecallPrecisionAtTwoMetresPerClassAndPooled) {
  Evaluator ev;
  ev.addFrame(
      frame("a", 0, {gt(0, 0), gt(10, 0), gt(20, 0, ObjectClass::kPedestrian)},
            {pred(0.5, 0, 0.9), pred(40, 0, 0.8), pred(20, 1, 0.7, ObjectClass::kPedestrian),
             pred(20, 0, 0.6, ObjectClass::kTwoWheeler)},
            0));
  ev.addFrame(frame("b", 0, {}, {}, 0));
  const Metrics m = ev.metrics();
  const int car = 0, tw = 2, ped = 3;
  EXPECT_NEAR(m.table2.recall[car], 0.5, kTol);
  EXPECT_NEAR(m.table2.precision[car], 0.5, kTol);
  EXPECT_NEAR(m.table2.recall[ped], 1.0, kTol);
  EXPECT_NEAR(m.table2.precision[ped], 1.0, kTol);
  EXPECT_NEAR(m.table2.recall[tw], 0.0, kTol);     // no two-wheeler gt: 0 by definition
  EXPECT_NEAR(m.table2.precision[tw], 0.0, kTol);  // its prediction is a FP
  EXPECT_NEAR(m.table2.recall_all, 2.0 / 3.0, kTol);
  EXPECT_NEAR(m.table2.precision_all, 2.0 / 4.0, kTol);
  EXPECT_EQ(m.sequences, (std::vector<std::string>{"a", "b"}));
  // Table I is class-agnostic: the two-wheeler prediction at the pedestrian is "matched" there
  // only if the pedestrian prediction is not closer; it is at 1 m vs 0 m → tw takes it.
  EXPECT_EQ(m.table1.num_matched, 2u);
  double mean_ap = 0.0;
  for (double a : m.table2.ap) mean_ap += a / 5.0;
  EXPECT_NEAR(m.table2.map, mean_ap, kTol);
}

TEST(Evaluator, EmptyRunGivesZerosNotNaN) {
  Evaluator ev;
  const Metrics m = ev.metrics();
  EXPECT_EQ(m.frames, 0);
  EXPECT_EQ(m.table1.recall, 0.0);
  EXPECT_EQ(m.table1.dx_m, 0.0);
  EXPECT_EQ(m.table2.map, 0.0);
}

TEST(Evaluator, OperatingPointMustBeAThreshold) {
  EvaluatorConfig c;
  c.operating_point_m = 3.0;
  EXPECT_THROW(Evaluator{c}, std::invalid_argument);
}

TEST(Percentile, MatchesNumpyLinear) {
  EXPECT_NEAR(percentileLinear({1, 2, 3, 4}, 50), 2.5, kTol);
  EXPECT_NEAR(percentileLinear({1, 2, 3, 4}, 99), 3.97, kTol);
  EXPECT_NEAR(percentileLinear({}, 50), 0.0, kTol);
}

TEST(MetricsJson, HasExactlyTheSchemaKeysInOrder) {
  Metrics m;
  m.mode = "hsbof_rs";
  m.sequences = {"sequence_1"};
  m.frames = 412;
  m.table1.recall = 0.95;
  m.table2.ap[0] = 0.5;
  m.input.scans = 7;
  m.input.skipped_decimated = 3;
  const auto j = metricsToJson(m);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"mode", "sequences", "frames", "table1", "table2",
                                            "timing_ms", "input"}));
  std::set<std::string> t1;
  for (auto it = j["table1"].begin(); it != j["table1"].end(); ++it) t1.insert(it.key());
  EXPECT_EQ(t1, (std::set<std::string>{"dx_m", "dv_mps", "recall", "precision", "mean_particles"}));
  std::set<std::string> ap;
  for (auto it = j["table2"]["ap"].begin(); it != j["table2"]["ap"].end(); ++it)
    ap.insert(it.key());
  const std::set<std::string> classes{"car", "large_vehicle", "two_wheeler", "pedestrian",
                                      "pedestrian_group"};
  EXPECT_EQ(ap, classes);
  std::set<std::string> rec;
  for (auto it = j["table2"]["recall"].begin(); it != j["table2"]["recall"].end(); ++it) {
    rec.insert(it.key());
  }
  auto with_all = classes;
  with_all.insert("all");
  EXPECT_EQ(rec, with_all);
  EXPECT_EQ(j["table2"]["precision"].size(), 6u);
  EXPECT_EQ(j["table2"].size(), 4u);
  EXPECT_EQ(j["timing_ms"].size(), 2u);
  EXPECT_TRUE(j["timing_ms"].contains("cycle_median"));
  EXPECT_TRUE(j["timing_ms"].contains("cycle_p99"));
  EXPECT_EQ(j["input"]["scans"], 7);
  EXPECT_EQ(j["input"]["skipped"].size(), 5u);
  EXPECT_EQ(j["input"]["skipped"]["decimated"], 3);
  EXPECT_EQ(j["frames"], 412);
  EXPECT_EQ(j["mode"], "hsbof_rs");
}

TEST(MetricsJson, NeverWritesNaNAndClampsFractions) {
  Metrics m;
  m.table1.dx_m = std::nan("");
  m.table1.recall = 1.5;
  m.table2.precision_all = -0.2;
  m.timing_ms.cycle_p99_ms = std::numeric_limits<double>::infinity();
  const std::string text = metricsToJson(m).dump();
  EXPECT_EQ(text.find("null"), std::string::npos);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  const auto j = metricsToJson(m);
  EXPECT_EQ(j["table1"]["dx_m"], 0.0);
  EXPECT_EQ(j["table1"]["recall"], 1.0);
  EXPECT_EQ(j["table2"]["precision"]["all"], 0.0);
  EXPECT_EQ(j["timing_ms"]["cycle_p99"], 0.0);
}

TEST(MetricsJson, RoundTripsThroughAFile) {
  Evaluator ev;
  ev.addFrame(frame("s", 0, {gt(0, 0)}, {pred(0.2, 0, 0.8)}, 42));
  ev.addCycleTimeMs(1.5);
  Metrics m = ev.metrics();
  m.mode = "radar_centric";
  m.input.detections = 99;
  const std::string path = ::testing::TempDir() + "/metrics_roundtrip.json";
  writeMetricsJson(m, path);
  const Metrics back = readMetricsJson(path);
  EXPECT_EQ(back.mode, "radar_centric");
  EXPECT_EQ(back.frames, 1);
  EXPECT_NEAR(back.table1.dx_m, 0.2, kTol);
  EXPECT_NEAR(back.table1.mean_particles, 42.0, kTol);
  EXPECT_NEAR(back.table2.ap[0], m.table2.ap[0], kTol);
  EXPECT_NEAR(back.timing_ms.cycle_median_ms, 1.5, kTol);
  EXPECT_EQ(back.input.detections, 99u);
}

TEST(Report, ShowsBothRunsAndThePaperNumbers) {
  Metrics a, b;
  a.mode = "radar_centric";
  a.table1.recall = 0.97;
  b.mode = "hsbof_rs";
  b.table1.recall = 0.61;
  ReportContext ctx;
  ctx.grid_description = "100 m × 100 m at 0.2 m";
  const std::string md = renderReportMarkdown({{"", a}, {"", b}}, ctx);
  EXPECT_NE(md.find("| radar_centric | 0.00 | 0.00 | 97.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| hsbof_rs | 0.00 | 0.00 | 61.0 |"), std::string::npos);
  EXPECT_NE(md.find("| crossing vehicle | Ours (paper) | 1.2 | 0.5 | 97.0 | 74.0 | 1889 |"),
            std::string::npos);
  EXPECT_NE(md.find("| crossing pedestrian | HSBOF-RS | 0.67 | 3.02 | 3.2 | 1.0 | 2145 |"),
            std::string::npos);
  EXPECT_NE(md.find("| Ours (paper) | 38.7 | 24.1 | 35.7 | 30.6 | 34.5 | 32.7 |"),
            std::string::npos);
  EXPECT_NE(md.find("0.50 s"), std::string::npos);  // the window is stated
  EXPECT_NE(md.find("2 m gate"), std::string::npos);
  EXPECT_NE(md.find("{0.5, 1, 2, 4} m"), std::string::npos);
  EXPECT_NE(md.find("100 m × 100 m at 0.2 m"), std::string::npos);
}

}  // namespace
}  // namespace rdogm::eval
