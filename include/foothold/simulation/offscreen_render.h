#pragma once
/// @file
/// A picture of the MuJoCo world without a display: MuJoCo's own renderer (mjr_render) into its
/// offscreen buffer, in an OpenGL context made through EGL on Mesa's surfaceless platform
/// (EGL_MESA_platform_surfaceless, software rendering with llvmpipe when there is no GPU).
/// libEGL.so.1 is opened at run time, so the library links no OpenGL package; without it, or
/// without a surfaceless EGL, the rendering reports why instead of a picture (docs/REPRODUCE.md,
/// "The MuJoCo rendering").

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "foothold/simulation/world.h"

namespace foothold {

/// A free camera looking at a point of the world, as MuJoCo's mjvCamera.
struct OffscreenView {
  Eigen::Vector3d lookat_W{0.0, 0.0, 0.3};  ///< Point looked at [m].
  double distance_m{2.5};                   ///< From the point to the camera [m].
  double azimuth_deg{120.0};                ///< About +z, 0 looking along +x [deg].
  double elevation_deg{-25.0};              ///< Below the horizon when negative [deg].
  int width_px{640};                        ///< Image size; at most 2048 a side.
  int height_px{480};
};

/// An RGB8 picture, rows top first, or the reason there is none.
struct OffscreenRendering {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes; empty when !ok().
  std::string error;              ///< Why there is no picture; empty when there is one.
  bool ok() const { return error.empty(); }
};

/// Renders `world` in its current state (mj_forward has run: after SetBasePose,
/// SetJointPositions or Step) from `view`. Never throws for a missing OpenGL: the result's
/// `error` names the step that failed (e.g. "libEGL.so.1 cannot be opened: ..."). Throws
/// InputError for an image size outside 16 .. 2048.
OffscreenRendering RenderOffscreen(World& world, const OffscreenView& view);

}  // namespace foothold
