#pragma once
/// @file
/// The simulator's seeded random source. std::mt19937_64 is fully specified by the standard, but
/// the standard distributions are not, so the uniform and normal transforms are written out here:
/// the same seed gives the same numbers with every standard library.

#include <cmath>
#include <cstdint>
#include <random>

namespace foothold::internal {

/// SplitMix64 finaliser: turns (seed, stream) pairs into well-separated engine seeds, so frame k
/// of a scan has its own stream that does not depend on how many numbers frame k-1 drew.
inline std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Deterministic uniform and normal variates from a 64-bit Mersenne Twister.
class SimRandom {
 public:
  explicit SimRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one engine output times 2^-53 (exact).
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Standard normal N(0, 1) by Marsaglia's polar method (only +, *, /, sqrt and log).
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
