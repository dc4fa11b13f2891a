// The simulator's random numbers: the project's xoshiro256** with Box–Muller normals, Poisson
// counts and hex ids. Identical sequences on every platform, so the same seed gives byte-identical
// datasets.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "rdogm/common/xoshiro.hpp"

namespace rdogm::sim {

/// xoshiro256** (rdogm/common/xoshiro.hpp) with the distributions the simulator draws.
class Rng : public Xoshiro256 {
 public:
  explicit Rng(std::uint64_t seed) : Xoshiro256(seed) {}
  /// Standard normal (Box–Muller).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  double normal(double mean, double std) { return mean + std * normal(); }
  bool bernoulli(double p) { return uniform() < p; }
  /// Poisson (Knuth; normal approximation above a mean of 30).
  int poisson(double mean) {
    if (mean <= 0.0) return 0;
    if (mean > 30.0) {
      const double v = std::round(normal(mean, std::sqrt(mean)));
      return v < 0.0 ? 0 : static_cast<int>(v);
    }
    const double limit = std::exp(-mean);
    int k = 0;
    double p = uniform();
    while (p > limit) {
      ++k;
      p *= uniform();
    }
    return k;
  }
  /// 32 lower-case hex characters (uuid / track_id style).
  std::string hex32() {
    static const char* digits = "0123456789abcdef";
    std::string s(32, '0');
    for (int half = 0; half < 2; ++half) {
      std::uint64_t v = next();
      for (int i = 0; i < 16; ++i) {
        s[static_cast<std::size_t>(half * 16 + i)] = digits[v & 0xf];
        v >>= 4;
      }
    }
    return s;
  }

 private:
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rdogm::sim
