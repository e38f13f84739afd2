#include "foothold/base/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <set>

namespace foothold {
namespace {

TEST(DeterministicRandom, MatchesTheStandardEngine) {
  // The standard fixes mt19937_64's output: its 10000th value from the default seed 5489.
  DeterministicRandom random(5489u);
  std::mt19937_64 engine(5489u);
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
  // Uniform01 is the top 53 bits of the engine output, exactly.
  std::mt19937_64 reference(5489u);
  for (int k = 0; k < 100; ++k) {
    const double u = random.Uniform01();
    EXPECT_EQ(u, static_cast<double>(reference() >> 11) / 9007199254740992.0);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(DeterministicRandom, NormalHasUnitMoments) {
  DeterministicRandom random(3);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  int within_one_sigma = 0;
  for (int k = 0; k < n; ++k) {
    const double z = random.Normal();
    sum += z;
    sum_sq += z * z;
    within_one_sigma += std::abs(z) <= 1.0;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 1.0, 0.01);
  EXPECT_NEAR(static_cast<double>(within_one_sigma) / n, 0.682689, 0.005);
}

TEST(DeterministicRandom, EveryIndexDrawCoversItsRange) {
  DeterministicRandom random(3);
  std::set<std::uint64_t> exact, multiply_shift, modulo;
  for (int k = 0; k < 1000; ++k) {
    exact.insert(random.UniformIndex(7));
    multiply_shift.insert(random.UniformIndexMultiplyShift32(7));
    modulo.insert(random.UniformIndexModulo(7));
  }
  for (const auto* seen : {&exact, &multiply_shift, &modulo}) {
    EXPECT_EQ(seen->size(), 7u);
    EXPECT_LT(*seen->rbegin(), 7u);
  }
}

TEST(MixSeed, IsSplitMix64) {
  // SplitMix64's first output from the state 0 (its reference implementation's test vector).
  EXPECT_EQ(MixSeed(0, 0), 0xE220A8397B1DCDAFull);
  // Stream s from seed x is the output from the state x + s * 0x9E3779B97F4A7C15.
  EXPECT_EQ(MixSeed(5, 3), MixSeed(5 + 3 * 0x9E3779B97F4A7C15ull, 0));
}

}  // namespace
}  // namespace foothold
