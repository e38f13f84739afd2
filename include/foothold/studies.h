#pragma once
/// @file
/// Every header of foothold::studies: the stages `foothold demo` and `foothold reproduce` share.
/// Link foothold::studies (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/studies/pipeline.h"  // IWYU pragma: export
