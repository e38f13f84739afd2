#pragma once
/// @file
/// A seeded random source whose output is the same on every platform: std::mt19937_64 is fully
/// specified by the standard, but std::uniform_real_distribution and std::normal_distribution are
/// not, so the transforms are written out here.

#include <cmath>
#include <cstdint>
#include <random>

namespace foothold::internal {

/// Deterministic uniform and normal variates from a 64-bit Mersenne Twister.
class DeterministicRandom {
 public:
  explicit DeterministicRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one engine output, times 2^-53 (exact).
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  /// Uniform integer in [0, n); precondition n > 0. Uses the multiply-shift map of 32 high bits,
  /// whose bias (n / 2^32) is negligible for the small n used here.
  std::uint64_t UniformIndex(std::uint64_t n) { return ((engine_() >> 32) * n) >> 32; }

  /// Standard normal N(0, 1) by Marsaglia's polar method. It needs only +, *, / and sqrt
  /// (correctly rounded by IEEE 754) and log, so the variates agree across platforms to the
  /// last bit wherever std::log does.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * Uniform01() - 1.0;
      v = 2.0 * Uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  std::mt19937_64 engine_;
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace foothold::internal
