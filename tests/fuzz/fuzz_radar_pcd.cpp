// libFuzzer target: the nuScenes radar PCD parser (components/dataset radar_pcd). The input is one
// whole .pcd file, parsed from the fuzzer's buffer (no copy, so ASan sees any read past its end)
// with the devkit's default filter and with none. Contract: a FormatError (one line) or success
// with consistent counters (points = kept + nonfinite + dropped_*, every delivered point finite
// and allowed by the filter, both parses agreeing); no other exception, no crash, no sanitizer
// report.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "rdogm/dataset/radar_pcd.hpp"
#include "rdogm/radarscenes/format_error.hpp"

namespace {

namespace ds = rdogm::dataset;

// Not fuzz_util.hpp's: that header brings Fast DDS, which this parser target does not link.
[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

bool contains(const std::vector<int>& set, int v) {
  return std::find(set.begin(), set.end(), v) != set.end();
}

void checkResult(const ds::RadarPcd& pcd, const ds::RadarPcdFilter& filter) {
  const ds::RadarPcdStats& s = pcd.stats;
  if (s.kept != pcd.points.size()) finding("kept differs from the points delivered");
  if (s.kept + s.nonfinite + s.dropped_invalid_state + s.dropped_dyn_prop + s.dropped_ambig_state !=
      s.points) {
    finding("counters do not add up to POINTS: " + s.summary());
  }
  if (s.padding_bytes >= ds::kRadarPcdMaxPaddingBytes) finding("too much padding accepted");
  for (const ds::RadarPcdPoint& p : pcd.points) {
    const double v[] = {p.x_m,    p.y_m,         p.z_m,         p.vx_mps,
                        p.vy_mps, p.vx_comp_mps, p.vy_comp_mps, p.rcs_dbsm};
    for (double x : v) {
      if (!std::isfinite(x)) finding("a non-finite value was delivered");
    }
    if (!filter.enabled) continue;
    if (pcd.has_invalid_state && !contains(filter.invalid_states, p.invalid_state))
      finding("a point with invalid_state " + std::to_string(p.invalid_state) + " passed");
    if (pcd.has_dyn_prop && (p.dyn_prop < filter.dyn_prop_min || p.dyn_prop > filter.dyn_prop_max))
      finding("a point with dyn_prop " + std::to_string(p.dyn_prop) + " passed the filter");
    if (pcd.has_ambig_state && !contains(filter.ambig_states, p.ambig_state))
      finding("a point with ambig_state " + std::to_string(p.ambig_state) + " passed");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const ds::RadarPcdFilter devkit;
  const ds::RadarPcdFilter none = ds::RadarPcdFilter::none();
  ds::RadarPcd filtered;
  try {
    filtered = ds::parseRadarPcd(bytes, "<fuzz input>", devkit);
  } catch (const rdogm::radarscenes::FormatError& e) {
    const std::string what = e.what();
    if (what.find('\n') != std::string::npos) finding("a FormatError of several lines: " + what);
    return 0;
  }
  checkResult(filtered, devkit);
  ds::RadarPcd all;
  try {
    all = ds::parseRadarPcd(bytes, "<fuzz input>", none);
  } catch (const rdogm::radarscenes::FormatError& e) {
    finding(std::string("refused without the filter only: ") + e.what());
  }
  checkResult(all, none);
  if (all.stats.points != filtered.stats.points ||
      all.stats.nonfinite != filtered.stats.nonfinite ||
      all.stats.kept != filtered.stats.kept + filtered.stats.dropped_invalid_state +
                            filtered.stats.dropped_dyn_prop + filtered.stats.dropped_ambig_state) {
    finding("the filtered and unfiltered parses disagree");
  }
  return 0;
}
