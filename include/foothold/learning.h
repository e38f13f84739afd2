#pragma once
/// @file
/// Every header of foothold::learning: expert-ordered groups, the ranking SVM, the boosted tree
/// ranker and pairwise accuracy (Section 5), the synthetic expert and its training groups
/// (Section 5.1). Link foothold::learning (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/learning/boosted_ranker.h"     // IWYU pragma: export
#include "foothold/learning/cost_learning.h"      // IWYU pragma: export
#include "foothold/learning/expert_labeling.h"    // IWYU pragma: export
#include "foothold/learning/expert_study.h"       // IWYU pragma: export
#include "foothold/learning/label_group.h"        // IWYU pragma: export
#include "foothold/learning/pairwise_accuracy.h"  // IWYU pragma: export
#include "foothold/learning/ranking_svm.h"        // IWYU pragma: export
#include "foothold/learning/synthetic_expert.h"   // IWYU pragma: export
#include "foothold/learning/training_groups.h"    // IWYU pragma: export
