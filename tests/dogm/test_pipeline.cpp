// rdogm::dogm::Pipeline, the one road from a scan to objects (dogm_eval runs process(); dogm_node
// runs update() + gather() on its main thread and finish() on its extraction worker):
// 1. both ways give the same objects for the same scans, also across a filter reset;
// 2. after a filter reset (a forward time jump above time.max_gap_s) the objects are those of a
//    pipeline started at the jump: the tracks (and their ids) start again with the filter;
// 3. a skipped scan (time backwards) changes neither the filter nor the objects;
// 4. dogm_node's output schedule (OutputSchedule): which states a given rate publishes.
// Scans: a simulated crossing car (dogm_sim core, shipped configs), with a 5 s jump at about 5 s.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "rdogm/common/ordered_worker.hpp"
#include "rdogm/dogm/output_schedule.hpp"
#include "rdogm/dogm/pipeline.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm/sim/simulator.hpp"

namespace fs = std::filesystem;
using rdogm::ObjectState;
using rdogm::RadarScanData;
using rdogm::dogm::DogmParams;
using rdogm::dogm::ObjectParams;
using rdogm::dogm::Pipeline;

namespace {

constexpr std::int64_t kJumpUs = 5'000'000;  // above the shipped time.max_gap_s (1 s)

/// The scans of an 8 s simulated crossing car (the four RadarScenes radars), those from about 5 s
/// on shifted by kJumpUs.
const std::vector<RadarScanData>& scansWithJump(std::size_t& jump_index) {
  static std::vector<RadarScanData> scans;
  static std::size_t jump = 0;
  if (scans.empty()) {
    const std::string cfg = std::string(RDOGM_CONFIG_DIR) + "/sim";
    const fs::path dir =
        fs::temp_directory_path() / ("rdogm_pipeline_test_" + std::to_string(::getpid()));
    rdogm::sim::SimOptions o;
    o.sensor_set = "radarscenes";
    o.seed = 3;
    o.duration_s = 8.0;
    rdogm::sim::simulateDataset(rdogm::sim::loadScenarioConfig(cfg + "/crossing_vehicle.yaml"),
                                rdogm::sim::loadSensorsConfig(cfg + "/sensors.yaml"), o,
                                dir.string());
    const auto ds = rdogm::radarscenes::Dataset::open(dir.string());
    auto reader = rdogm::radarscenes::SequenceReader::open(ds, ds.sequenceNames("all").at(0));
    rdogm::radarscenes::ScanRecord rec;
    while (reader.next(rec)) scans.push_back(rec.scan);
    fs::remove_all(dir);
    jump = scans.size() * 5 / 8;  // at about 5 s: the car is tracked from about 3 s
    for (std::size_t k = jump; k < scans.size(); ++k) scans[k].timestamp_us += kJumpUs;
  }
  jump_index = jump;
  return scans;
}

DogmParams shippedParams() {
  return DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml");
}
ObjectParams shippedObjectParams() {
  return ObjectParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/objects.yaml");
}

/// The objects of Pipeline::process for every scan of scansWithJump (what dogm_eval scores),
/// computed once for the tests below.
struct InlineRun {
  std::vector<std::vector<ObjectState>> objects;
  std::vector<char> extract, tracks_reset;
};
const InlineRun& inlineRun();

void expectSameObjects(const std::vector<ObjectState>& a, const std::vector<ObjectState>& b,
                       std::size_t scan) {
  ASSERT_EQ(a.size(), b.size()) << "scan " << scan;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id) << "scan " << scan;
    EXPECT_EQ(a[i].cls, b[i].cls) << "scan " << scan;
    EXPECT_EQ(a[i].x_m, b[i].x_m) << "scan " << scan;
    EXPECT_EQ(a[i].y_m, b[i].y_m) << "scan " << scan;
    EXPECT_EQ(a[i].vx_mps, b[i].vx_mps) << "scan " << scan;
    EXPECT_EQ(a[i].vy_mps, b[i].vy_mps) << "scan " << scan;
    EXPECT_EQ(a[i].age_s, b[i].age_s) << "scan " << scan;
    EXPECT_EQ(a[i].score, b[i].score) << "scan " << scan;
  }
}

const InlineRun& inlineRun() {
  static InlineRun run;
  if (run.objects.empty()) {
    std::size_t jump = 0;
    const auto& scans = scansWithJump(jump);
    Pipeline road(shippedParams(), shippedObjectParams(), 7);
    for (const auto& scan : scans) {
      const auto& outcome = road.process(scan);
      run.objects.push_back(road.objects());
      run.extract.push_back(outcome.extract);
      run.tracks_reset.push_back(outcome.tracks_reset);
    }
  }
  return run;
}

TEST(Pipeline, ExtractionOnAWorkerThreadGivesTheObjectsOfProcessAcrossAReset) {
  std::size_t jump = 0;
  const auto& scans = scansWithJump(jump);
  const InlineRun& inline_road = inlineRun();
  Pipeline split_road(shippedParams(), shippedObjectParams(), 7);

  // The node's way: gather on this thread, finish on the worker, results collected per scan.
  struct Job {
    rdogm::dogm::ExtractionJob extraction;
    std::size_t scan = 0;
  };
  std::vector<std::vector<ObjectState>> split_objects(scans.size());
  std::vector<char> split_done(scans.size(), 0);
  {
    rdogm::OrderedWorker<Job> worker(2, [&](Job& job) {
      split_objects[job.scan] = split_road.finish(job.extraction);
      split_done[job.scan] = 1;
    });
    for (std::size_t k = 0; k < scans.size(); ++k) {
      if (!split_road.update(scans[k]).extract) continue;
      bool waited = false;
      Job& job = worker.acquire(waited);
      split_road.gather(job.extraction);
      job.scan = k;
      worker.submit();
    }
  }  // the worker drains and joins

  std::size_t with_objects = 0, resets = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    ASSERT_TRUE(inline_road.extract[k]) << "scan " << k;
    ASSERT_TRUE(split_done[k]) << "scan " << k;
    if (inline_road.tracks_reset[k]) ++resets;
    EXPECT_EQ(static_cast<bool>(inline_road.tracks_reset[k]), k == jump) << "scan " << k;
    expectSameObjects(inline_road.objects[k], split_objects[k], k);
    if (!inline_road.objects[k].empty()) ++with_objects;
  }
  EXPECT_EQ(resets, 1u);
  // The comparison means something only if the car was found on both sides of the jump.
  EXPECT_GT(with_objects, scans.size() / 4) << "the crossing car was hardly ever reported";
}

TEST(Pipeline, AfterAResetThePipelineGivesTheObjectsOfAFreshOne) {
  std::size_t jump = 0;
  const auto& scans = scansWithJump(jump);
  const InlineRun& road = inlineRun();
  Pipeline fresh(shippedParams(), shippedObjectParams(), 7);
  std::size_t reported_before = 0, reported_after = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (k < jump) {
      reported_before += road.objects[k].size();
      continue;
    }
    // The filter reset gives back the state after construction (same seed) and the tracks start
    // again (ids from 1): from the jump on, the objects are those of a pipeline started there.
    fresh.process(scans[k]);
    reported_after += road.objects[k].size();
    expectSameObjects(road.objects[k], fresh.objects(), k);
  }
  EXPECT_GT(reported_before, 0u) << "no object before the jump";
  EXPECT_GT(reported_after, 0u) << "no object after the jump";
}

TEST(Pipeline, AScanBackInTimeChangesNeitherTheFilterNorTheObjects) {
  std::size_t jump = 0;
  const auto& scans = scansWithJump(jump);
  Pipeline road(shippedParams(), shippedObjectParams(), 7);
  std::size_t k = 0;
  for (; k < jump && road.objects().empty(); ++k) road.process(scans[k]);
  ASSERT_FALSE(road.objects().empty()) << "no object before the jump";
  const std::vector<ObjectState> before = road.objects();
  const std::size_t particles = road.filter().numParticles();
  RadarScanData back = scans[k];
  back.timestamp_us = scans[k - 1].timestamp_us - 100000;
  const auto& outcome = road.process(back);
  EXPECT_EQ(outcome.update.status, rdogm::dogm::UpdateStatus::kSkippedTimeBackwards);
  EXPECT_FALSE(outcome.extract);
  EXPECT_FALSE(outcome.tracks_reset);
  EXPECT_EQ(road.filter().numParticles(), particles);
  expectSameObjects(road.objects(), before, k);
}

}  // namespace

namespace {
/// The stamps of `stamps` that the schedule publishes.
std::vector<std::int64_t> published(double rate_hz, const std::vector<std::int64_t>& stamps,
                                    std::int64_t restart_at = -1) {
  rdogm::dogm::OutputSchedule s(rate_hz);
  std::vector<std::int64_t> out;
  for (std::int64_t t : stamps) {
    if (s.due(t, t == restart_at)) out.push_back(t);
  }
  return out;
}
}  // namespace

TEST(OutputSchedule, PublishesTheFirstScanAtOrAfterEachDueTimeOnAGridOfOnePeriod) {
  // Scans every 12 ms (five radars at ~17 Hz), 20 Hz output: due at 0, 50, 100, 150, ... ms.
  std::vector<std::int64_t> stamps;
  for (int k = 0; k <= 25; ++k) stamps.push_back(1000000 + 12000 * k);
  EXPECT_EQ(published(20.0, stamps), (std::vector<std::int64_t>{1000000, 1060000, 1108000, 1156000,
                                                                1204000, 1252000, 1300000}));
  // 300 ms of scans give 7 states (0, 50, ... 300 ms due): 20 Hz on average, no drift.
  EXPECT_EQ(rdogm::dogm::OutputSchedule(20.0).periodUs(), 50000);
  // Rate 0: every state.
  EXPECT_EQ(published(0.0, stamps), stamps);
  // A scan rate below the output rate: every state.
  const std::vector<std::int64_t> slow{0, 100000, 200000, 300000};
  EXPECT_EQ(published(20.0, slow), slow);
}

TEST(OutputSchedule, AGapOrARestartReanchorsTheGridAtTheNextScan) {
  // 2 Hz bursts of five scans 10 ms apart (nuScenes key frames): the first scan of each burst.
  std::vector<std::int64_t> bursts;
  for (int b = 0; b < 3; ++b) {
    for (int k = 0; k < 5; ++k) bursts.push_back(500000 * b + 10000 * k);
  }
  EXPECT_EQ(published(20.0, bursts), (std::vector<std::int64_t>{0, 500000, 1000000}));
  // A restart (filter reset) publishes at once and anchors there: 30 ms after the last due time.
  const std::vector<std::int64_t> stamps{0, 30000, 50000, 80000, 100000, 130000, 150000};
  EXPECT_EQ(published(20.0, stamps), (std::vector<std::int64_t>{0, 50000, 100000, 150000}));
  EXPECT_EQ(published(20.0, stamps, 30000), (std::vector<std::int64_t>{0, 30000, 80000, 130000}));
}

TEST(OutputSchedule, AStampBeforeTheNextDueTimeIsNotDueEvenWhenItGoesBack) {
  rdogm::dogm::OutputSchedule s(10.0);
  EXPECT_TRUE(s.due(1000000));
  EXPECT_FALSE(s.due(1050000));
  EXPECT_FALSE(s.due(900000));  // back in time (the filter skips such a scan)
  EXPECT_TRUE(s.due(1100000));
}
