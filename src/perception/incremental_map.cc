// Per-frame mapping: moments of the touched cells, then the fast PCA of the cells whose disks
// hold them, by row spans on the engine of ComputeFeatureMapFast (disk_pca_rows.h).
#include "foothold/perception/incremental_map.h"

#include <algorithm>
#include <utility>

#include "foothold/io/point_cloud.h"

namespace foothold {

AddPointsStats& AddPointsStats::operator+=(const AddPointsStats& o) {
  points_in += o.points_in;
  added += o.added;
  non_finite += o.non_finite;
  off_grid += o.off_grid;
  return *this;
}

IncrementalMap::IncrementalMap(ElevationMap map, const FeatureOptions& options, int threads)
    : map_(std::move(map)),
      features_(ComputeFeatureMapFast(map_, options, threads)),
      engine_(options, map_.resolution_m()) {
  // A cell's features change when a touched cell lies in one of its disks; the disks are
  // symmetric, so those cells are the touched cells dilated by the union of the disks.
  const internal::FeatureDisks& d = engine_.disks();
  reach_width_.assign(static_cast<std::size_t>(2 * d.reach + 1), -1);
  for (const CellDisk& disk : d.disk) {
    for (int dj = -disk.reach(); dj <= disk.reach(); ++dj) {
      int& w = reach_width_[static_cast<std::size_t>(dj + d.reach)];
      w = std::max(w, disk.half_width(dj));
    }
  }
  const std::size_t rows = static_cast<std::size_t>(map_.rows());
  touched_.assign(map_.geometry().cell_count(), 0);
  dirty_.assign(map_.geometry().cell_count(), 0);
  touched_lo_.assign(rows, map_.cols());
  touched_hi_.assign(rows, 0);
  dirty_lo_.assign(rows, map_.cols());
  dirty_hi_.assign(rows, 0);
  touched_j0_ = map_.rows();
}

AddPointsStats IncrementalMap::AddPoints(std::span<const Eigen::Vector3d> points_W) {
  AddPointsStats s;
  s.points_in = points_W.size();
  const GridGeometry& g = map_.geometry();
  for (const Eigen::Vector3d& p : points_W) {
    if (!(p.array().abs() <= kMaxPointCoordinateM).all()) {  // NaN fails the comparison
      ++s.non_finite;
      continue;
    }
    const auto c = g.CellAt(p.head<2>());
    if (!c) {
      ++s.off_grid;
      continue;
    }
    map_.AddPoint(p);  // the same cell: AddPoint and CellAt share the index rule
    MarkTouched(g.Linear(*c), c->i, c->j);
    ++s.added;
  }
  totals_ += s;
  return s;
}

void IncrementalMap::MarkTouched(std::size_t cell, int i, int j) {
  if (touched_[cell]) return;
  touched_[cell] = 1;
  ++pending_;
  const auto r = static_cast<std::size_t>(j);
  touched_lo_[r] = std::min(touched_lo_[r], i);
  touched_hi_[r] = std::max(touched_hi_[r], i + 1);
  touched_j0_ = std::min(touched_j0_, j);
  touched_j1_ = std::max(touched_j1_, j + 1);
}

std::size_t IncrementalMap::UpdateFeatures() {
  if (pending_ == 0) return 0;
  DilateTouchedRows();
  CollectDirtyRuns();
  std::size_t recomputed = 0;
  for (int rank = 0; rank <= max_rank_; ++rank) recomputed += RecomputeRank(rank);
  ClearMarks();
  return recomputed;
}

// Marks dirty every cell within the union of the disks of a touched cell, row after row.
void IncrementalMap::DilateTouchedRows() {
  const int reach = engine_.disks().reach;
  dirty_j0_ = std::max(0, touched_j0_ - reach);
  dirty_j1_ = std::min(map_.rows(), touched_j1_ + reach);
  for (int j = touched_j0_; j < touched_j1_; ++j) DilateRow(j);
}

// The touched cells of row j, a run at a time: run [a, b) widens to [a - w, b + w) in row
// j + dj, w the half-width of the union of the disks in row dj. The widened runs that overlap or
// abut in a row are marked at once (widened_: the run being extended, per row).
void IncrementalMap::DilateRow(int j) {
  const int reach = engine_.disks().reach;
  const int cols = map_.cols();
  const int r0 = std::max(0, j - reach), r1 = std::min(map_.rows(), j + reach + 1);
  widened_.assign(static_cast<std::size_t>(r1 - r0), {0, 0});
  const std::uint8_t* t = touched_.data() + map_.geometry().Linear({0, j});
  for (int a = touched_lo_[static_cast<std::size_t>(j)],
           hi = touched_hi_[static_cast<std::size_t>(j)];
       a < hi;) {
    if (!t[a]) {
      ++a;
      continue;
    }
    int b = a;
    while (b < hi && t[b]) ++b;
    for (int r = r0; r < r1; ++r) {
      const int w = reach_width_[static_cast<std::size_t>(r - j + reach)];
      const int x0 = std::max(0, a - w), x1 = std::min(cols, b + w);
      auto& [p0, p1] = widened_[static_cast<std::size_t>(r - r0)];
      if (p0 < p1 && x0 <= p1) {
        p1 = x1;
        continue;
      }
      MarkDirty(r, p0, p1);
      p0 = x0;
      p1 = x1;
    }
    a = b;
  }
  for (int r = r0; r < r1; ++r) {
    const auto [p0, p1] = widened_[static_cast<std::size_t>(r - r0)];
    MarkDirty(r, p0, p1);
  }
}

// Marks cells [x0, x1) of row j dirty (nothing when x0 >= x1).
void IncrementalMap::MarkDirty(int j, int x0, int x1) {
  if (x0 >= x1) return;
  std::fill_n(dirty_.begin() + static_cast<std::ptrdiff_t>(map_.geometry().Linear({x0, j})),
              x1 - x0, std::uint8_t{1});
  const auto q = static_cast<std::size_t>(j);
  dirty_lo_[q] = std::min(dirty_lo_[q], x0);
  dirty_hi_[q] = std::max(dirty_hi_[q], x1);
}

// The dirty cells as runs, row after row; a run's rank counts the runs before it in its row.
void IncrementalMap::CollectDirtyRuns() {
  runs_.clear();
  max_rank_ = 0;
  for (int j = dirty_j0_; j < dirty_j1_; ++j) {
    const std::uint8_t* d = dirty_.data() + map_.geometry().Linear({0, j});
    int rank = 0;
    for (int a = dirty_lo_[static_cast<std::size_t>(j)],
             hi = dirty_hi_[static_cast<std::size_t>(j)];
         a < hi;) {
      if (!d[a]) {
        ++a;
        continue;
      }
      int b = a;
      while (b < hi && d[b]) ++b;
      runs_.push_back({j, a, b, rank});
      max_rank_ = std::max(max_rank_, rank++);
      a = b;
    }
  }
}

// Recomputes the runs of one rank (at most one per row) in one pass of the engine and copies the
// results into the feature map; returns the number of cells.
std::size_t IncrementalMap::RecomputeRank(int rank) {
  const auto rows = static_cast<std::size_t>(dirty_j1_ - dirty_j0_);
  span_lo_.assign(rows, 0);
  span_hi_.assign(rows, 0);
  std::size_t cells = 0;
  for (const Run& run : runs_) {
    if (run.rank != rank) continue;
    span_lo_[static_cast<std::size_t>(run.j - dirty_j0_)] = run.lo;
    span_hi_[static_cast<std::size_t>(run.j - dirty_j0_)] = run.hi;
    cells += static_cast<std::size_t>(run.hi - run.lo);
  }
  scratch_.resize(cells * kFeatureRadiusCount);
  engine_.Compute(map_, dirty_j0_, dirty_j1_, span_lo_.data(), span_hi_.data(), scratch_.data());
  const PcaResult* from = scratch_.data();
  for (const Run& run : runs_) {
    if (run.rank != rank) continue;
    const std::size_t n = static_cast<std::size_t>(run.hi - run.lo) * kFeatureRadiusCount;
    std::copy_n(from, n, &features_.mutable_at_linear(map_.geometry().Linear({run.lo, run.j}), 0));
    from += n;
  }
  return cells;
}

void IncrementalMap::ClearMarks() {
  const GridGeometry& g = map_.geometry();
  const auto clear = [&](std::vector<std::uint8_t>& mask, std::vector<int>& lo,
                         std::vector<int>& hi, int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      const auto q = static_cast<std::size_t>(j);
      if (lo[q] < hi[q]) {
        std::fill_n(mask.begin() + static_cast<std::ptrdiff_t>(g.Linear({lo[q], j})), hi[q] - lo[q],
                    std::uint8_t{0});
      }
      lo[q] = g.cols;
      hi[q] = 0;
    }
  };
  clear(touched_, touched_lo_, touched_hi_, touched_j0_, touched_j1_);
  clear(dirty_, dirty_lo_, dirty_hi_, dirty_j0_, dirty_j1_);
  touched_j0_ = g.rows;
  touched_j1_ = 0;
  pending_ = 0;
}

}  // namespace foothold
