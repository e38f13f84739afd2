#pragma once
/// @file
/// The disk of cells searched around a cell for a radius (Fig. 5, docs/FEATURES.md, "Validity"):
/// every cell whose centre lies within r + 1e-9 of the centre of the query cell.

#include <vector>

namespace foothold {

/// Offset of a neighbour cell from the query cell, in cells.
struct CellOffset {
  int di{0};  ///< Along x (i).
  int dj{0};  ///< Along y (j).
};

/// The cells within `radius_m` of a cell centre on a grid of cell side `resolution_m`, as a list
/// of offsets and as one span of columns per row.
class CellDisk {
 public:
  /// Distance tolerance of docs/FEATURES.md, "Validity" [m].
  static constexpr double kToleranceM = 1e-9;

  /// Largest reach of a disk [cells]: a 1 m radius (kMaxSelectionRadiusM) on a 1 mm map, a disk
  /// of 3.1e6 cells. A map finer than its radii need (1e-12 m cells) would otherwise ask for a
  /// disk of 1e21 cells.
  static constexpr int kMaxReachCells = 1000;

  /// Precondition: radius_m >= 0 and resolution_m > 0, both finite (checked). Throws InputError
  /// naming the radius and the resolution when the disk would reach more than kMaxReachCells.
  CellDisk(double radius_m, double resolution_m);

  double radius_m() const { return radius_m_; }
  double resolution_m() const { return resolution_m_; }
  /// Largest |dj| (and |di|) in the disk, in cells.
  int reach() const { return reach_; }
  /// Half-width of the span in row dj: the disk holds (di, dj) for |di| <= half_width(dj);
  /// precondition |dj| <= reach().
  int half_width(int dj) const { return half_widths_[static_cast<std::size_t>(dj + reach_)]; }
  /// All offsets, row by row (dj ascending, then di ascending).
  const std::vector<CellOffset>& offsets() const { return offsets_; }
  /// Number of cells: 13 for r = 2 cm and 81 for r = 5 cm at 1 cm cells (docs/FEATURES.md,
  /// "Validity").
  std::size_t size() const { return offsets_.size(); }

 private:
  double radius_m_;
  double resolution_m_;
  int reach_{0};
  std::vector<int> half_widths_;  // index dj + reach_
  std::vector<CellOffset> offsets_;
};

}  // namespace foothold
