#pragma once
/// @file
/// The library's one seeded random source, whose output is the same on every platform:
/// std::mt19937_64 is fully specified by the standard, but std::uniform_real_distribution,
/// std::uniform_int_distribution, std::normal_distribution and std::shuffle are not, so the
/// transforms are written out here.

#include <cmath>
#include <cstdint>
#include <random>

namespace foothold {

/// The SplitMix64 finaliser of seed + 0x9E3779B97F4A7C15 * (stream + 1): turns (seed, stream)
/// pairs into well-separated engine seeds, so that each stream (frame k of a scan, trial i of a
/// walk) draws its own numbers whatever the other streams drew. MixSeed(x, 0) is SplitMix64's
/// first output from the state x.
inline std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Deterministic uniform and normal variates from a 64-bit Mersenne Twister: the values depend
/// only on the seed and the sequence of calls, with every standard library.
class DeterministicRandom {
 public:
  explicit DeterministicRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one engine output, times 2^-53 (exact).
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi): lo + (hi - lo) * Uniform01().
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  /// Uniform integer in [0, n), exactly (no bias): engine outputs at or above the largest
  /// multiple of n below 2^64 are rejected and drawn again, then the output modulo n. The index
  /// draw for new code. Precondition n > 0.
  std::uint64_t UniformIndex(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return x % n;
  }

  /// Integer in [0, n) from the multiply-shift map ((output >> 32) * n) >> 32 of one engine
  /// output's high 32 bits. Biased: an index has floor(2^32 / n) or one more of the 2^32 inputs,
  /// a relative bias of about n / 2^32. Kept because the training terrains (MakeTrainingTerrain),
  /// and so the maps, labels and weights made on them, depend on its values; new code uses
  /// UniformIndex. Precondition 0 < n <= 2^32.
  std::uint64_t UniformIndexMultiplyShift32(std::uint64_t n) {
    return ((engine_() >> 32) * n) >> 32;
  }

  /// Integer in [0, n): one engine output modulo n. Biased (modulo bias): the 2^64 mod n smallest
  /// indices have one more of the 2^64 inputs, a relative bias of about n / 2^64. Kept because the
  /// cross-validation folds (MakeGroupFolds), and so the chosen C and the recorded accuracies,
  /// depend on its values; new code uses UniformIndex. Precondition n > 0.
  std::uint64_t UniformIndexModulo(std::uint64_t n) { return engine_() % n; }

  /// Standard normal N(0, 1) by Marsaglia's polar method. It needs only +, *, / and sqrt
  /// (correctly rounded by IEEE 754) and log, so the variates agree across platforms to the
  /// last bit wherever std::log does. Variates come in pairs: every second call draws nothing.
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

  /// Uniform in [0, 1): one engine output g as a double (rounded to nearest) times 2^-64, and
  /// the largest double below 1 where that rounds to 1. The uniform with which the odometry's
  /// noise (CanonicalNormal) and the Eq. 1 check of `foothold reproduce` were recorded; new code
  /// uses Uniform01, which is exact.
  double Canonical01() {
    const double x = static_cast<double>(engine_()) * 0x1.0p-64;
    return x < 1.0 ? x : std::nextafter(1.0, 0.0);
  }

  /// Uniform in [lo, hi): Canonical01() * (hi - lo) + lo (see Canonical01).
  double CanonicalUniform(double lo, double hi) { return Canonical01() * (hi - lo) + lo; }

 private:
  std::mt19937_64 engine_;
  double spare_{0.0};
  bool has_spare_{false};
};

/// Normal variates N(mean, sigma^2) by Marsaglia's polar method on Canonical01 uniforms, in the
/// order the odometry's noise was recorded with: of a pair (x, y) the call returns y and keeps x
/// for the next call of the same object, so an object made for one use drops its spare with it.
/// Uniforms x, y = 2 u - 1 are redrawn while x^2 + y^2 > 1 or = 0. New code uses
/// DeterministicRandom::Normal.
class CanonicalNormal {
 public:
  /// Draws from `random`, which must outlive this object.
  explicit CanonicalNormal(DeterministicRandom& random) : random_(random) {}

  /// One variate of N(mean, sigma^2): the standard one times sigma, plus mean.
  double operator()(double mean = 0.0, double sigma = 1.0) {
    double value = 0.0;
    if (has_spare_) {
      has_spare_ = false;
      value = spare_;
    } else {
      double x = 0.0, y = 0.0, r2 = 0.0;
      do {
        x = 2.0 * random_.Canonical01() - 1.0;
        y = 2.0 * random_.Canonical01() - 1.0;
        r2 = x * x + y * y;
      } while (r2 > 1.0 || r2 == 0.0);
      const double f = std::sqrt(-2.0 * std::log(r2) / r2);
      spare_ = x * f;
      has_spare_ = true;
      value = y * f;
    }
    return value * sigma + mean;
  }

 private:
  DeterministicRandom& random_;
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace foothold
