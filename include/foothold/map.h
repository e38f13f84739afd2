#pragma once
/// @file
/// Every header of foothold::map: the 2.5D elevation map and its file format (Section 3.1).
/// Link foothold::map (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/map/elevation_image.h"  // IWYU pragma: export
#include "foothold/map/elevation_map.h"    // IWYU pragma: export
#include "foothold/map/hole_filling.h"     // IWYU pragma: export
#include "foothold/map/map_io.h"           // IWYU pragma: export
#include "foothold/map/map_layer.h"        // IWYU pragma: export
