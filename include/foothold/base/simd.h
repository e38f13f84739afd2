#pragma once
/// @file
/// FOOTHOLD_SIMD_CLONES: plain loops (elementwise, no reductions across elements) that get an
/// AVX2 version on x86-64 with GNU C, chosen at load time by the CPU: twice the lanes of the
/// baseline SSE2, the same IEEE operations per element, so the same results (no FMA is enabled,
/// nothing is reassociated). Used by the fast PCA, the region evaluator and the tree ensemble.

#if defined(__x86_64__) && defined(__linux__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__AVX2__)
#define FOOTHOLD_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FOOTHOLD_SIMD_CLONES
#endif
