// The registration target's nearest-mean queries against a brute-force search over all its means
// (docs/LOCALISATION.md, "Registration").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "foothold/perception/frame_registration.h"

namespace foothold {
namespace {

// A floor (z = 0, 1 m x 1 m) and a 10 cm riser across it (x = 0.5), sampled every 5 mm with
// 2 mm of noise, plus a few scattered points that make no plane.
std::vector<Eigen::Vector3d> FloorAndRiser(std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> anywhere(-0.2, 1.2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) {
      points.emplace_back(0.005 * i, 0.005 * j, noise(rng));
    }
    for (int k = 0; k < 20; ++k) points.emplace_back(0.5 + noise(rng), 0.005 * i, 0.005 * k);
  }
  for (int k = 0; k < 200; ++k) points.emplace_back(anywhere(rng), anywhere(rng), anywhere(rng));
  return points;
}

// The nearest plane within `radius` (strictly), by looking at every one.
const RegistrationTarget::Plane* BruteNearest(const std::vector<RegistrationTarget::Plane>& planes,
                                              const Eigen::Vector3d& p, double radius) {
  const RegistrationTarget::Plane* best = nullptr;
  double best_d2 = radius * radius;
  for (const auto& plane : planes) {
    const double d2 = (plane.mean_W - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = &plane;
    }
  }
  return best;
}

void ExpectNearestIsBruteForce(const RegistrationTarget& target, std::mt19937_64& rng) {
  const std::vector<RegistrationTarget::Plane> planes = target.Planes();
  ASSERT_GT(planes.size(), 1000u);
  std::uniform_real_distribution<double> x(-0.3, 1.3), z(-0.25, 0.35);
  int found = 0, far = 0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector3d p(x(rng), x(rng), z(rng));
    // Radii within one voxel (the 27 voxels decide) and beyond it (the bricks around, or all).
    for (const double radius : {0.005, 0.02, 0.05, 0.15, 0.5, 1e300}) {
      Eigen::Vector3d q, n;
      const bool hit = target.Nearest(p, radius, &q, &n);
      const RegistrationTarget::Plane* expected = BruteNearest(planes, p, radius);
      ASSERT_EQ(hit, expected != nullptr) << p.transpose() << " radius " << radius;
      if (!hit) continue;
      ++found;
      far += (q - p).norm() > 0.02 ? 1 : 0;
      EXPECT_EQ((q - p).squaredNorm(), (expected->mean_W - p).squaredNorm()) << p.transpose();
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    }
  }
  EXPECT_GT(found, 5000);
  EXPECT_GT(far, 1000);  // both ways of answering were used
}

TEST(RegistrationTarget, NearestIsTheBruteForceNearest) {
  std::mt19937_64 rng(7);
  RegistrationTarget target;
  target.Add(FloorAndRiser(rng));
  ExpectNearestIsBruteForce(target, rng);
  // After more points (the normals near them updated) and in a copy.
  std::vector<Eigen::Vector3d> more;
  for (int i = 0; i < 100; ++i) more.emplace_back(1.0 + 0.005 * i, 0.3, 0.0);
  target.Add(more);
  const RegistrationTarget copy = target;
  EXPECT_EQ(copy.size(), target.size());
  ExpectNearestIsBruteForce(copy, rng);
}

TEST(RegistrationTarget, NormalsAreThoseOfTheSurfaces) {
  std::mt19937_64 rng(8);
  RegistrationTarget target;
  target.Add(FloorAndRiser(rng));
  int floor = 0, riser = 0;
  for (const auto& plane : target.Planes()) {
    if (std::abs(plane.mean_W.z()) < 0.004 && std::abs(plane.mean_W.x() - 0.5) > 0.1) {
      EXPECT_GT(std::abs(plane.normal_W.z()), 0.99) << plane.mean_W.transpose();
      ++floor;
    } else if (std::abs(plane.mean_W.x() - 0.5) < 0.004 && plane.mean_W.z() > 0.04) {
      EXPECT_GT(std::abs(plane.normal_W.x()), 0.99) << plane.mean_W.transpose();
      ++riser;
    }
  }
  EXPECT_GT(floor, 1500);
  EXPECT_GT(riser, 50);
}

TEST(RegistrationTarget, FarAndNonFinitePointsAreSkippedAndCounted) {
  RegistrationTarget target;
  target.Add({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2e4, 0, 0),
              Eigen::Vector3d(0, std::nan(""), 0), Eigen::Vector3d(0, 0, -1e5)});
  EXPECT_EQ(target.skipped(), 3u);
  EXPECT_EQ(target.size(), 1u);
  Eigen::Vector3d q, n;
  EXPECT_FALSE(target.Nearest(Eigen::Vector3d(1e9, 0, 0), 1.0, &q, &n));  // off the voxel range
  EXPECT_FALSE(target.Nearest(Eigen::Vector3d(0, 0, 0), std::nan(""), &q, &n));
  EXPECT_FALSE(target.Nearest(Eigen::Vector3d(0, 0, 0), -1.0, &q, &n));
  // A single voxel has no plane: nothing to answer from, at any radius.
  EXPECT_FALSE(target.Nearest(Eigen::Vector3d(0, 0, 0), 1e300, &q, &n));
}

}  // namespace
}  // namespace foothold
