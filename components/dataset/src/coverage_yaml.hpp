// Internal: the coverage-and-noise section of the dataset readers' config files
// (radarscenes_reader.yaml `coverage_defaults`, nuscenes_reader.yaml `coverage`).
#pragma once

#include "rdogm/common/config.hpp"
#include "rdogm/common/types.hpp"

namespace rdogm::dataset {

/// Reads fov_half_deg, azimuth_std_deg (degrees in the file, radians in `m`), min_range_m,
/// max_range_m, range_std_m and range_rate_std_mps into `m` (absent keys keep its values), then
/// refuses any other key of the section.
inline void readCoverage(config::Section& cov, SensorMount& m) {
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  double fov_deg = m.fov_half_rad / kDegToRad;
  double az_std_deg = m.azimuth_std_rad / kDegToRad;
  cov.get("fov_half_deg", fov_deg);
  cov.get("azimuth_std_deg", az_std_deg);
  m.fov_half_rad = fov_deg * kDegToRad;
  m.azimuth_std_rad = az_std_deg * kDegToRad;
  cov.get("min_range_m", m.min_range_m);
  cov.get("max_range_m", m.max_range_m);
  cov.get("range_std_m", m.range_std_m);
  cov.get("range_rate_std_mps", m.range_rate_std_mps);
  cov.finish();
}

}  // namespace rdogm::dataset
