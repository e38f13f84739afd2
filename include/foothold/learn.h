#pragma once
/// @file
/// Every header of foothold::learn: expert-ordered groups, the ranking SVM and pairwise accuracy
/// (Section 5). Link foothold::learn (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/learn/label_group.h"        // IWYU pragma: export
#include "foothold/learn/pairwise_accuracy.h"  // IWYU pragma: export
#include "foothold/learn/ranking_svm.h"        // IWYU pragma: export
