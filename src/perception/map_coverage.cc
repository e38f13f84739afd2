#include "foothold/perception/map_coverage.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/format.h"

namespace foothold {
namespace {

// The measured cells of `map` at m times its resolution: blocks of m x m cells with a point.
std::size_t MeasuredBlocks(const ElevationMap& map, int m) {
  const int bc = (map.cols() + m - 1) / m;
  const int br = (map.rows() + m - 1) / m;
  std::vector<unsigned char> hit(static_cast<std::size_t>(bc) * static_cast<std::size_t>(br), 0);
  const std::vector<CellMoments>& cells = map.all_moments();
  std::size_t n = 0;
  for (int j = 0; j < map.rows(); ++j) {
    const std::size_t row = static_cast<std::size_t>(j / m) * static_cast<std::size_t>(bc);
    const std::size_t base = static_cast<std::size_t>(j) * static_cast<std::size_t>(map.cols());
    for (int i = 0; i < map.cols(); ++i) {
      if (cells[base + static_cast<std::size_t>(i)].count == 0) continue;
      unsigned char& h = hit[row + static_cast<std::size_t>(i / m)];
      n += h == 0;
      h = 1;
    }
  }
  return n;
}

CoverageAt At(const ElevationMap& map, int m, double ground_m2) {
  CoverageAt c;
  c.resolution_m = m * map.resolution_m();
  c.measured_cells = MeasuredBlocks(map, m);
  c.measured_share = std::min(1.0, c.measured_cells * c.resolution_m * c.resolution_m / ground_m2);
  return c;
}

std::size_t MedianPointsPerCell(const ElevationMap& map) {
  std::vector<std::uint32_t> counts;
  for (const CellMoments& c : map.all_moments()) {
    if (c.count > 0) counts.push_back(c.count);
  }
  const auto mid = counts.begin() + static_cast<std::ptrdiff_t>((counts.size() - 1) / 2);
  std::nth_element(counts.begin(), mid, counts.end());
  return *mid;
}

}  // namespace

CoverageReport MeasureCoverage(const ElevationMap& map) {
  FOOTHOLD_CHECK(map.valid_cell_count() > 0, "the coverage of a map without a measured cell");
  const double res = map.resolution_m();
  // The smallest block of whole cells at least kCoverageBlockM wide (1e-9: 0.1 / 0.01 is 10).
  const int k = std::max(1, static_cast<int>(std::ceil(kCoverageBlockM / res - 1e-9)));
  CoverageReport r;
  r.block_m = k * res;
  r.ground_m2 = static_cast<double>(MeasuredBlocks(map, k)) * r.block_m * r.block_m;
  r.at_map = At(map, 1, r.ground_m2);
  r.median_points_per_cell = MedianPointsPerCell(map);
  if (!r.sparse()) return r;
  for (int m = 2; m <= k; ++m) {
    const CoverageAt c = At(map, m, r.ground_m2);
    if (c.measured_share >= kWellMeasuredShare) {
      r.suggested = c;
      break;
    }
  }
  return r;
}

std::string SparseMapWarning(const CoverageReport& report, const ElevationMap& map) {
  if (!report.sparse()) return {};
  const auto percent = [](double share) { return FormatFixed(100.0 * share, 1) + " %"; };
  std::string text = "the points are sparse for " + FormatSignificant(map.resolution_m(), 6) +
                     " m cells: they measure " + percent(report.at_map.measured_share) +
                     " of the ground they reach";
  const std::size_t filled = map.filled_cell_count();
  if (filled > map.valid_cell_count()) {
    text += ", and the hole filling gave more cells a height (" + std::to_string(filled) +
            ") than the points did (" + std::to_string(map.valid_cell_count()) + ")";
  }
  if (report.suggested) {
    text += "; --resolution " + FormatSignificant(report.suggested->resolution_m, 6) +
            " measures " + percent(report.suggested->measured_share);
  }
  return text;
}

}  // namespace foothold
