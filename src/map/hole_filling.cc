#include "foothold/map/hole_filling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "foothold/core/error.h"

namespace foothold {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Squared Euclidean distance [cells^2] from every cell to the nearest cell with site[k] != 0,
// exact up to `radius` cells and any value above radius^2 beyond it (truncated: the caller only
// compares with radius^2). Rows first (1-D distance, clamped), then the exact minimum over the
// 2R + 1 rows within reach, row by row so the inner loop runs along contiguous memory.
std::vector<std::int32_t> TruncatedSquaredDistance(const std::vector<unsigned char>& site,
                                                   int cols, int rows, int radius) {
  const std::int32_t far = radius + 1;
  const std::size_t w = static_cast<std::size_t>(cols);
  std::vector<std::int32_t> g(site.size());  // 1-D distance along the row, clamped to `far`
  for (int j = 0; j < rows; ++j) {
    std::int32_t* const row = g.data() + static_cast<std::size_t>(j) * w;
    const unsigned char* const s = site.data() + static_cast<std::size_t>(j) * w;
    std::int32_t d = far;
    for (int i = 0; i < cols; ++i) {
      d = s[i] ? 0 : std::min(d + 1, far);
      row[i] = d;
    }
    d = far;
    for (int i = cols - 1; i >= 0; --i) {
      d = s[i] ? 0 : std::min(d + 1, far);
      row[i] = std::min(row[i], d);
    }
  }
  for (std::int32_t& v : g) v *= v;
  const std::int32_t beyond = far * far;
  std::vector<std::int32_t> out(site.size(), beyond);
  for (int j = 0; j < rows; ++j) {
    std::int32_t* const o = out.data() + static_cast<std::size_t>(j) * w;
    const int lo = std::max(0, j - radius), hi = std::min(rows - 1, j + radius);
    for (int jj = lo; jj <= hi; ++jj) {
      const std::int32_t dj2 = (jj - j) * (jj - j);
      const std::int32_t* const in = g.data() + static_cast<std::size_t>(jj) * w;
      for (int i = 0; i < cols; ++i) o[i] = std::min(o[i], in[i] + dj2);
    }
  }
  return out;
}

// The cells to fill: unmeasured cells inside the closing of the measured cells with a disk of
// radius `radius` cells; `d1` receives the squared distance to the nearest measured cell.
std::vector<std::size_t> CellsInHoles(const ElevationMap& map, double radius,
                                      std::vector<std::int32_t>* d1) {
  const GridGeometry& g = map.geometry();
  const int r = static_cast<int>(std::floor(radius + 1e-9));
  const double r2 = radius * radius + 1e-9;
  std::vector<unsigned char> measured(g.cell_count());
  const auto& moments = map.all_moments();
  for (std::size_t k = 0; k < measured.size(); ++k) measured[k] = moments[k].count > 0;
  *d1 = TruncatedSquaredDistance(measured, g.cols, g.rows, r);
  // Erosion of the dilated set: the distance to the nearest cell outside it.
  std::vector<unsigned char> outside(measured.size());
  for (std::size_t k = 0; k < outside.size(); ++k) outside[k] = (*d1)[k] > r2;
  const std::vector<std::int32_t> d2 = TruncatedSquaredDistance(outside, g.cols, g.rows, r);
  std::vector<std::size_t> cells;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    if (!measured[k] && d2[k] > r2) cells.push_back(k);
  }
  return cells;
}

// Heights of `cells` (sorted by distance to the measured cells, nearest first): each the weighted
// mean of its known 8-neighbours; a cell with none known yet waits for the next pass.
std::vector<double> Inpaint(const ElevationMap& map, std::vector<std::size_t> cells) {
  const GridGeometry& g = map.geometry();
  std::vector<double> z(g.cell_count(), kNaN);
  const auto known = [&](std::size_t k) {
    return map.all_moments()[k].count > 0 ? map.GroundElevationLinear(k) : z[k];
  };
  const double kCorner = 1.0 / std::sqrt(2.0);  // a corner neighbour is sqrt(2) cells away
  while (!cells.empty()) {
    std::vector<std::size_t> waiting;
    for (const std::size_t k : cells) {
      const int i = static_cast<int>(k % static_cast<std::size_t>(g.cols));
      const int j = static_cast<int>(k / static_cast<std::size_t>(g.cols));
      double sum = 0.0, weight = 0.0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const CellIndex q{i + di, j + dj};
          if ((di == 0 && dj == 0) || !g.Contains(q)) continue;
          const double v = known(g.Linear(q));
          if (std::isnan(v)) continue;
          const double w = (di != 0 && dj != 0) ? kCorner : 1.0;
          sum += w * v;
          weight += w;
        }
      }
      if (weight > 0.0) {
        z[k] = sum / weight;
      } else {
        waiting.push_back(k);
      }
    }
    if (waiting.size() == cells.size()) break;  // cut off from every known cell
    cells = std::move(waiting);
  }
  return z;
}

}  // namespace

HoleFillStats FillHoles(ElevationMap& map, double max_width_m) {
  if (!std::isfinite(max_width_m) || max_width_m < 0.0) {
    std::ostringstream out;
    out << "the hole-filling width must be a finite number of metres >= 0, got " << max_width_m;
    throw InputError(out.str());
  }
  map.ClearFilledLayer();
  HoleFillStats stats;
  const std::size_t unmeasured = map.geometry().cell_count() - map.valid_cell_count();
  stats.unknown_left = unmeasured;
  if (max_width_m == 0.0 || unmeasured == 0 || unmeasured == map.geometry().cell_count()) {
    return stats;
  }
  const double radius = 0.5 * max_width_m / map.resolution();  // [cells]
  std::vector<std::int32_t> d1;
  std::vector<std::size_t> cells = CellsInHoles(map, radius, &d1);
  // Nearest first; equal distances in row-major order (deterministic).
  std::stable_sort(cells.begin(), cells.end(),
                   [&](std::size_t a, std::size_t b) { return d1[a] < d1[b]; });
  std::vector<double> z = Inpaint(map, std::move(cells));
  std::size_t filled = 0;
  for (const double v : z) filled += !std::isnan(v);
  stats.filled = filled;
  stats.unknown_left = unmeasured - filled;
  map.SetFilledLayer(std::move(z), max_width_m);
  return stats;
}

}  // namespace foothold
