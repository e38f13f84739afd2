#pragma once
// Test helper: labelled groups whose order comes from a known linear cost.

#include <cmath>
#include <random>
#include <vector>

#include "foothold/learning/label_group.h"
#include "foothold/planning/cost_weights.h"

namespace foothold::test {

// A random feature vector with the scales of real features (docs/FEATURES.md): curvature ~0.01,
// angles in degrees near 0 (slope) or 90 (concavity, uphill), positions ~0.1 m.
template <typename Rng>
WeightVector RandomFeatures(Rng& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  WeightVector xi(kFeatureCount);
  for (int r = 0; r < 2; ++r) {              // 2 cm then 5 cm
    xi(4 * r + 0) = 0.03 * u01(rng);         // curvature
    xi(4 * r + 1) = 25.0 * u01(rng);         // slope [deg]
    xi(4 * r + 2) = 90.0 + 8.0 * n01(rng);   // concavity [deg]
    xi(4 * r + 3) = 90.0 + 15.0 * n01(rng);  // uphill [deg]
  }
  const double y = -0.10 + 0.20 * u01(rng);  // lateral [m]
  const double x = -0.05 + 0.20 * u01(rng);  // forward [m]
  xi(8) = std::hypot(x, y);
  xi(9) = y;
  xi(10) = x;
  return xi;
}

// A true cost in raw units in which every feature matters about equally after standardisation.
inline WeightVector TrueWeights() {
  WeightVector w(kFeatureCount);
  w << 40.0, 0.05, -0.12, 0.06, 30.0, 0.04, -0.1, -0.05, 15.0, -6.0, -4.0;
  return w;
}

// `count` groups of `leg` ordered by w . xi + N(0, noise) (lower is better).
inline std::vector<LabelGroup> MakeGroups(int count, Leg leg, const WeightVector& w, double noise,
                                          unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<LabelGroup> groups;
  for (int g = 0; g < count; ++g) {
    LabelGroup group;
    group.leg = leg;
    std::array<double, 4> cost{};
    for (int c = 0; c < 4; ++c) {
      group.features[c] = RandomFeatures(rng);
      cost[c] = w.dot(group.features[c]) + noise * n01(rng);
    }
    group.order = {0, 1, 2, 3};
    std::sort(group.order.begin(), group.order.end(),
              [&](int a, int b) { return cost[a] < cost[b]; });
    groups.push_back(group);
  }
  return groups;
}

// Cosine of the angle between two vectors.
inline double Cosine(const WeightVector& a, const WeightVector& b) {
  return a.dot(b) / (a.norm() * b.norm());
}

}  // namespace foothold::test
