// Point clouds sampled from an analytic terrain.
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"
#include "foothold/terrain/terrain.h"
#include "terrain_internal.h"

namespace foothold {

namespace {
// Largest cloud SampleTerrain makes (about 4.8 GB of points).
constexpr double kMaxSamplePoints = 2.0e8;
}  // namespace

PointCloud SampleTerrain(const Terrain& terrain, const SampleOptions& options) {
  const std::string what = "sampling terrain '" + terrain.name() + "'";
  if (!(options.density_per_m2 > 0.0) || !std::isfinite(options.density_per_m2)) {
    std::ostringstream out;
    out << what << ": the density " << options.density_per_m2
        << " points/m^2 must be a positive number";
    throw InputError(out.str());
  }
  if (!(options.noise_sigma_m >= 0.0) || !std::isfinite(options.noise_sigma_m)) {
    std::ostringstream out;
    out << what << ": the noise sigma " << options.noise_sigma_m
        << " m must be a non-negative number";
    throw InputError(out.str());
  }
  const Eigen::Vector4d e = terrain.extent();
  internal::ValidateExtent(e, what);
  const double per_m = std::sqrt(options.density_per_m2);
  const double nx_real = std::max(1.0, std::round((e[1] - e[0]) * per_m));
  const double ny_real = std::max(1.0, std::round((e[3] - e[2]) * per_m));
  if (nx_real * ny_real > kMaxSamplePoints) {
    std::ostringstream out;
    out << what << ": " << nx_real * ny_real << " points at " << options.density_per_m2
        << " points/m^2 is more than the " << kMaxSamplePoints << " supported";
    throw InputError(out.str());
  }
  const auto nx = static_cast<std::size_t>(nx_real);
  const auto ny = static_cast<std::size_t>(ny_real);
  const double dx = (e[1] - e[0]) / nx_real;
  const double dy = (e[3] - e[2]) / ny_real;

  DeterministicRandom random(options.seed);
  PointCloud cloud;
  cloud.points.reserve(nx * ny);
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      // Draw order is fixed (x, y, then noise) so the same seed gives the same cloud.
      const double u = options.jitter ? random.Uniform01() : 0.5;
      const double v = options.jitter ? random.Uniform01() : 0.5;
      const double x = e[0] + (static_cast<double>(i) + u) * dx;
      const double y = e[2] + (static_cast<double>(j) + v) * dy;
      double z = terrain.HeightAt(x, y);
      if (options.noise_sigma_m > 0.0) z += options.noise_sigma_m * random.Normal();
      cloud.points.emplace_back(x, y, z);
    }
  }
  return cloud;
}

}  // namespace foothold
