#include "foothold/simulation/tof_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/random.h"
#include "foothold/simulation/world.h"

namespace foothold {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void Require(bool ok, const char* what, const char* field, double value, const char* domain) {
  if (!ok) {
    std::ostringstream out;
    out << what << ": " << field << " = " << value << " must be " << domain;
    throw InputError(out.str());
  }
}

// A W x H frame with no return at any pixel and no points.
void ClearFrame(int W, int H, TofFrame& f) {
  const std::size_t n = static_cast<std::size_t>(W) * H;
  f.width_px = W;
  f.height_px = H;
  f.range_m.assign(n, kNaN);
  f.clean_range_m.assign(n, kNaN);
  f.incidence_deg.assign(n, kNaN);
  f.status.assign(n, TofPixel::kNoReturn);
  f.points_C.clear();
  f.point_pixel.clear();
  f.dropped = {};
  f.mixed = 0;
}

// One ray per pixel (rays_C, in the camera frame) against the terrain: the clean range and the
// incidence angle of each pixel that hits it.
void CastPixelRays(const World& world, const Eigen::Isometry3d& X_W_C,
                   const std::vector<Eigen::Vector3d>& rays_C, TofFrame& f) {
  const std::size_t n = rays_C.size();
  const Eigen::Matrix3d R_WC = X_W_C.rotation();
  const Eigen::Vector3d p_WC = X_W_C.translation();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d dir_W = R_WC * rays_C[k];
    const std::optional<TerrainRayHit> hit = world.CastTerrainRay(p_WC, dir_W);
    if (!hit) continue;
    f.clean_range_m[k] = hit->distance_m;
    const double cos_incidence = std::clamp(-hit->normal_W.dot(dir_W), -1.0, 1.0);
    f.incidence_deg[k] = RadToDeg(std::acos(cos_incidence));
  }
}

bool InRange(const TofCameraParams& params, double r) {
  return r >= params.min_range_m && r <= params.max_range_m;
}

// What the mixed-pixel model needs of the camera and the noise options.
struct MixedPixelLimits {
  double pitch_u_rad;  // angle between neighbouring pixels along u
  double pitch_v_rad;  // along v
  double tan_max_incidence;
};

// The clean range of the 4-neighbour of pixel (u, v), of clean range r, across the largest range
// jump above the threshold; NaN when no jump is above it.
double AcrossLargestJump(const TofFrame& f, const TofNoiseOptions& noise,
                         const MixedPixelLimits& limits, int u, int v, double r) {
  const int W = f.width_px;
  const int H = f.height_px;
  double other = kNaN;
  double excess = 0.0;
  const int du[4] = {-1, 1, 0, 0};
  const int dv[4] = {0, 0, -1, 1};
  for (int i = 0; i < 4; ++i) {
    const int uu = u + du[i];
    const int vv = v + dv[i];
    if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
    const double rn = f.clean_range_m[static_cast<std::size_t>(vv) * W + uu];
    if (std::isnan(rn)) continue;
    const double pitch = du[i] != 0 ? limits.pitch_u_rad : limits.pitch_v_rad;
    const double threshold =
        noise.mixed_jump_m + std::min(r, rn) * pitch * limits.tan_max_incidence;
    const double over = std::abs(rn - r) - threshold;
    if (over > excess) {
      excess = over;
      other = rn;
    }
  }
  return other;
}

// Pixel (u, v), of clean range r within range and not dropped: the mixed-pixel model, then range
// noise, then the range check; records the range and the point, or the drop.
void MeasureReturn(const TofCameraParams& params, const TofNoiseOptions& noise,
                   const MixedPixelLimits& limits, const std::vector<Eigen::Vector3d>& rays_C,
                   int u, int v, double r, DeterministicRandom& rng, TofFrame& f) {
  const std::size_t k = static_cast<std::size_t>(v) * f.width_px + u;
  double measured = r;
  TofPixel status = TofPixel::kValid;
  if (noise.mixed_pixels) {
    const double other = AcrossLargestJump(f, noise, limits, u, v, r);
    if (!std::isnan(other) && rng.Uniform01() < noise.mixed_probability) {
      const double fg = std::min(r, other);
      const double bg = std::max(r, other);
      measured = fg + rng.Uniform01() * (bg - fg);
      status = TofPixel::kMixed;
    }
  }
  if (noise.range_noise) {
    const double sigma = noise.range_sigma0_m + noise.range_sigma2_per_m * measured * measured;
    measured += sigma * rng.Normal();
  }
  if (!InRange(params, measured)) {
    f.status[k] = TofPixel::kOutOfRange;
    ++f.dropped.out_of_range;
    return;
  }
  f.status[k] = status;
  f.range_m[k] = measured;
  if (status == TofPixel::kMixed) ++f.mixed;
  f.points_C.push_back(measured * rays_C[k]);
  f.point_pixel.push_back(static_cast<int>(k));
}

// Classifies each pixel on its clean range (no return, out of range, grazing); then mixed pixels
// and range noise, in pixel order.
void MeasurePixels(const TofCameraParams& params, const TofNoiseOptions& noise, std::uint64_t seed,
                   const std::vector<Eigen::Vector3d>& rays_C, TofFrame& f) {
  const int W = f.width_px;
  const int H = f.height_px;
  DeterministicRandom rng(MixSeed(seed, 0));
  const MixedPixelLimits limits{DegToRad(params.hfov_deg) / W, DegToRad(params.vfov_deg) / H,
                                std::tan(DegToRad(std::min(noise.max_incidence_deg, 89.0)))};
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t k = static_cast<std::size_t>(v) * W + u;
      const double r = f.clean_range_m[k];
      if (std::isnan(r)) {
        ++f.dropped.no_return;
        continue;
      }
      if (!InRange(params, r)) {
        f.status[k] = TofPixel::kOutOfRange;
        ++f.dropped.out_of_range;
        continue;
      }
      if (noise.grazing_dropout && f.incidence_deg[k] > noise.max_incidence_deg) {
        f.status[k] = TofPixel::kGrazing;
        ++f.dropped.grazing;
        continue;
      }
      MeasureReturn(params, noise, limits, rays_C, u, v, r, rng, f);
    }
  }
}

}  // namespace

std::string TofCameraParams::Name() const {
  std::ostringstream out;
  out << "tof " << width_px << "x" << height_px << " px " << hfov_deg << "x" << vfov_deg << " deg "
      << min_range_m << "-" << max_range_m << " m";
  return out.str();
}

Eigen::Isometry3d TofCameraParams::X_B_C() const {
  // Optical axes in B for zero pitch and yaw: x_C = right = -y_B, y_C = down = -z_B,
  // z_C = forward = x_B.
  Eigen::Matrix3d R_B_C0;
  R_B_C0.col(0) = -Eigen::Vector3d::UnitY();
  R_B_C0.col(1) = -Eigen::Vector3d::UnitZ();
  R_B_C0.col(2) = Eigen::Vector3d::UnitX();
  // A positive rotation about +y_B turns x_B towards -z_B: pitching down.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(DegToRad(pitch_down_deg), Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R * R_B_C0;
  X.translation() = p_B_camera;
  return X;
}

void TofCameraParams::Validate() const {
  const char* w = "TOF camera";
  Require(width_px >= 2 && width_px <= 10000, w, "width_px", width_px, "in [2, 10000]");
  Require(height_px >= 2 && height_px <= 10000, w, "height_px", height_px, "in [2, 10000]");
  Require(hfov_deg > 0.0 && hfov_deg < 170.0, w, "hfov_deg", hfov_deg, "in (0, 170)");
  Require(vfov_deg > 0.0 && vfov_deg < 170.0, w, "vfov_deg", vfov_deg, "in (0, 170)");
  Require(std::isfinite(min_range_m) && min_range_m >= 0.0, w, "min_range_m", min_range_m,
          "finite and >= 0");
  Require(std::isfinite(max_range_m) && max_range_m > min_range_m, w, "max_range_m", max_range_m,
          "finite and above min_range_m");
  Require(p_B_camera.allFinite(), w, "p_B_camera", p_B_camera.norm(), "finite");
  Require(std::isfinite(pitch_down_deg), w, "pitch_down_deg", pitch_down_deg, "finite");
  Require(std::isfinite(yaw_deg), w, "yaw_deg", yaw_deg, "finite");
}

TofNoiseOptions TofNoiseOptions::All() {
  TofNoiseOptions n;
  n.range_noise = true;
  n.mixed_pixels = true;
  n.grazing_dropout = true;
  return n;
}

TofNoiseOptions TofNoiseOptions::Parse(const std::string& list, const std::string& option) {
  TofNoiseOptions n;
  std::size_t start = 0;
  bool any = false;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    if (item == "none") {
      // nothing to enable
    } else if (item == "range") {
      n.range_noise = true;
    } else if (item == "mixed") {
      n.mixed_pixels = true;
    } else if (item == "dropout") {
      n.grazing_dropout = true;
    } else if (item == "all") {
      n.range_noise = n.mixed_pixels = n.grazing_dropout = true;
    } else {
      throw InputError(option + ": unknown noise model '" + item + "' in '" + list +
                       "'; expected a comma list of none, range, mixed, dropout, all");
    }
    any = true;
    start = comma + 1;
  }
  if (!any) throw InputError(option + ": empty noise list");
  return n;
}

std::string TofNoiseOptions::EnabledList() const {
  std::string out;
  auto add = [&out](const char* name) {
    if (!out.empty()) out += ',';
    out += name;
  };
  if (range_noise) add("range");
  if (mixed_pixels) add("mixed");
  if (grazing_dropout) add("dropout");
  return out.empty() ? "none" : out;
}

void TofNoiseOptions::Validate() const {
  const char* w = "TOF noise";
  Require(std::isfinite(range_sigma0_m) && range_sigma0_m >= 0.0, w, "range_sigma0_m",
          range_sigma0_m, "finite and >= 0");
  Require(std::isfinite(range_sigma2_per_m) && range_sigma2_per_m >= 0.0, w, "range_sigma2_per_m",
          range_sigma2_per_m, "finite and >= 0");
  Require(std::isfinite(mixed_jump_m) && mixed_jump_m > 0.0, w, "mixed_jump_m", mixed_jump_m,
          "positive and finite");
  Require(mixed_probability >= 0.0 && mixed_probability <= 1.0, w, "mixed_probability",
          mixed_probability, "in [0, 1]");
  Require(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0, w, "max_incidence_deg",
          max_incidence_deg, "in (0, 90]");
}

TofCamera::TofCamera(const TofCameraParams& params) : params_(params) {
  params_.Validate();
  const int W = params_.width_px;
  const int H = params_.height_px;
  const double tx = std::tan(0.5 * DegToRad(params_.hfov_deg));
  const double ty = std::tan(0.5 * DegToRad(params_.vfov_deg));
  rays_C_.resize(static_cast<std::size_t>(W) * H);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d ray(tx * ((2.0 * u + 1.0) / W - 1.0), ty * ((2.0 * v + 1.0) / H - 1.0),
                                1.0);
      rays_C_[static_cast<std::size_t>(v) * W + u] = ray.normalized();
    }
  }
}

void TofCamera::Capture(const World& world, const Eigen::Isometry3d& X_W_C,
                        const TofNoiseOptions& noise, std::uint64_t seed, TofFrame* frame) const {
  FOOTHOLD_CHECK(frame != nullptr, "null frame");
  FOOTHOLD_CHECK(X_W_C.matrix().allFinite(), "non-finite camera pose");
  noise.Validate();
  ClearFrame(params_.width_px, params_.height_px, *frame);
  CastPixelRays(world, X_W_C, rays_C_, *frame);
  MeasurePixels(params_, noise, seed, rays_C_, *frame);
}

}  // namespace foothold
