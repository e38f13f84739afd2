#include "foothold/perception/hole_filling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "foothold/base/error.h"

namespace foothold {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Per row, the 1-D distance [cells] from every cell to the nearest cell of the same row with
// site[k] != 0, clamped to `far`.
std::vector<std::int32_t> RowDistance(const std::vector<unsigned char>& site, int cols, int rows,
                                      std::int32_t far) {
  const std::size_t w = static_cast<std::size_t>(cols);
  std::vector<std::int32_t> g(site.size());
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
  return g;
}

// The squared Euclidean distance [cells^2] from cell k to the nearest site, exact up to `radius`
// cells and above radius^2 beyond it, from the row distances `g` (clamped to radius + 1): the
// minimum over the 2 radius + 1 rows within reach. Only the cells asked for are computed, so
// the time follows the unmeasured cells, not the grid.
std::int32_t SquaredDistanceAt(const std::vector<std::int32_t>& g, int cols, int rows, int radius,
                               std::size_t k) {
  const int i = static_cast<int>(k % static_cast<std::size_t>(cols));
  const int j = static_cast<int>(k / static_cast<std::size_t>(cols));
  const std::int32_t far = radius + 1;
  std::int32_t best = far * far;
  const int lo = std::max(0, j - radius), hi = std::min(rows - 1, j + radius);
  for (int jj = lo; jj <= hi; ++jj) {
    const std::int32_t di = g[static_cast<std::size_t>(jj) * static_cast<std::size_t>(cols) +
                              static_cast<std::size_t>(i)];
    best = std::min(best, di * di + (jj - j) * (jj - j));
  }
  return best;
}

// The squared distance [cells^2] from cell k to the nearest cell with site[q] != 0 within the
// (2 radius + 1)^2 window around it, (radius + 1)^2 when none: SquaredDistanceAt without the row
// transform, for a few cells.
std::int32_t WindowSquaredDistance(const std::vector<unsigned char>& site, int cols, int rows,
                                   int radius, std::size_t k) {
  const int i = static_cast<int>(k % static_cast<std::size_t>(cols));
  const int j = static_cast<int>(k / static_cast<std::size_t>(cols));
  std::int32_t best = (radius + 1) * (radius + 1);
  for (int jj = std::max(0, j - radius); jj <= std::min(rows - 1, j + radius); ++jj) {
    const unsigned char* const row = site.data() + static_cast<std::size_t>(jj) * cols;
    for (int ii = std::max(0, i - radius); ii <= std::min(cols - 1, i + radius); ++ii) {
      if (row[ii]) best = std::min(best, (ii - i) * (ii - i) + (jj - j) * (jj - j));
    }
  }
  return best;
}

// Squared distances of `cells` to the nearest site, exact up to `radius`: by windows when the
// cells are few (each window costs (2 radius + 1)^2), else by the row transform (the grid once).
std::vector<std::int32_t> SquaredDistances(const std::vector<unsigned char>& site, int cols,
                                           int rows, int radius,
                                           const std::vector<std::size_t>& cells) {
  std::vector<std::int32_t> d(cells.size());
  const double window = (2.0 * radius + 1.0) * (2.0 * radius + 1.0);
  if (static_cast<double>(cells.size()) * window < static_cast<double>(site.size())) {
    for (std::size_t q = 0; q < cells.size(); ++q) {
      d[q] = WindowSquaredDistance(site, cols, rows, radius, cells[q]);
    }
    return d;
  }
  const std::vector<std::int32_t> g = RowDistance(site, cols, rows, radius + 1);
  for (std::size_t q = 0; q < cells.size(); ++q) {
    d[q] = SquaredDistanceAt(g, cols, rows, radius, cells[q]);
  }
  return d;
}

// The measured flags of the map's cells and its unmeasured cells, in one pass over the moments.
struct Measured {
  std::vector<unsigned char> flags;  // per cell: count > 0
  std::vector<std::size_t> unmeasured;
};
Measured FindMeasured(const ElevationMap& map) {
  const auto& moments = map.all_moments();
  Measured m;
  m.flags.resize(moments.size());
  for (std::size_t k = 0; k < moments.size(); ++k) {
    m.flags[k] = moments[k].count > 0;
    if (!m.flags[k]) m.unmeasured.push_back(k);
  }
  return m;
}

// The cells to fill: unmeasured cells inside the closing of the measured cells with a disk of
// radius `radius` cells, with `d1` the squared distance of each to the nearest measured cell.
std::vector<std::size_t> CellsInHoles(const GridGeometry& g, const Measured& m, double radius,
                                      std::vector<std::int32_t>* d1) {
  const int r = static_cast<int>(std::floor(radius + 1e-9));
  const double r2 = radius * radius + 1e-9;
  // Dilation: the unmeasured cells within the radius of a measured one.
  const std::vector<std::int32_t> d = SquaredDistances(m.flags, g.cols, g.rows, r, m.unmeasured);
  std::vector<std::size_t> outside;  // unmeasured cells beyond the dilated set
  for (std::size_t q = 0; q < m.unmeasured.size(); ++q) {
    if (d[q] > r2) outside.push_back(m.unmeasured[q]);
  }
  // Erosion of the dilated set: keep the cells farther than the radius from every cell outside
  // it (none outside: everything is kept).
  std::vector<std::int32_t> d2;
  if (!outside.empty()) {
    std::vector<unsigned char> site(m.flags.size(), 0);
    for (const std::size_t k : outside) site[k] = 1;
    d2 = SquaredDistances(site, g.cols, g.rows, r, m.unmeasured);
  }
  std::vector<std::size_t> cells;
  for (std::size_t q = 0; q < m.unmeasured.size(); ++q) {
    if (d[q] > r2) continue;  // outside the dilated set itself
    if (!outside.empty() && d2[q] <= r2) continue;
    cells.push_back(m.unmeasured[q]);
    d1->push_back(d[q]);
  }
  return cells;
}

// Heights of `cells` (sorted by distance to the measured cells, nearest first) into z: each the
// weighted mean of its known 8-neighbours; a cell with none known yet waits for the next pass.
// Returns how many got a height.
std::size_t Inpaint(const ElevationMap& map, std::vector<std::size_t> cells,
                    std::vector<double>& z) {
  const GridGeometry& g = map.geometry();
  std::size_t filled = 0;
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
        ++filled;
      } else {
        waiting.push_back(k);
      }
    }
    if (waiting.size() == cells.size()) break;  // cut off from every known cell
    cells = std::move(waiting);
  }
  return filled;
}

}  // namespace

HoleFillStats FillHoles(ElevationMap& map, double max_width_m,
                        std::optional<std::size_t> measured_cells) {
  if (!std::isfinite(max_width_m) || max_width_m < 0.0) {
    std::ostringstream out;
    out << "the hole-filling width must be a finite number of metres >= 0, got " << max_width_m;
    throw InputError(out.str());
  }
  if (!(0.5 * max_width_m / map.resolution_m() <= kMaxHoleFillReachCells)) {
    std::ostringstream out;
    out << "hole filling up to " << max_width_m << " m wide on a map of resolution "
        << map.resolution_m() << " m would reach " << 0.5 * max_width_m / map.resolution_m()
        << " cells, more than the limit of " << kMaxHoleFillReachCells
        << "; give a smaller width (--fill-holes, 0 for none) or a coarser resolution";
    throw InputError(out.str());
  }
  map.ClearFilledLayer();
  const std::size_t cells_total = map.geometry().cell_count();
  HoleFillStats stats;
  // Without a width, or with every cell measured or none, the grid need not be read.
  const std::size_t valid = measured_cells ? *measured_cells : map.valid_cell_count();
  stats.unknown_left = cells_total - valid;
  if (max_width_m == 0.0) return stats;
  std::vector<double> z(cells_total, kNaN);
  if (valid > 0 && valid < cells_total) {
    const Measured measured = FindMeasured(map);
    FOOTHOLD_CHECK(measured.unmeasured.size() == stats.unknown_left,
                   "measured_cells " << valid << " but " << cells_total - measured.unmeasured.size()
                                     << " cells are measured");
    const double radius = 0.5 * max_width_m / map.resolution_m();  // [cells]
    std::vector<std::int32_t> d1;
    const std::vector<std::size_t> holes = CellsInHoles(map.geometry(), measured, radius, &d1);
    // Nearest first; equal distances in row-major order (deterministic).
    std::vector<std::size_t> order(holes.size());
    for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return d1[a] < d1[b]; });
    std::vector<std::size_t> cells(holes.size());
    for (std::size_t q = 0; q < order.size(); ++q) cells[q] = holes[order[q]];
    stats.filled = Inpaint(map, std::move(cells), z);
  }
  stats.unknown_left -= stats.filled;
  map.SetFilledLayer(std::move(z), max_width_m);
  return stats;
}

}  // namespace foothold
