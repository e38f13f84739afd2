// The registration target's nearest-mean queries against a brute-force search over all its means,
// and its planes against a recomputation (docs/LOCALISATION.md, "Registration").
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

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

// The planes of `points` added in order to a target with `options`, by brute force: every voxel
// mean whose means within normal_radius_m form a plane, with the unit normal of their PCA.
std::vector<RegistrationTarget::Plane> BrutePlanes(const std::vector<Eigen::Vector3d>& points,
                                                   const RegistrationOptions& options) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> voxels;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d c = (p / options.voxel_m).array().floor();
    auto& [sum, count] =
        voxels[{static_cast<long>(c.x()), static_cast<long>(c.y()), static_cast<long>(c.z())}];
    if (count == 0) sum.setZero();
    sum += p;
    ++count;
  }
  std::vector<Eigen::Vector3d> means;
  for (const auto& [key, v] : voxels) means.push_back(v.first / v.second);
  const double r2 = options.normal_radius_m * options.normal_radius_m;
  std::vector<RegistrationTarget::Plane> out;
  for (const Eigen::Vector3d& m : means) {
    std::vector<Eigen::Vector3d> disc;
    for (const Eigen::Vector3d& q : means) {
      if ((q - m).squaredNorm() <= r2) disc.push_back(q);
    }
    if (disc.size() < 3) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& q : disc) centre += q;
    centre /= static_cast<double>(disc.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& q : disc) scatter += (q - centre) * (q - centre).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    const Eigen::Vector3d l = eig.eigenvalues();
    if (!(l(1) > 1e-9 * std::max(l(2), 1e-12))) continue;
    if (l(0) > options.max_surface_variation * l.sum()) continue;
    out.push_back({m, eig.eigenvectors().col(0)});
  }
  return out;
}

// After points are added to a target whose normals were computed, its planes are those of all
// its points, for the default disc and for discs that reach beyond the bricks around a voxel.
TEST(RegistrationTarget, PlanesAfterAnAddAreThoseOfARecomputation) {
  for (const auto& [voxel, radius] : {std::pair{0.02, 0.05}, {0.01, 0.05}, {0.02, 0.15}}) {
    RegistrationOptions options;
    options.voxel_m = voxel;
    options.normal_radius_m = radius;
    std::mt19937_64 rng(3);
    std::vector<Eigen::Vector3d> points = FloorAndRiser(rng);
    const std::vector<Eigen::Vector3d> first(points.begin(), points.begin() + 20000);
    std::vector<Eigen::Vector3d> second(points.begin() + 20000, points.end());
    for (int k = 0; k < 2000; ++k)
      second.emplace_back(0.7 + 0.0013 * (k % 40), 0.3 + 0.0013 * (k / 40), 0.01);
    points.insert(points.end(), second.end() - 2000, second.end());
    RegistrationTarget target(options);
    target.Add(first);
    ASSERT_GT(target.Planes().size(), 100u);  // every normal computed
    target.Add(second);                       // some of them changed
    std::vector<RegistrationTarget::Plane> planes = target.Planes();
    const std::vector<RegistrationTarget::Plane> expected = BrutePlanes(points, options);
    ASSERT_EQ(planes.size(), expected.size()) << voxel << " m voxels, " << radius << " m disc";
    const auto by_mean = [](const RegistrationTarget::Plane& a,
                            const RegistrationTarget::Plane& b) {
      return std::lexicographical_compare(a.mean_W.data(), a.mean_W.data() + 3, b.mean_W.data(),
                                          b.mean_W.data() + 3);
    };
    std::sort(planes.begin(), planes.end(), by_mean);
    std::vector<RegistrationTarget::Plane> sorted = expected;
    std::sort(sorted.begin(), sorted.end(), by_mean);
    for (std::size_t k = 0; k < planes.size(); ++k) {
      ASSERT_EQ(planes[k].mean_W, sorted[k].mean_W);
      EXPECT_NEAR(std::abs(planes[k].normal_W.dot(sorted[k].normal_W)), 1.0, 1e-9);
    }
  }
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
