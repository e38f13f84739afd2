// Rough ground: a smooth random surface made of Gaussian bumps.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"
#include "foothold/terrain/terrain.h"
#include "terrain_internal.h"

namespace foothold {

namespace {

// One bump per this much extent area [m^2].
constexpr double kAreaPerBump_m2 = 0.25;
// Bump widths (standard deviations) [m]: wide against a 1 cm cell and the 5 cm feature radius
// (Section 3.2), so the surface is smooth at the scale the features look at.
constexpr double kMinSigma_m = 0.12;
constexpr double kMaxSigma_m = 0.35;
// Bump centres may lie this far outside the extent, so its border is as rough as its middle [m].
constexpr double kCentreMargin_m = 0.3;
// Lattice on which the peak |z| is scaled to the amplitude [m].
constexpr double kScaleLattice_m = 0.01;

// A bump adds nothing beyond exp(-36) = 2e-16 of its peak (below double resolution of the sum).
constexpr double kCutExponent = 36.0;
// Largest extent area [m^2]; the bump count and the scaling lattice grow with it.
constexpr double kMaxArea_m2 = 100.0;

struct Bump {
  Eigen::Vector2d center_W;
  double weight;               // signed peak height before scaling
  double inv_two_sigma_sq_m2;  // 1 / (2 sigma^2)
};

class RoughTerrain final : public Terrain {
 public:
  RoughTerrain(std::uint64_t seed, double amplitude_m, const Eigen::Vector4d& extent)
      : extent_(extent) {
    DeterministicRandom random(seed);
    const double area_m2 = (extent[1] - extent[0]) * (extent[3] - extent[2]);
    const int count = std::max(1, static_cast<int>(std::lround(area_m2 / kAreaPerBump_m2)));
    bumps_.reserve(count);
    for (int k = 0; k < count; ++k) {
      Bump b;
      b.center_W = {random.Uniform(extent[0] - kCentreMargin_m, extent[1] + kCentreMargin_m),
                    random.Uniform(extent[2] - kCentreMargin_m, extent[3] + kCentreMargin_m)};
      b.weight = random.Uniform(-1.0, 1.0);
      const double sigma_m = random.Uniform(kMinSigma_m, kMaxSigma_m);
      b.inv_two_sigma_sq_m2 = 1.0 / (2.0 * sigma_m * sigma_m);
      bumps_.push_back(b);
    }
    // Scale so that the largest |z| on the lattice equals the amplitude.
    const int nx = static_cast<int>(std::ceil((extent[1] - extent[0]) / kScaleLattice_m)) + 1;
    const int ny = static_cast<int>(std::ceil((extent[3] - extent[2]) / kScaleLattice_m)) + 1;
    double peak = 0.0;
    for (int j = 0; j < ny; ++j) {
      const double y = std::min(extent[2] + j * kScaleLattice_m, extent[3]);
      for (int i = 0; i < nx; ++i) {
        const double x = std::min(extent[0] + i * kScaleLattice_m, extent[1]);
        peak = std::max(peak, std::abs(Sum(x, y)));
      }
    }
    FOOTHOLD_CHECK(peak > 0.0, "rough terrain with seed " << seed << " has no relief");
    scale_ = amplitude_m / peak;
  }

  double HeightAt(double x, double y) const override { return scale_ * Sum(x, y); }
  std::string name() const override { return "rough"; }
  Eigen::Vector4d extent() const override { return extent_; }

 private:
  double Sum(double x, double y) const {
    double s = 0.0;
    for (const Bump& b : bumps_) {
      const double dx = x - b.center_W.x();
      const double dy = y - b.center_W.y();
      const double exponent = (dx * dx + dy * dy) * b.inv_two_sigma_sq_m2;
      if (exponent < kCutExponent) s += b.weight * std::exp(-exponent);
    }
    return s;
  }

  Eigen::Vector4d extent_;
  std::vector<Bump> bumps_;
  double scale_{0.0};
};

}  // namespace

std::unique_ptr<Terrain> MakeRoughTerrain(std::uint64_t seed, double amplitude_m,
                                          const Eigen::Vector4d& extent) {
  internal::ValidateExtent(extent, "rough terrain");
  if (!(amplitude_m >= 0.0) || !std::isfinite(amplitude_m)) {
    std::ostringstream out;
    out << "rough terrain: the amplitude " << amplitude_m << " m must be a non-negative number";
    throw InputError(out.str());
  }
  const double area_m2 = (extent[1] - extent[0]) * (extent[3] - extent[2]);
  if (area_m2 > kMaxArea_m2) {
    std::ostringstream out;
    out << "rough terrain: the extent of " << area_m2 << " m^2 is larger than the " << kMaxArea_m2
        << " m^2 supported";
    throw InputError(out.str());
  }
  return std::make_unique<RoughTerrain>(seed, amplitude_m, extent);
}

}  // namespace foothold
