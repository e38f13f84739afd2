#pragma once
/// @file
/// Every header of foothold::label: the label web page for a human expert (Section 5.1).
/// Link foothold::label (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/learning/label/group_view.h"      // IWYU pragma: export
#include "foothold/learning/label/label_api.h"       // IWYU pragma: export
#include "foothold/learning/label/label_guard.h"     // IWYU pragma: export
#include "foothold/learning/label/label_server.h"    // IWYU pragma: export
#include "foothold/learning/label/label_session.h"   // IWYU pragma: export
#include "foothold/learning/label/label_training.h"  // IWYU pragma: export
