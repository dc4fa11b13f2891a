// Small probability helpers shared by the filter steps.
#pragma once

#include <cmath>

namespace rdogm::dogm {

constexpr double kPi = 3.14159265358979323846;

/// Eq. 6: Gaussian pdf of the distance between a cell (or particle) and a measurement.
inline double distancePdf(double d_m, double sigma_d_m) {
  const double z = d_m / sigma_d_m;
  return std::exp(-0.5 * z * z) / (sigma_d_m * std::sqrt(2.0 * kPi));
}

/// Standard normal cumulative distribution.
inline double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// Probability that a speed measured as `speed_mps` with Gaussian noise `sigma_mps` exceeds
/// `threshold_mps`: P(v != 0) = Phi((|v| - threshold) / sigma). Smooth, 0.5 at the threshold.
/// Used for P(v_r != 0) (eqs. 8-9) and for the cell velocity in eqs. 14 and 17.
inline double probMoving(double speed_mps, double threshold_mps, double sigma_mps) {
  return normalCdf((std::fabs(speed_mps) - threshold_mps) / sigma_mps);
}

/// f_r of eq. 16: Gaussian pdf of the difference of two range rates.
inline double rangeRatePdf(double diff_mps, double sigma_mps) {
  return distancePdf(diff_mps, sigma_mps);
}

}  // namespace rdogm::dogm

namespace rdogm::dogm {

/// Eq. 16: w_t = f_d(d_p) f_r(r_p) * (1 - f_d(d_p)) (1 - eps) w_{t-1}, written as in the paper
/// (update term times prior term). Only ratios inside a cell matter: the cell's dynamic
/// probability is spread over its particles afterwards (III-B-5).
inline double particleWeightEq16(double f_d, double f_r, double epsilon, double w_prev) {
  return f_d * f_r * (1.0 - f_d) * (1.0 - epsilon) * w_prev;
}

}  // namespace rdogm::dogm

namespace rdogm::dogm {

/// sqrt(x^2 + y^2) without std::hypot's overflow handling (all values here are metres or m/s).
inline double fastHypot(double x, double y) { return std::sqrt(x * x + y * y); }

}  // namespace rdogm::dogm
