// Soak: the DOGM core over many cycles of the simulated urban scenario, replayed with
// timestamps shifted forward so time keeps increasing. Resident memory must be flat after warm-up
// and the particle count bounded by its cap. One cycle = one radar scan (DogmFilter::update) plus
// the snapshot the node publishes.
//
// RDOGM_SOAK_CYCLES overrides the number of cycles (default below, sized for about a minute on
// the 2-core CI machine, about 6 ms per cycle; the 20 000: RDOGM_SOAK_CYCLES=20000).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "../common/process.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kDefaultCycles = 6000;
// Below the unconstrained steady state of this scenario (about 36 000 particles measured), so the
// cap binds and births are refused during the whole soak.
constexpr std::uint32_t kParticleCap = 20000;
constexpr std::size_t kWarmupCycles = 2000;
constexpr double kMaxRssGrowthMb = 4.0;

double rssMb() {
  std::ifstream in("/proc/self/statm");
  long size_pages = 0, resident_pages = 0;
  in >> size_pages >> resident_pages;
  return static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

std::size_t cycles() {
  const char* e = std::getenv("RDOGM_SOAK_CYCLES");
  if (e == nullptr) return kDefaultCycles;
  return static_cast<std::size_t>(std::max(2 * kWarmupCycles, std::stoul(e)));
}

/// Empty when every cell's four probabilities are in [0, 1] and sum to 1.
std::string snapshotProblem(const rdogm::GridSnapshot& g) {
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  if (g.p_unknown.size() != n || g.p_free.size() != n || g.p_static.size() != n ||
      g.p_dynamic.size() != n) {
    return "snapshot size";
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float p[4] = {g.p_unknown[i], g.p_free[i], g.p_static[i], g.p_dynamic[i]};
    double sum = 0.0;
    for (float v : p) {
      if (!(v >= 0.0f && v <= 1.0f)) return "cell " + std::to_string(i) + " out of range";
      sum += v;
    }
    if (std::fabs(sum - 1.0) > 1e-3)
      return "cell " + std::to_string(i) + " sums to " + std::to_string(sum);
  }
  return "";
}

TEST(Soak, UrbanScenarioReplayedKeepsResidentMemoryFlatAndParticlesCapped) {
  const fs::path dir = rdogm::test::makeTempDir("rdogm_soak");
  const fs::path ds = dir / "urban";
  {
    const pid_t pid = rdogm::test::spawnProcess(
        {std::string(RDOGM_BIN_DIR) + "/dogm_sim", "--scenario", "urban", "--out", ds.string()},
        dir / "sim.log");
    ASSERT_EQ(rdogm::test::waitProcess(pid, std::chrono::seconds(120)), 0)
        << rdogm::test::readFile(dir / "sim.log");
  }
  std::vector<rdogm::RadarScanData> scans;
  {
    const auto dataset = rdogm::radarscenes::Dataset::open(ds.string());
    auto reader = rdogm::radarscenes::SequenceReader::open(dataset, "sequence_1");
    rdogm::radarscenes::ScanRecord rec;
    while (reader.next(rec)) scans.push_back(rec.scan);
  }
  fs::remove_all(dir);
  ASSERT_GT(scans.size(), 1000u);
  const std::int64_t period_us = 100000;
  const std::int64_t pass_us = scans.back().timestamp_us - scans.front().timestamp_us + period_us;

  rdogm::dogm::DogmParams params =
      rdogm::dogm::DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml");
  params.particles.max_particles = kParticleCap;
  rdogm::dogm::DogmFilter filter(params, 7);
  rdogm::GridSnapshot snap;
  rdogm::RadarScanData scan;
  const std::size_t n = cycles();
  std::map<rdogm::dogm::UpdateStatus, std::size_t> statuses;
  std::size_t max_particles = 0, births_refused = 0;
  double rss_warm = 0.0, rss_max_after_warm = 0.0;
  std::string problem;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t pass = k / scans.size();
    scan = scans[k % scans.size()];
    scan.timestamp_us += static_cast<std::int64_t>(pass) * pass_us;
    const rdogm::dogm::UpdateResult r = filter.update(scan);
    ++statuses[r.status];
    max_particles = std::max(max_particles, r.num_particles);
    births_refused += r.births_refused;
    filter.snapshot(snap);
    if (problem.empty() && k % 500 == 0) problem = snapshotProblem(snap);
    if (k + 1 == kWarmupCycles) rss_warm = rssMb();
    if (k + 1 > kWarmupCycles && (k + 1) % 100 == 0) {
      rss_max_after_warm = std::max(rss_max_after_warm, rssMb());
    }
  }
  const double rss_end = rssMb();
  rss_max_after_warm = std::max(rss_max_after_warm, rss_end);
  std::cout << "soak: " << n << " cycles (" << scans.size() << " scans per pass, "
            << static_cast<double>(n) / static_cast<double>(scans.size()) << " passes), RSS "
            << rss_warm << " MB after " << kWarmupCycles << " cycles, max " << rss_max_after_warm
            << " MB after, " << rss_end << " MB at the end; max particles " << max_particles
            << " (cap " << params.particles.max_particles << "), births refused " << births_refused
            << "\n";
  for (const auto& [s, count] : statuses) {
    std::cout << "  " << rdogm::dogm::statusName(s) << ": " << count << "\n";
  }

  EXPECT_EQ(problem, "");
  EXPECT_EQ(snapshotProblem(snap), "");
  EXPECT_LE(max_particles, params.particles.max_particles);
  EXPECT_GT(births_refused, 0u) << "the cap was meant to bind";
  EXPECT_GT(max_particles, kParticleCap / 2) << "the urban scenario keeps many particles alive";
  EXPECT_EQ(statuses[rdogm::dogm::UpdateStatus::kSkippedTimeBackwards], 0u);
  EXPECT_EQ(statuses[rdogm::dogm::UpdateStatus::kSkippedInvalid], 0u);
  EXPECT_EQ(statuses[rdogm::dogm::UpdateStatus::kResetTimeJump], 0u);
  EXPECT_EQ(filter.lastTimestampUs(), scan.timestamp_us);
  EXPECT_LE(rss_max_after_warm - rss_warm, kMaxRssGrowthMb)
      << "resident memory grew after warm-up: " << rss_warm << " -> " << rss_max_after_warm
      << " MB";
}

}  // namespace
