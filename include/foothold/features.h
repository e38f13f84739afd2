#pragma once
/// @file
/// Every header of foothold::features: normals, curvature and the 11-D feature vector (Sections 3.2
/// and 4). Link foothold::features (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/features/atan2.h"             // IWYU pragma: export
#include "foothold/features/cell_disk.h"         // IWYU pragma: export
#include "foothold/features/disk_pca_rows.h"     // IWYU pragma: export
#include "foothold/features/feature_map.h"       // IWYU pragma: export
#include "foothold/features/feature_set.h"       // IWYU pragma: export
#include "foothold/features/feature_vector.h"    // IWYU pragma: export
#include "foothold/features/incremental_map.h"   // IWYU pragma: export
#include "foothold/features/pca.h"               // IWYU pragma: export
#include "foothold/features/point_buckets.h"     // IWYU pragma: export
#include "foothold/features/region_features.h"   // IWYU pragma: export
#include "foothold/features/symmetric_eigen3.h"  // IWYU pragma: export
#include "foothold/features/terrain_features.h"  // IWYU pragma: export
