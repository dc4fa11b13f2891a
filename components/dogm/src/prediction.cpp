#include "rdogm/dogm/prediction.hpp"
#include "rdogm/dogm/probability.hpp"

#include <algorithm>
#include <cmath>

namespace rdogm::dogm {

namespace {
double scaled(double q, double steps) {
  if (q <= 0.0 || steps <= 0.0) return 0.0;
  if (q >= 1.0 - 1e-12) return 1.0;
  if (steps == 1.0) return q;
  if (q < 1e-9) return q * steps;  // first order, exact to 1e-18
  return 1.0 - std::pow(1.0 - q, steps);
}
}  // namespace

OccupancyPrediction::Decay OccupancyPrediction::decay(double dt_s) const {
  Decay k;
  k.steps = std::max(0.0, dt_s) / p_.reference_dt_s;
  k.uf = scaled(p_.free_to_unknown, k.steps);
  k.us = scaled(p_.static_to_unknown, k.steps);
  k.ud = scaled(p_.dynamic_to_unknown, k.steps);
  return k;
}

Matrix4 OccupancyPrediction::transition(const Decay& k, double p_moving, double p_still) const {
  const double pm = std::min(scaled(std::clamp(p_moving, 0.0, 1.0), k.steps), 1.0 - k.us);
  const double ps = std::min(scaled(std::clamp(p_still, 0.0, 1.0), k.steps), 1.0 - k.ud);
  Matrix4 m{};
  // eq. 17 (columns: from U, F, S, D; rows: to U, F, S, D)
  m[kU] = {1.0, k.uf, k.us, k.ud};
  m[kF] = {0.0, 1.0 - k.uf, 0.0, 0.0};
  m[kS] = {0.0, 0.0, 1.0 - k.us - pm, ps};
  m[kD] = {0.0, 0.0, pm, 1.0 - k.ud - ps};
  return m;
}

State4 OccupancyPrediction::apply(const Matrix4& m, const State4& x) {
  State4 y{};
  for (int r = 0; r < 4; ++r) {
    y[r] = m[r][0] * x[0] + m[r][1] * x[1] + m[r][2] * x[2] + m[r][3] * x[3];
  }
  return y;
}

double OccupancyPrediction::movingShare(double p_moving, const State4& x) {
  const double occ = x[kD] + x[kS];
  return occ > 0.0 ? p_moving * x[kD] / occ : p_moving;
}

namespace {
// One particle over dt_s (sq = sqrt(dt_s)).
inline void moveOne(double dt_s, double sq, double pos_noise, double vel_noise, double max_speed,
                    Rng& rng, double& x, double& y, float& vx, float& vy) {
  x += vx * dt_s + pos_noise * sq * rng.approxNormal();
  y += vy * dt_s + pos_noise * sq * rng.approxNormal();
  double nvx = vx + vel_noise * sq * rng.approxNormal();
  double nvy = vy + vel_noise * sq * rng.approxNormal();
  const double sp = fastHypot(nvx, nvy);
  if (sp > max_speed) {
    nvx *= max_speed / sp;
    nvy *= max_speed / sp;
  }
  vx = static_cast<float>(nvx);
  vy = static_cast<float>(nvy);
}
}  // namespace

void moveParticle(double dt_s, double pos_noise, double vel_noise, double max_speed, Rng& rng,
                  double& x, double& y, float& vx, float& vy) {
  if (!(dt_s > 0.0)) return;
  moveOne(dt_s, std::sqrt(dt_s), pos_noise, vel_noise, max_speed, rng, x, y, vx, vy);
}

void moveParticles(double dt_s, double pos_noise, double vel_noise, double max_speed, Rng& rng,
                   std::size_t n, double* x, double* y, float* vx, float* vy) {
  if (!(dt_s > 0.0)) return;
  const double sq = std::sqrt(dt_s);
  Rng r = rng;  // local copy: the generator state stays in registers
  for (std::size_t k = 0; k < n; ++k) {
    moveOne(dt_s, sq, pos_noise, vel_noise, max_speed, r, x[k], y[k], vx[k], vy[k]);
  }
  rng = r;
}

}  // namespace rdogm::dogm
