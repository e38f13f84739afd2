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

// The recorded draws (the odometry's noise, reproduce's Eq. 1 check) are the uniform g * 2^-64 and
// the polar method returning the second variate of a pair first: written out, they give the same
// doubles as the standard library these records were made with, and the same doubles on every
// platform.
TEST(DeterministicRandom, CanonicalDrawsAreTheRecordedOnes) {
  DeterministicRandom random(7);
  std::mt19937_64 engine(7);
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t g = engine();
    const double expected = static_cast<double>(g) / 18446744073709551616.0;  // g / 2^64
    EXPECT_EQ(random.Canonical01(), expected < 1.0 ? expected : std::nextafter(1.0, 0.0));
  }
  DeterministicRandom a(11), b(11);
  const double u = a.CanonicalUniform(-42.6426, 31.0461);
  EXPECT_EQ(u, b.Canonical01() * (31.0461 - -42.6426) + -42.6426);
  EXPECT_GE(u, -42.6426);
  EXPECT_LT(u, 31.0461);
#if defined(__GLIBCXX__)
  // The standard library the records were made with draws exactly these.
  DeterministicRandom mine(21);
  std::mt19937_64 theirs(21);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(mine.CanonicalUniform(14.1359, 120.3034),
              std::uniform_real_distribution<double>(14.1359, 120.3034)(theirs));
  }
  for (int use = 0; use < 200; ++use) {  // a distribution object per use, as the odometry's
    CanonicalNormal n(mine);
    std::normal_distribution<double> m(0.0, 1.0);
    for (int k = 0; k < 1 + use % 4; ++k) EXPECT_EQ(n(), m(theirs));
  }
#endif
}

TEST(CanonicalNormal, IsStandardNormal) {
  DeterministicRandom random(5);
  CanonicalNormal n(random);
  const int count = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < count; ++k) {
    const double x = n(2.0, 0.5);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / count;
  EXPECT_NEAR(mean, 2.0, 4.0 * 0.5 / std::sqrt(count));
  EXPECT_NEAR(std::sqrt(sum_sq / count - mean * mean), 0.5, 0.005);
}

TEST(MixSeed, IsSplitMix64) {
  // SplitMix64's first output from the state 0 (its reference implementation's test vector).
  EXPECT_EQ(MixSeed(0, 0), 0xE220A8397B1DCDAFull);
  // Stream s from seed x is the output from the state x + s * 0x9E3779B97F4A7C15.
  EXPECT_EQ(MixSeed(5, 3), MixSeed(5 + 3 * 0x9E3779B97F4A7C15ull, 0));
}

}  // namespace
}  // namespace foothold
