#pragma once
/// @file
/// Every header of foothold::map: the 2.5D elevation map and its file format (Section 3.1), and
/// the registration of camera frames to the map so far.
/// Link foothold::map (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/map/elevation_image.h"     // IWYU pragma: export
#include "foothold/map/elevation_map.h"       // IWYU pragma: export
#include "foothold/map/frame_registration.h"  // IWYU pragma: export
#include "foothold/map/hole_filling.h"        // IWYU pragma: export
#include "foothold/map/map_io.h"              // IWYU pragma: export
#include "foothold/map/map_layer.h"           // IWYU pragma: export
