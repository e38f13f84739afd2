#pragma once
/// @file
/// The walking experiment's seeded random source: std::mt19937_64 (fully specified by the
/// standard) with a written-out uniform transform, so that a seed gives the same step placements
/// with every standard library, and SplitMix64 to derive independent streams.

#include <cstdint>
#include <random>

namespace foothold::internal {

/// SplitMix64 finaliser of (seed, stream): well-separated seeds for independent streams.
inline std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Deterministic uniform variates.
class WalkRandom {
 public:
  explicit WalkRandom(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one engine output times 2^-53 (exact).
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace foothold::internal
