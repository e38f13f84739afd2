#include "foothold/io/depth_image.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/io/point_cloud.h"

namespace foothold {
namespace {

std::string Number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// The image's shape and format as a depth image: 16-bit, opaque, one value a pixel.
void RequireDepthImage(const GrayImage& image, const std::string& what) {
  if (image.width < 0 || image.height < 0 || image.values.size() != image.pixel_count() ||
      (!image.transparent.empty() && image.transparent.size() != image.pixel_count())) {
    throw InputError(what + ": holds " + std::to_string(image.values.size()) + " values for " +
                     std::to_string(image.width) + " x " + std::to_string(image.height) +
                     " pixels");
  }
  if (image.bit_depth != 16) {
    throw InputError(what + ": has " + std::to_string(image.bit_depth) +
                     "-bit samples; a depth image is a 16-bit grey PNG");
  }
  for (std::size_t k = 0; k < image.transparent.size(); ++k) {
    if (image.transparent[k] == 0) continue;
    throw InputError(what + ": pixel (x " + std::to_string(k % image.width) + ", y " +
                     std::to_string(k / image.width) +
                     ") is transparent; a depth image has no alpha (0 marks a pixel without "
                     "measurement)");
  }
}

}  // namespace

std::optional<std::string> DepthIntrinsicsProblem(const DepthIntrinsics& k) {
  for (const auto& [name, v] : {std::pair{"fx", k.fx}, {"fy", k.fy}}) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      return std::string(name) + " must be a positive finite number of pixels, got " + Number(v);
    }
  }
  for (const auto& [name, v] : {std::pair{"cx", k.cx}, {"cy", k.cy}}) {
    if (!std::isfinite(v)) {
      return std::string(name) + " must be a finite number of pixels, got " + Number(v);
    }
  }
  return std::nullopt;
}

std::optional<std::string> DepthScaleProblem(double depth_scale_m) {
  if (std::isfinite(depth_scale_m) && depth_scale_m > 0.0) return std::nullopt;
  return "the depth of one unit must be a positive finite number of metres, got " +
         Number(depth_scale_m);
}

DepthPoints DepthImageToPoints(const GrayImage& image, const DepthCamera& camera,
                               const std::string& what) {
  if (const auto problem = DepthIntrinsicsProblem(camera.intrinsics)) {
    throw InputError(what + ": intrinsics: " + *problem);
  }
  if (const auto problem = DepthScaleProblem(camera.depth_scale_m)) {
    throw InputError(what + ": depth_scale: " + *problem);
  }
  RequireDepthImage(image, what);
  const DepthIntrinsics& K = camera.intrinsics;
  DepthPoints out;
  out.pixels = image.pixel_count();
  for (std::size_t k = 0; k < out.pixels; ++k) {
    const std::uint16_t d = image.values[k];
    if (d == 0) {
      ++out.no_measurement;
      continue;
    }
    const double u = static_cast<double>(k % image.width);
    const double v = static_cast<double>(k / image.width);
    const double z = d * camera.depth_scale_m;
    const Eigen::Vector3d p((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
    if (!(p.cwiseAbs().maxCoeff() <= kMaxPointCoordinateM)) {
      std::ostringstream why;
      why << what << ": pixel (x " << u << ", y " << v << ") of value " << d << " is the point ("
          << p.x() << ", " << p.y() << ", " << p.z() << ") m, beyond the " << kMaxPointCoordinateM
          << " m a coordinate may reach (docs/POINT_CLOUDS.md)";
      throw InputError(why.str());
    }
    out.points_C.push_back(p);
  }
  return out;
}

}  // namespace foothold
