// Cheap deterministic random numbers: xoshiro256** seeded by splitmix64 (same seed, same stream).
#pragma once

#include <cmath>
#include <cstdint>

namespace rdogm::dogm {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& s : s_) s = splitmix(z);
    has_spare_ = false;
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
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
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rdogm::dogm
