#pragma once
/// @file
/// Every header of foothold::expert: the synthetic expert and its training groups (Section 5.1).
/// Link foothold::expert (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/learn/expert/expert_labeling.h"   // IWYU pragma: export
#include "foothold/learn/expert/expert_study.h"      // IWYU pragma: export
#include "foothold/learn/expert/synthetic_expert.h"  // IWYU pragma: export
#include "foothold/learn/expert/training_groups.h"   // IWYU pragma: export
