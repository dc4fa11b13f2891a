// The filter's random numbers: the project's xoshiro256** (same seed, same stream) with cheap
// bell-shaped process noise and Marsaglia normals.
#pragma once

#include <cmath>
#include <cstdint>

#include "rdogm/common/xoshiro.hpp"

namespace rdogm::dogm {

/// xoshiro256** (rdogm/common/xoshiro.hpp) with the distributions the filter draws.
class Rng : public Xoshiro256 {
 public:
  explicit Rng(std::uint64_t seed = 1) : Xoshiro256(seed) {}
  void reseed(std::uint64_t seed) {
    Xoshiro256::reseed(seed);
    has_spare_ = false;
  }
  /// Zero mean, unit variance, bell-shaped (Irwin-Hall sum of four uniforms, |x| <= 3.46):
  /// cheap process noise for the particle prediction.
  double approxNormal() {
    const std::uint64_t r = next();
    constexpr double k = 1.0 / 65536.0;
    // The four 16-bit fields summed as integers (two per 32-bit half, exact) and converted once:
    // the same value as the sum of the four converted fields.
    constexpr std::uint64_t kLanes = 0x0000ffff0000ffffULL;
    const std::uint64_t pair = (r & kLanes) + ((r >> 16) & kLanes);
    const double s = static_cast<double>(static_cast<std::uint32_t>(pair) +
                                         static_cast<std::uint32_t>(pair >> 32));
    return (s * k - 2.0) * 1.7320508075688772;
  }
  /// Standard normal (Marsaglia polar method).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rdogm::dogm
