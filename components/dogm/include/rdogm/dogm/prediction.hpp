// Normalisation and occupancy prediction (III-B-5): the state transition of eq. 17, made
// time-aware, and the constant-velocity motion of the particles.
#pragma once

#include <array>
#include <cstddef>

#include "rdogm/dogm/cell_state_model.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm/dogm/rng.hpp"

namespace rdogm::dogm {

using Matrix4 = std::array<std::array<double, 4>, 4>;  ///< rows / columns [U, F, S, D]

class OccupancyPrediction {
 public:
  explicit OccupancyPrediction(const PredictionParams& p) : p_(p) {}
  /// Eq. 17 for a step of dt_s. The paper's entries hold for one reference step; for another dt
  /// every transition probability q becomes 1 - (1 - q)^(dt / reference_dt_s), so two half steps
  /// equal one full step for the decay terms. P(v != 0) and P(v = 0) are limited to the part of
  /// their column that does not go to unknown, which keeps every column summing to 1.
  Matrix4 transition(double dt_s, double p_moving, double p_still) const {
    return transition(decay(dt_s), p_moving, p_still);
  }
  /// The dt-dependent parts of eq. 17, computed once per step.
  struct Decay {
    double steps = 0.0;                   ///< dt / reference_dt
    double uf = 0.0, us = 0.0, ud = 0.0;  ///< free / static / dynamic -> unknown over dt
  };
  Decay decay(double dt_s) const;
  Matrix4 transition(const Decay& k, double p_moving, double p_still) const;
  static State4 apply(const Matrix4& m, const State4& x);
  /// The static -> dynamic entry of eq. 17 for a cell with particles in state x: P(v != 0) of
  /// their mean velocity, weighed by their share D / (D + S) of the cell's occupied mass.
  static double movingShare(double p_moving, const State4& x);

 private:
  PredictionParams p_;
};

/// Constant-velocity motion over dt_s with random-walk process noise (sigma * sqrt(dt)); the
/// speed stays bounded by max_speed_mps.
void moveParticle(double dt_s, double pos_noise_m_per_sqrt_s, double vel_noise_mps_per_sqrt_s,
                  double max_speed_mps, Rng& rng, double& x, double& y, float& vx, float& vy);
/// moveParticle() for particles [0, n) of the arrays, in order (the same random numbers).
void moveParticles(double dt_s, double pos_noise_m_per_sqrt_s, double vel_noise_mps_per_sqrt_s,
                   double max_speed_mps, Rng& rng, std::size_t n, double* x, double* y, float* vx,
                   float* vy);

}  // namespace rdogm::dogm
