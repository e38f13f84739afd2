#pragma once
/// @file
/// Mixed ("flying") pixels of an organized depth frame: a pixel whose footprint straddles a depth
/// edge returns a range between the near surface and the far one, a point that floats in the
/// occlusion shadow behind the edge, on no surface (docs/SIMULATION.md, "Mixed pixels in the
/// map").
/// FindMixedPixels finds them from the frame's own geometry, without knowing the scene: such a
/// point lies between its neighbours in range, along its own ray, and the segments to both are
/// steeper than any surface the camera returns a measurement from.
///
/// Frames: C is the camera's optical frame (z along the optical axis); the camera sits at its
/// origin.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace foothold {

/// Options of FindMixedPixels.
struct MixedPixelOptions {
  /// The largest incidence [deg] (angle between a ray and the surface normal) at which the camera
  /// returns a measurement: a segment between two neighbouring points that meets the ray at P at
  /// less than 90 deg minus this lies on no surface the camera sees. 80 deg is the simulated TOF
  /// camera's grazing limit (TofNoiseOptions::max_incidence_deg).
  double max_incidence_deg{80.0};

  /// Throws InputError naming the option when max_incidence_deg is not in (0, 90).
  void Validate() const;
};

/// The points of one organized frame: point k seen by pixel `pixel[k]` (row-major index
/// v * width + u) of a width x height image; pixels without a point are absent.
struct OrganizedPoints {
  int width{0};
  int height{0};
  std::vector<Eigen::Vector3d> points_C;  ///< [m]
  std::vector<int> pixel;                 ///< One per point, in [0, width * height), each once.
};

/// Per point of `frame`, true when it is a mixed pixel: along its image row, its column or a
/// diagonal, the two pixels on either side of it (its neighbours, or the pixels one beyond them)
/// hold points, one nearer to the camera than it and one farther, and the segments from it to
/// both meet its ray at less than 90 - max_incidence_deg. A point on a surface the camera sees
/// has its neighbours on that surface reached at a shallower angle; a real edge point has the
/// surface it lies on; a thin object's point has both neighbours farther. Measured against the
/// simulated camera's own mixed pixels (docs/SIMULATION.md, "Mixed pixels in the map"). Throws
/// InputError when the sizes disagree, a pixel index is out of range or repeated, or the options
/// are invalid.
std::vector<bool> FindMixedPixels(const OrganizedPoints& frame, const MixedPixelOptions& options);

/// Removes the mixed pixels of `frame` (FindMixedPixels), points and pixel indices alike, in
/// place, keeping the order of the rest; returns how many were removed.
std::size_t RemoveMixedPixels(OrganizedPoints* frame, const MixedPixelOptions& options);

}  // namespace foothold
