#pragma once
/// @file
/// The engine of the fast PCA (docs/FEATURES.md, "Fast implementation"): span sums of the map's
/// cell moments along rows, summed over the rows of each disk with exact shifts in local frames,
/// then the row-batched closed-form solver. ComputeFeatureMapFast runs it over whole map rows and
/// the region evaluator (region_features.h) over the column spans of a candidate region; both get
/// the same arithmetic for a cell whatever the span it sits in.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "foothold/base/simd.h"  // FOOTHOLD_SIMD_CLONES
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/pca.h"

namespace foothold::internal {

/// The disks of the radii of a FeatureOptions on one grid and the widths they need.
struct FeatureDisks {
  /// Precondition: valid options (FeatureOptions::Validate) and resolution_m > 0.
  FeatureDisks(const FeatureOptions& options, double resolution_m);

  std::array<CellDisk, kFeatureRadiusCount> disk;
  int reach{0};      ///< Largest reach over the disks [cells].
  int max_width{0};  ///< Largest half-width of a row over the disks [cells].
};

/// Row-batched PCA from per-cell moments: the scatter matrices (Eq. 15) and the algorithm of
/// SolveSymmetricEigen3 for a row of cells at once, one stage at a time, so that independent
/// cells fill the pipeline and the arithmetic vectorises; the per-cell tail (validity, the choice
/// of cross product, FinishPca) is scalar. Same results as the scalar solver to rounding (tested).
class PcaBatch {
 public:
  /// Room for `capacity` cells; Run grows it when given more.
  explicit PcaBatch(std::size_t capacity = 0);

  /// Moments of `n` cells as ten component arrays m[0..9] (count, sx, sy, sz, sxx, sxy, sxz,
  /// syy, syz, szz about each cell's own origin); the result of cell i goes to out[i * stride].
  void Run(const double* const* m, std::size_t n, PcaResult* out, std::size_t stride);

 private:
  void Reserve(std::size_t n);

  Eigen::ArrayXd cxx_, cxy_, cxz_, cyy_, cyz_, czz_, c0_, c1_, c2_, l1_, step_, l2_, l3_,
      frobenius_, f_, df_;
};

/// Workspace of the row-span PCA (docs/FEATURES.md, "Row spans"): reusable across calls, so a
/// loop that evaluates many regions allocates only while the regions grow.
class DiskPcaRows {
 public:
  /// Precondition: valid options and resolution_m > 0 (checked).
  DiskPcaRows(const FeatureOptions& options, double resolution_m);

  const FeatureDisks& disks() const { return disks_; }
  double resolution_m() const { return resolution_m_; }

  /// PCA at every radius index k of the cells (i, j), j in [j_begin, j_end), i in
  /// [i_lo[j - j_begin], i_hi[j - j_begin]) (a row with i_lo >= i_hi is skipped), row after row:
  /// cell number n of that sequence at radius index k goes to out[n * kFeatureRadiusCount + k]
  /// (for whole rows of the map, the layout of FeatureMap). The disks take every cell of the map
  /// within reach, also beyond the spans. Preconditions (checked): the map's resolution is
  /// resolution_m(), 0 <= j_begin <= j_end <= rows, 0 <= i_lo, i_hi <= cols.
  void Compute(const ElevationMap& map, int j_begin, int j_end, const int* i_lo, const int* i_hi,
               PcaResult* out);

 private:
  // The steps of Compute and their parts (disk_pca_rows.cc).
  struct Window;
  Window FindWindow(int cols, int j_begin, int j_end, const int* i_lo, const int* i_hi) const;
  void ReserveWorkspace(Window& win);
  void FindRingSpans(int rows, int j_begin, int j_end, const int* i_lo, const int* i_hi,
                     Window& win);
  double* SpanSums(const Window& win, int row, int w, int m);
  int FillRing(const ElevationMap& map, const Window& win, int j, int built);
  void BuildRingRow(const ElevationMap& map, const Window& win, int row);
  void LoadCellRow(const ElevationMap& map, const Window& win, int row, int lo, int hi, int wneed);
  void AddSpanSums(const Window& win, int row, int lo, int hi, int wneed);
  void SumDisks(const Window& win, int rows, int j, std::size_t first, std::size_t n,
                std::size_t filled);
  void Flush(const Window& win, PcaResult* out, std::size_t& filled, std::size_t& flushed);

  FeatureDisks disks_;
  double resolution_m_;
  std::vector<double> cell_;   // one padded row of cell moments, per component
  std::vector<double> spans_;  // ring of span sums: [slot][width][component][column]
  std::vector<double> acc_;    // disk sums of a batch of cells: [radius][component][cell]
  std::vector<int> ring_lo_, ring_hi_, ring_width_;
  PcaBatch batch_;
};

}  // namespace foothold::internal
