#pragma once
/// @file
/// Every header of foothold::core: errors, geometry, legs, point clouds, file and number helpers.
/// Link foothold::core (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/core/error.h"        // IWYU pragma: export
#include "foothold/core/file_util.h"    // IWYU pragma: export
#include "foothold/core/format.h"       // IWYU pragma: export
#include "foothold/core/geometry.h"     // IWYU pragma: export
#include "foothold/core/gray_image.h"   // IWYU pragma: export
#include "foothold/core/json_parse.h"   // IWYU pragma: export
#include "foothold/core/leg.h"          // IWYU pragma: export
#include "foothold/core/parse.h"        // IWYU pragma: export
#include "foothold/core/point_cloud.h"  // IWYU pragma: export
#include "foothold/core/progress.h"     // IWYU pragma: export
