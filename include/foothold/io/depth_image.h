#pragma once
/// @file
/// Depth images as RGB-D datasets store them (TUM RGB-D, Microsoft's 7-Scenes): a 16-bit grey
/// PNG whose pixel value times a scale is the depth along the optical axis, 0 where the camera
/// measured nothing. DepthImageToPoints turns one into points in the camera's optical frame C
/// (x to the right of the image, y down, z forward) with the pinhole model of its intrinsics
/// (docs/LOCALISATION.md, "Depth-image frames").

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "foothold/io/gray_image.h"

namespace foothold {

/// The pinhole model of a depth camera [px]: focal lengths fx, fy and principal point cx, cy.
/// Pixel (u, v) is image column u and row v (row 0 the top row); its centre lies at image
/// coordinates (u, v), so the top-left pixel's centre is (0, 0) (the convention of TUM RGB-D,
/// 7-Scenes and OpenCV). A pixel of depth z [m] is the point x = (u - cx) z / fx,
/// y = (v - cy) z / fy, z.
struct DepthIntrinsics {
  double fx{0.0};
  double fy{0.0};
  double cx{0.0};
  double cy{0.0};
  friend bool operator==(const DepthIntrinsics&, const DepthIntrinsics&) = default;
  /// [fx, fy, cx, cy], the order of the pose list's "intrinsics".
  std::array<double, 4> ToArray() const { return {fx, fy, cx, cy}; }
};

/// How a depth image's values become points: the intrinsics and the depth of one unit of a pixel
/// value [m] (0.001 for millimetres, 1/5000 for TUM RGB-D's files).
struct DepthCamera {
  DepthIntrinsics intrinsics;
  double depth_scale_m{0.0};
  friend bool operator==(const DepthCamera&, const DepthCamera&) = default;
};

/// Why `intrinsics` cannot be used (fx or fy not a positive finite number, cx or cy not finite),
/// one clause naming the value; nullopt when they can.
std::optional<std::string> DepthIntrinsicsProblem(const DepthIntrinsics& intrinsics);
/// Why `depth_scale_m` cannot be used (not a positive finite number); nullopt when it can.
std::optional<std::string> DepthScaleProblem(double depth_scale_m);

/// The points of a depth image and how many pixels gave none.
struct DepthPoints {
  /// One point per pixel with a measurement, in the camera frame C [m], row by row from the top
  /// row, left to right.
  std::vector<Eigen::Vector3d> points_C;
  std::size_t pixels{0};          ///< width * height.
  std::size_t no_measurement{0};  ///< Pixels of value 0: no depth, no point.
};

/// The points of the 16-bit depth image `image` (DecodeGrayPng) under `camera`: pixel (u, v) of
/// value d > 0 is the point of depth z = d * depth_scale_m (DepthIntrinsics); a pixel of value 0
/// has no measurement and is counted. Throws InputError naming `what` when the camera cannot be
/// used (DepthIntrinsicsProblem, DepthScaleProblem), the image is not 16-bit, has a transparent
/// pixel (a depth image has no alpha), holds another number of values than width * height, or a
/// point lies beyond kMaxPointCoordinateM (naming the pixel).
DepthPoints DepthImageToPoints(const GrayImage& image, const DepthCamera& camera,
                               const std::string& what);

}  // namespace foothold
