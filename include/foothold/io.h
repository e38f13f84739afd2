#pragma once
/// @file
/// Every header of foothold::io: point cloud files: PCD, PLY, XYZ/CSV; the pose list of a frame
/// folder.
/// Link foothold::io (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/io/frame_poses.h"     // IWYU pragma: export
#include "foothold/io/point_cloud_io.h"  // IWYU pragma: export
