// Frame transforms and ego-motion compensation of the RadarScenes layout (official formulas).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rdogm/common/frames.hpp"
#include "rdogm/common/types.hpp"

namespace rdogm::radarscenes {

/// One row of /odometry: ego pose (rear-axle centre) in the sequence frame and its velocities.
struct OdometrySample {
  std::int64_t timestamp_us = 0;
  double x_seq_m = 0.0;
  double y_seq_m = 0.0;
  double yaw_seq_rad = 0.0;
  double vx_mps = 0.0;  ///< longitudinal ego speed
  double yaw_rate_rps = 0.0;
};

/// Sensor → car: x_cc = mx + r·cos(az + yaw), y_cc = my + r·sin(az + yaw).
void sensorToCar(const SensorMount& mount, double range_m, double azimuth_sc_rad, double& x_cc_m,
                 double& y_cc_m);

// Car → sequence (the inverse of the official sequence → car transform) at the ego pose is
// rdogm::vehicleToWorld (rdogm/common/frames.hpp); angles wrap with rdogm::wrapPi.

/// Sequence → car (official): x_cc = c·(X − x) + s·(Y − y), y_cc = −s·(X − x) + c·(Y − y).
void sequenceToCar(const EgoState& ego, double x_seq_m, double y_seq_m, double& x_cc_m,
                   double& y_cc_m);

/// Ego-motion compensated radial speed (format notes):
/// vr_compensated = vr + (vx − ω·my)·cos(az_car) + ω·mx·sin(az_car), az_car = azimuth_sc + yaw.
double compensateRangeRate(const SensorMount& mount, const EgoState& ego, double vr_mps,
                           double azimuth_sc_rad);

/// Inverse of compensateRangeRate: the raw radial speed that yields `vr_compensated_mps`.
double uncompensateRangeRate(const SensorMount& mount, const EgoState& ego,
                             double vr_compensated_mps, double azimuth_sc_rad);

/// Ego state at `timestamp_us`, linearly interpolated between the bracketing samples (yaw along the
/// shorter arc, result wrapped); held constant outside the covered interval. `odometry` must be
/// non-empty and strictly increasing in time.
EgoState interpolateEgo(const std::vector<OdometrySample>& odometry, std::int64_t timestamp_us);

/// Index of the sample closest in time to `timestamp_us` (the earlier one on a tie).
std::size_t closestOdometryIndex(const std::vector<OdometrySample>& odometry,
                                 std::int64_t timestamp_us);

}  // namespace rdogm::radarscenes
