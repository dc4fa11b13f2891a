// A steady-state DOGM cycle does not touch the heap: global operator new is replaced by a counting
// one, the filter is warmed up on a multi-radar sequence, reset, and the same sequence replayed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "rdogm/dogm/dogm_filter.hpp"
#include "synthetic_radar.hpp"

namespace {
long g_allocs = 0;
bool g_counting = false;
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
  EXPECT_EQ(g_allocs, 2);  // the vector object and its buffer
  delete v;
}

TEST(DogmAllocation, SteadyStateCycleDoesNotAllocate) {
  const auto seq = sequence();
  DogmFilter f(DogmParams::defaults(), 5);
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
  EXPECT_EQ(g_allocs, 0) << "heap allocations in " << seq.size() << " warm updates";
  EXPECT_EQ(ok, seq.size());
  EXPECT_EQ(f.numParticles(), particles_first);  // the replay is the same run
  EXPECT_GT(f.numParticles(), 0u);
}

}  // namespace
}  // namespace rdogm::dogm
