#pragma once
/// @file
/// Every header of foothold::io: point clouds and their files (PCD, PLY, XYZ/CSV), the pose list
/// of a frame folder and its loader, depth images, PNG images (grey elevation images and RGB).
/// Link foothold::io (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/io/depth_image.h"     // IWYU pragma: export
#include "foothold/io/frame_folder.h"    // IWYU pragma: export
#include "foothold/io/frame_poses.h"     // IWYU pragma: export
#include "foothold/io/gray_image.h"      // IWYU pragma: export
#include "foothold/io/png.h"             // IWYU pragma: export
#include "foothold/io/point_cloud.h"     // IWYU pragma: export
#include "foothold/io/point_cloud_io.h"  // IWYU pragma: export
