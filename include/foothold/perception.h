#pragma once
/// @file
/// Every header of foothold::perception: the 2.5D elevation map and its file format (Section
/// 3.1), elevation images, hole filling, the registration of camera frames to the map so far and
/// its fusion with a pose prior, and the normals and curvature of every cell (Section 3.2). Link
/// foothold::perception (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/perception/atan2.h"               // IWYU pragma: export
#include "foothold/perception/cell_disk.h"           // IWYU pragma: export
#include "foothold/perception/disk_pca_rows.h"       // IWYU pragma: export
#include "foothold/perception/elevation_image.h"     // IWYU pragma: export
#include "foothold/perception/elevation_map.h"       // IWYU pragma: export
#include "foothold/perception/feature_map.h"         // IWYU pragma: export
#include "foothold/perception/frame_registration.h"  // IWYU pragma: export
#include "foothold/perception/graph_registration.h"  // IWYU pragma: export
#include "foothold/perception/hole_filling.h"        // IWYU pragma: export
#include "foothold/perception/incremental_map.h"     // IWYU pragma: export
#include "foothold/perception/live_map.h"            // IWYU pragma: export
#include "foothold/perception/map_comparison.h"
#include "foothold/perception/map_coverage.h"      // IWYU pragma: export
#include "foothold/perception/map_io.h"            // IWYU pragma: export
#include "foothold/perception/map_layer.h"         // IWYU pragma: export
#include "foothold/perception/mixed_pixels.h"      // IWYU pragma: export
#include "foothold/perception/pca.h"               // IWYU pragma: export
#include "foothold/perception/point_buckets.h"     // IWYU pragma: export
#include "foothold/perception/pose_filter.h"       // IWYU pragma: export
#include "foothold/perception/pose_fusion.h"       // IWYU pragma: export
#include "foothold/perception/pose_graph.h"        // IWYU pragma: export
#include "foothold/perception/symmetric_eigen3.h"  // IWYU pragma: export
#include "foothold/perception/terrain_features.h"  // IWYU pragma: export
