// A steady-state DOGM cycle does not touch the heap: global operator new is replaced by a
// counting one, the filter is warmed up on a multi-radar sequence, reset, and the same sequence
// replayed - in both modes (radar-centric with the Radar-FOV ISM, HSBOF-RS with ray casting), on
// a three-radar sequence and on the dogm_bench scene.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "bench_scene.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "synthetic_radar.hpp"

// The replacements pair operator new with malloc and operator delete with free by design.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
// atomic: with compute.threads 2 the prediction thread's allocations are counted too
std::atomic<long> g_allocs{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace rdogm::dogm {
namespace {

using testing::append;
using testing::ego;
using testing::frontRadar;
using testing::scan;
using testing::segment;

std::vector<RadarScanData> sequence() {
  std::vector<RadarScanData> out;
  const SensorMount ms[3] = {frontRadar(1, 0.0), frontRadar(2, 1.0), frontRadar(3, -1.0)};
  for (int k = 0; k < 120; ++k) {
    const std::int64_t t = k * 20000;
    const double ts = t * 1e-6;
    const SensorMount& m = ms[k % 3];
    const EgoState e = ego(4.0 * ts, 0.2 * ts, 0.2 * ts);
    auto d = segment(e, m, 35.0, -20.0, 35.0, 20.0, 0.3);
    append(d, segment(e, m, -10.0, 14.0, 50.0, 14.0, 0.3));
    const double cy = -8.0 + 7.0 * ts;
    append(d, segment(e, m, 18.0, cy - 2.0, 18.0, cy + 2.0, 0.25, 0.0, 7.0));
    out.push_back(scan(t, m, e, d));
  }
  return out;
}

TEST(DogmAllocation, CounterSeesAllocations) {
  g_allocs = 0;
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(100);
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 2);  // the vector object and its buffer
  delete v;
}

// Warm-up over the sequence (capacities grow), reset, replay: the replay is the same run, so it
// needs no new capacity and must not touch the heap at all, snapshots included.
void expectNoAllocationOnReplay(const DogmParams& params, const std::vector<RadarScanData>& seq) {
  DogmFilter f(params, 5);
  GridSnapshot snap;
  for (const auto& s : seq) {
    f.update(s);
    f.snapshot(snap);
  }
  const std::size_t particles_first = f.numParticles();
  f.reset();
  std::size_t ok = 0;
  g_allocs = 0;
  g_counting = true;
  for (const auto& s : seq) {
    ok += f.update(s).status == UpdateStatus::kOk;
    f.snapshot(snap);
  }
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 0) << "heap allocations in " << seq.size() << " warm updates";
  EXPECT_EQ(ok, seq.size());
  EXPECT_EQ(f.numParticles(), particles_first);  // the replay is the same run
}

class DogmAllocationMode : public ::testing::TestWithParam<Mode> {
 protected:
  // The shipped config (what users run: the occupied hold, the Dynablox neighbour rule and the
  // range-rate fit of the births are on there, off in defaults()), in either mode.
  DogmParams params() const {
    DogmParams p = DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml");
    p.applyMode(GetParam());
    return p;
  }
};

TEST_P(DogmAllocationMode, SteadyStateCycleDoesNotAllocate) {
  DogmFilter probe(params(), 5);
  for (const auto& s : sequence()) probe.update(s);
  EXPECT_GT(probe.numParticles(), 0u);  // particles are part of what is checked
  expectNoAllocationOnReplay(params(), sequence());
}

// The dogm_bench scene: five radars at staggered times, ego driving and turning, walls, moving
// targets; 60 cycles of five scans, the paper's grid.
TEST_P(DogmAllocationMode, BenchSceneCyclesDoNotAllocate) {
  bench::Scene scene(2, 1000);
  std::vector<RadarScanData> seq;
  for (long k = 0; k < 5 * 60; ++k) seq.push_back(scene.scan(k));
  expectNoAllocationOnReplay(params(), seq);
}

// compute.threads 2: the hand-over to the prediction thread allocates nothing either.
TEST_P(DogmAllocationMode, TwoThreadsBenchSceneCyclesDoNotAllocate) {
  bench::Scene scene(2, 1000);
  std::vector<RadarScanData> seq;
  for (long k = 0; k < 5 * 30; ++k) seq.push_back(scene.scan(k));
  DogmParams p = params();
  p.compute.threads = 2;
  expectNoAllocationOnReplay(p, seq);
}

INSTANTIATE_TEST_SUITE_P(BothModes, DogmAllocationMode,
                         ::testing::Values(Mode::kRadarCentric, Mode::kHsbofRs),
                         [](const ::testing::TestParamInfo<Mode>& i) {
                           return std::string(modeName(i.param)) == "hsbof_rs" ? "HsbofRs"
                                                                               : "RadarCentric";
                         });

}  // namespace
}  // namespace rdogm::dogm
