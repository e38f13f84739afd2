#pragma once
/// @file
/// Every header of foothold::base, the bottom layer: errors, checks, geometry and angles, legs,
/// number formatting and parsing, JSON, files, progress, the seeded random source and the
/// SIMD clones of plain loops.
/// Link foothold::base (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/base/enum_names.h"    // IWYU pragma: export
#include "foothold/base/error.h"         // IWYU pragma: export
#include "foothold/base/file_util.h"     // IWYU pragma: export
#include "foothold/base/format.h"        // IWYU pragma: export
#include "foothold/base/geometry.h"      // IWYU pragma: export
#include "foothold/base/json_parse.h"    // IWYU pragma: export
#include "foothold/base/leg.h"           // IWYU pragma: export
#include "foothold/base/option_check.h"  // IWYU pragma: export
#include "foothold/base/parse.h"         // IWYU pragma: export
#include "foothold/base/progress.h"      // IWYU pragma: export
#include "foothold/base/random.h"        // IWYU pragma: export
#include "foothold/base/shipped_data.h"  // IWYU pragma: export
#include "foothold/base/simd.h"          // IWYU pragma: export
#include "foothold/base/statistics.h"    // IWYU pragma: export
