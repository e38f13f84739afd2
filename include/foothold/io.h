#pragma once
/// @file
/// Every header of foothold::io: point cloud files: PCD, PLY, XYZ/CSV.
/// Link foothold::io (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/io/point_cloud_io.h"  // IWYU pragma: export
