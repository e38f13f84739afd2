#include "foothold/perception/mixed_pixels.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

constexpr int kNoPoint = -1;

// The pairs of pixels a point may float between, as offsets (du, dv) and (-du, -dv): its row,
// column and diagonal neighbours, and those one pixel beyond (a mixed pixel's neighbour along the
// edge is often mixed too, and an edge crosses the image at any angle).
constexpr std::array<std::pair<int, int>, 8> kDirections{
    {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {2, 0}, {0, 2}, {2, 2}, {2, -2}}};

// Per pixel, the index of its point in frame.points_C, or kNoPoint. Checks the frame.
std::vector<int> PointOfPixel(const OrganizedPoints& frame) {
  if (frame.width < 1 || frame.height < 1) {
    throw InputError("mixed pixels: a frame of " + std::to_string(frame.width) + " x " +
                     std::to_string(frame.height) + " pixels");
  }
  if (frame.pixel.size() != frame.points_C.size()) {
    throw InputError("mixed pixels: " + std::to_string(frame.points_C.size()) + " points but " +
                     std::to_string(frame.pixel.size()) + " pixel indices");
  }
  const long long pixels = static_cast<long long>(frame.width) * frame.height;
  std::vector<int> point_of(static_cast<std::size_t>(pixels), kNoPoint);
  for (std::size_t k = 0; k < frame.pixel.size(); ++k) {
    const int p = frame.pixel[k];
    if (p < 0 || p >= pixels) {
      throw InputError("mixed pixels: point " + std::to_string(k) + " has the pixel index " +
                       std::to_string(p) + ", outside the " + std::to_string(pixels) +
                       " pixels of the frame");
    }
    int& slot = point_of[static_cast<std::size_t>(p)];
    if (slot != kNoPoint) {
      throw InputError("mixed pixels: points " + std::to_string(slot) + " and " +
                       std::to_string(k) + " share the pixel " + std::to_string(p));
    }
    slot = static_cast<int>(k);
  }
  return point_of;
}

// True when the segment from p to q meets the ray through p at less than the angle whose cosine
// is cos_limit (points at the camera's origin give no ray: never steep).
bool Steep(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double cos_limit) {
  const Eigen::Vector3d d = q - p;
  const double norms = p.norm() * d.norm();
  return norms > 0.0 && std::abs(p.dot(d)) > cos_limit * norms;
}

}  // namespace

void MixedPixelOptions::Validate() const {
  if (!(max_incidence_deg > 0.0 && max_incidence_deg < 90.0)) {
    throw InputError("mixed pixel option max_incidence_deg must be in (0, 90) deg, got " +
                     std::to_string(max_incidence_deg));
  }
}

std::vector<bool> FindMixedPixels(const OrganizedPoints& frame, const MixedPixelOptions& options) {
  options.Validate();
  const std::vector<int> point_of = PointOfPixel(frame);
  // A segment on a surface seen at incidence theta meets the ray at 90 - theta or more.
  const double cos_limit = std::cos(DegToRad(90.0 - options.max_incidence_deg));
  const int W = frame.width, H = frame.height;
  const auto point_at = [&](int u, int v) {
    return (u < 0 || u >= W || v < 0 || v >= H) ? kNoPoint : point_of[v * W + u];
  };
  // Between its two neighbours along (du, dv): one nearer, one farther, both steep.
  const auto floats_between = [&](const Eigen::Vector3d& p, int u, int v, int du, int dv) {
    const int a = point_at(u - du, v - dv), b = point_at(u + du, v + dv);
    if (a == kNoPoint || b == kNoPoint) return false;
    const Eigen::Vector3d& pa = frame.points_C[static_cast<std::size_t>(a)];
    const Eigen::Vector3d& pb = frame.points_C[static_cast<std::size_t>(b)];
    const double r = p.norm(), ra = pa.norm(), rb = pb.norm();
    const bool between = (ra < r && r < rb) || (rb < r && r < ra);
    return between && Steep(p, pa, cos_limit) && Steep(p, pb, cos_limit);
  };
  std::vector<bool> mixed(frame.points_C.size(), false);
  for (std::size_t k = 0; k < frame.points_C.size(); ++k) {
    const int u = frame.pixel[k] % W, v = frame.pixel[k] / W;
    const Eigen::Vector3d& p = frame.points_C[k];
    for (const auto& [du, dv] : kDirections) {
      if (floats_between(p, u, v, du, dv)) {
        mixed[k] = true;
        break;
      }
    }
  }
  return mixed;
}

std::size_t RemoveMixedPixels(OrganizedPoints* frame, const MixedPixelOptions& options) {
  FOOTHOLD_CHECK(frame != nullptr, "null frame");
  const std::vector<bool> mixed = FindMixedPixels(*frame, options);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < mixed.size(); ++k) {
    if (mixed[k]) continue;
    frame->points_C[kept] = frame->points_C[k];
    frame->pixel[kept] = frame->pixel[k];
    ++kept;
  }
  const std::size_t removed = mixed.size() - kept;
  frame->points_C.resize(kept);
  frame->pixel.resize(kept);
  return removed;
}

}  // namespace foothold
