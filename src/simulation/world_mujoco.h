#pragma once
/// @file
/// MuJoCo's own model and data behind a World, for the library's code that hands them to MuJoCo
/// itself (offscreen_render.cc) and for the tests of the compiled model. Not installed: the walk
/// asks the World's typed questions (world.h) instead.

#include <mujoco/mujoco.h>

#include "foothold/simulation/world.h"

namespace foothold::internal {

/// The World's MuJoCo structs.
struct WorldMujoco {
  static const mjModel* Model(const World& world);
  static mjData* Data(World& world);
};

}  // namespace foothold::internal
