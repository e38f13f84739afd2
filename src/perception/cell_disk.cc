#include "foothold/perception/cell_disk.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {

CellDisk::CellDisk(double radius_m, double resolution_m)
    : radius_m_(radius_m), resolution_m_(resolution_m) {
  FOOTHOLD_CHECK(std::isfinite(radius_m) && radius_m >= 0.0, "radius " << radius_m);
  FOOTHOLD_CHECK(std::isfinite(resolution_m) && resolution_m > 0.0, "resolution " << resolution_m);
  const double limit = radius_m + kToleranceM;
  const double reach_cells = std::floor(limit / resolution_m);
  if (!(reach_cells <= kMaxReachCells)) {
    std::ostringstream out;
    out.precision(6);
    out << "a disk of radius " << radius_m << " m on a map of resolution " << resolution_m
        << " m would reach " << reach_cells << " cells from its centre, more than the limit of "
        << kMaxReachCells << " cells; use a coarser map (its resolution) or a smaller radius";
    throw InputError(out.str());
  }
  reach_ = static_cast<int>(reach_cells);
  // The same distance test as the literal search (distance of cell centres <= r + 1e-9),
  // evaluated on the offsets; one more cell each way guards the floor above.
  const auto inside = [&](int di, int dj) {
    return std::hypot(di * resolution_m, dj * resolution_m) <= limit;
  };
  while (inside(reach_ + 1, 0)) ++reach_;
  while (reach_ > 0 && !inside(reach_, 0)) --reach_;
  half_widths_.assign(static_cast<std::size_t>(2 * reach_ + 1), 0);
  for (int dj = -reach_; dj <= reach_; ++dj) {
    int w = -1;
    while (inside(w + 1, dj)) ++w;
    FOOTHOLD_CHECK(w >= 0, "row " << dj << " of the disk is empty");
    half_widths_[static_cast<std::size_t>(dj + reach_)] = w;
    for (int di = -w; di <= w; ++di) offsets_.push_back({di, dj});
  }
}

}  // namespace foothold
