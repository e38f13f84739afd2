#pragma once
/// @file
/// Details shared by the terrain sources.

#include <Eigen/Core>
#include <string>

#include "foothold/terrain/terrain.h"

namespace foothold::internal {

/// InputError naming `what` unless `extent` is finite with xmax > xmin and ymax > ymin.
void ValidateExtent(const Eigen::Vector4d& extent, const std::string& what);

/// TerrainBox::Covers with the yaw's cosine and sine precomputed.
bool BoxCovers(const TerrainBox& box, double cos_yaw, double sin_yaw, const Eigen::Vector2d& p_W);

}  // namespace foothold::internal
