#pragma once
// Point clouds and comparisons shared by the features tests.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "foothold/io/point_cloud.h"
#include "foothold/perception/feature_map.h"

namespace foothold::test {

/// z = height(x, y) sampled on a regular lattice of `per_side` x `per_side` points per cell of
/// side `res`, placed symmetrically about each cell centre, over [x0, x0 + nx res) x
/// [y0, y0 + ny res). Build the map with MapOptions::origin = (x0, y0) so that the lattice cells
/// are the map's cells (the cloud's own minimum lies inside the first cell).
inline PointCloud LatticeCloud(const std::function<double(double, double)>& height, double x0,
                               double y0, int nx, int ny, double res, int per_side = 2) {
  PointCloud cloud;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      for (int b = 0; b < per_side; ++b) {
        for (int a = 0; a < per_side; ++a) {
          const double x = x0 + (i + (a + 0.5) / per_side) * res;
          const double y = y0 + (j + (b + 0.5) / per_side) * res;
          cloud.points.emplace_back(x, y, height(x, y));
        }
      }
    }
  }
  return cloud;
}

/// Random rough ground: a seeded sum of Gaussian bumps plus Gaussian noise, `per_cell` uniformly
/// jittered points per 1 cm^2 on average over [x0, x0 + w] x [y0, y0 + h].
inline PointCloud RoughCloud(std::uint64_t seed, double x0, double y0, double w, double h,
                             double points_per_m2 = 40000.0, double noise_m = 0.002) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  struct Bump {
    double x, y, s, a;
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < 40; ++k) {
    bumps.push_back({x0 + w * u(rng), y0 + h * u(rng), 0.03 + 0.2 * u(rng), 0.08 * (u(rng) - 0.5)});
  }
  const auto n = static_cast<std::size_t>(points_per_m2 * w * h);
  PointCloud cloud;
  cloud.points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = x0 + w * u(rng);
    const double y = y0 + h * u(rng);
    double z = 0.3 + noise_m * g(rng);
    for (const auto& b : bumps) {
      const double d2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y);
      z += b.a * std::exp(-d2 / (2 * b.s * b.s));
    }
    cloud.points.emplace_back(x, y, z);
  }
  return cloud;
}

/// Angle between two unit vectors [rad], accurate for tiny angles.
inline double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Largest differences seen by CompareFeatureMaps.
struct MapComparison {
  std::size_t cells{0};
  std::size_t valid{0};
  std::size_t status_mismatches{0};
  double max_angle_rad{0.0};
  double max_curvature_diff{0.0};
};

/// Compares every cell and radius of `a` and `b`: identical status and point count, and for
/// valid cells the normal within `angle_tol_rad` and the curvature within `curvature_tol`.
inline MapComparison CompareFeatureMaps(const FeatureMap& a, const FeatureMap& b,
                                        double angle_tol_rad = 1e-6, double curvature_tol = 1e-9,
                                        const std::string& label = "") {
  MapComparison out;
  EXPECT_EQ(a.geometry().cols, b.geometry().cols);
  EXPECT_EQ(a.geometry().rows, b.geometry().rows);
  int reported = 0;
  for (int j = 0; j < a.geometry().rows; ++j) {
    for (int i = 0; i < a.geometry().cols; ++i) {
      for (int k = 0; k < kFeatureRadiusCount; ++k) {
        const PcaResult& ra = a.at({i, j}, k);
        const PcaResult& rb = b.at({i, j}, k);
        ++out.cells;
        if (ra.status != rb.status || ra.points != rb.points || ra.valid != rb.valid) {
          ++out.status_mismatches;
          if (reported++ < 5) {
            ADD_FAILURE() << label << " cell (" << i << "," << j << ") radius " << k << ": "
                          << PcaStatusName(ra.status) << "/" << ra.points << " vs "
                          << PcaStatusName(rb.status) << "/" << rb.points;
          }
          continue;
        }
        if (!ra.valid) continue;
        ++out.valid;
        const double angle = AngleBetween(ra.normal, rb.normal);
        const double dc = std::abs(ra.curvature - rb.curvature);
        out.max_angle_rad = std::max(out.max_angle_rad, angle);
        out.max_curvature_diff = std::max(out.max_curvature_diff, dc);
        if ((angle > angle_tol_rad || dc > curvature_tol) && reported++ < 5) {
          ADD_FAILURE() << label << " cell (" << i << "," << j << ") radius " << k
                        << ": normal angle " << angle << " rad, curvature " << ra.curvature
                        << " vs " << rb.curvature;
        }
      }
    }
  }
  EXPECT_EQ(out.status_mismatches, 0u) << label;
  EXPECT_LE(out.max_angle_rad, angle_tol_rad) << label;
  EXPECT_LE(out.max_curvature_diff, curvature_tol) << label;
  std::cout << "[ compare  ] " << label << ": " << out.cells << " cell-radii, " << out.valid
            << " valid, max normal angle " << out.max_angle_rad << " rad, max curvature diff "
            << out.max_curvature_diff << "\n";
  return out;
}

}  // namespace foothold::test
