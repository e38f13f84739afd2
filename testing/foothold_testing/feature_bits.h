#pragma once
/// @file
/// Test helpers of per-frame mapping (foothold/perception/incremental_map.h): a bit-for-bit
/// comparison of two feature maps, and the cells an incremental update must recompute, found the
/// slow way (every touched cell's disk offsets, both radii).

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>

#include "foothold/perception/cell_disk.h"
#include "foothold/perception/feature_map.h"

namespace foothold::test {

/// True when every field of `a` and `b` has the same bits (NaN included).
inline bool SameBits(const PcaResult& a, const PcaResult& b) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  return a.valid == b.valid && a.status == b.status && a.points == b.points &&
         bits(a.normal.x()) == bits(b.normal.x()) && bits(a.normal.y()) == bits(b.normal.y()) &&
         bits(a.normal.z()) == bits(b.normal.z()) && bits(a.curvature) == bits(b.curvature);
}

/// Number of (cell, radius) results of `a` and `b` that differ in any bit (0 when equal), with a
/// failure naming the first one; the grids must match.
inline std::size_t CountBitDifferences(const FeatureMap& a, const FeatureMap& b,
                                       const std::string& label) {
  EXPECT_EQ(a.geometry().cols, b.geometry().cols) << label;
  EXPECT_EQ(a.geometry().rows, b.geometry().rows) << label;
  if (a.geometry().cell_count() != b.geometry().cell_count()) return a.geometry().cell_count();
  std::size_t differ = 0;
  for (std::size_t c = 0; c < a.geometry().cell_count(); ++c) {
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      if (SameBits(a.at_linear(c, k), b.at_linear(c, k))) continue;
      if (differ++ == 0) {
        ADD_FAILURE() << label << ": cell " << c << " radius " << k << ": points "
                      << a.at_linear(c, k).points << " vs " << b.at_linear(c, k).points
                      << ", curvature " << a.at_linear(c, k).curvature << " vs "
                      << b.at_linear(c, k).curvature;
      }
    }
  }
  return differ;
}

/// The cells of `g` whose disk at either radius of `options` holds one of `touched` (linear
/// indices): each touched cell's disk offsets (symmetric), clipped to the grid.
inline std::set<std::size_t> CellsToRecompute(const GridGeometry& g, const FeatureOptions& options,
                                              const std::set<std::size_t>& touched) {
  std::set<std::size_t> out;
  for (const double r : options.radii_m) {
    const CellDisk disk(r, g.resolution_m);
    for (const std::size_t t : touched) {
      const int ti = static_cast<int>(t % static_cast<std::size_t>(g.cols));
      const int tj = static_cast<int>(t / static_cast<std::size_t>(g.cols));
      for (const CellOffset& o : disk.offsets()) {
        const CellIndex c{ti + o.di, tj + o.dj};
        if (g.Contains(c)) out.insert(g.Linear(c));
      }
    }
  }
  return out;
}

}  // namespace foothold::test
