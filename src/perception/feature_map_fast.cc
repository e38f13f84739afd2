// The fast PCA: per-cell moments combined over the disk of cells with exact local shifts, then a
// closed-form 3x3 eigen solver. The row-span engine it runs on is disk_pca_rows.cc. Numerics:
// docs/FEATURES.md, "Fast implementation".
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/disk_pca_rows.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/symmetric_eigen3.h"

namespace foothold {

namespace {

// Point moments of a set of cells about one local origin: x, y relative to a cell centre, z
// relative to the map's z_ref. The count is a double so the hot loop stays in one unit.
struct Moments {
  double n{0}, sx{0}, sy{0}, sz{0}, sxx{0}, sxy{0}, sxz{0}, syy{0}, syz{0}, szz{0};
};

// Adds cell moments `c` whose origin lies at dx [m] along x from this accumulator's origin:
// sum (x + dx)^2 = sxx + 2 dx sx + n dx^2 (parallel axis). All terms are of the size of the
// result (|x| <= res / 2 <= |dx| or dx = 0), so nothing cancels.
inline void AddShiftedX(Moments& acc, const CellMoments& c, double dx) {
  const double n = static_cast<double>(c.count);
  acc.n += n;
  acc.sx += c.sx + n * dx;
  acc.sy += c.sy;
  acc.sz += c.sz;
  acc.sxx += c.sxx + dx * (2.0 * c.sx + n * dx);
  acc.sxy += c.sxy + dx * c.sy;
  acc.sxz += c.sxz + dx * c.sz;
  acc.syy += c.syy;
  acc.syz += c.syz;
  acc.szz += c.szz;
}

// Adds moments `h` whose origin lies at dy [m] along y from this accumulator's origin.
inline void AddShiftedY(Moments& acc, const Moments& h, double dy) {
  acc.n += h.n;
  acc.sx += h.sx;
  acc.sy += h.sy + h.n * dy;
  acc.sz += h.sz;
  acc.sxx += h.sxx;
  acc.sxy += h.sxy + dy * h.sx;
  acc.sxz += h.sxz;
  acc.syy += h.syy + dy * (2.0 * h.sy + h.n * dy);
  acc.syz += h.syz + dy * h.sz;
  acc.szz += h.szz;
}

// The scatter matrix A^T A (Eq. 15) from raw moments about any origin, then Eq. 16-18.
PcaResult PcaFromMoments(const Moments& m) {
  const auto points = static_cast<std::uint32_t>(m.n);
  if (points < kPcaMinPoints) return internal::InvalidPca(points, PcaStatus::kTooFewPoints);
  const double inv_n = 1.0 / m.n;
  const double mx = m.sx * inv_n, my = m.sy * inv_n, mz = m.sz * inv_n;
  const double cxx = m.sxx - mx * m.sx;
  const double cxy = m.sxy - mx * m.sy;
  const double cxz = m.sxz - mx * m.sz;
  const double cyy = m.syy - my * m.sy;
  const double cyz = m.syz - my * m.sz;
  const double czz = m.szz - mz * m.sz;
  const auto e = internal::SolveSymmetricEigen3(cxx, cxy, cxz, cyy, cyz, czz);
  const double trace = cxx + cyy + czz;
  const double frobenius =
      std::sqrt(cxx * cxx + cyy * cyy + czz * czz + 2.0 * (cxy * cxy + cxz * cxz + cyz * cyz));
  return internal::FinishPca(points, e.l1, e.l2, e.l3, e.v1, trace, frobenius);
}

}  // namespace

FeatureMap ComputeFeatureMapFast(const ElevationMap& map, const FeatureOptions& options,
                                 int threads) {
  options.Validate();
  FeatureMap out(map.geometry(), options);
  if (map.rows() == 0 || map.cols() == 0) return out;
  // Rows [j0, j1) of `out`, whole rows.
  const auto compute_rows = [&](int j0, int j1) {
    internal::DiskPcaRows engine(options, map.resolution_m());
    const std::vector<int> lo(static_cast<std::size_t>(j1 - j0), 0);
    const std::vector<int> hi(static_cast<std::size_t>(j1 - j0), map.cols());
    engine.Compute(map, j0, j1, lo.data(), hi.data(),
                   &out.mutable_at_linear(static_cast<std::size_t>(j0) * map.cols(), 0));
  };
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::clamp(n, 1, map.rows());
  if (n == 1) {
    compute_rows(0, map.rows());
    return out;
  }
  // Bands of whole rows; each thread rebuilds the span sums of its `reach` halo rows, which
  // costs little and keeps the threads independent (they write disjoint cells).
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) {
    const int j0 = static_cast<int>(static_cast<long long>(map.rows()) * t / n);
    const int j1 = static_cast<int>(static_cast<long long>(map.rows()) * (t + 1) / n);
    pool.emplace_back([&, t, j0, j1] {
      try {
        compute_rows(j0, j1);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

PcaResult ComputeCellPcaFast(const ElevationMap& map, CellIndex cell, double radius_m) {
  const GridGeometry& g = map.geometry();
  FOOTHOLD_CHECK(g.Contains(cell), "cell (" << cell.i << "," << cell.j << ") off the " << g.cols
                                            << "x" << g.rows << " map");
  FOOTHOLD_CHECK(std::isfinite(radius_m) && radius_m >= 0.0, "radius " << radius_m);
  const CellDisk disk(radius_m, g.resolution_m);
  const auto& cells = map.all_moments();
  Moments m;
  for (int dj = -disk.reach(); dj <= disk.reach(); ++dj) {
    const int j = cell.j + dj;
    if (j < 0 || j >= g.rows) continue;
    const int w = disk.half_width(dj);
    Moments row;
    for (int di = std::max(-w, -cell.i); di <= std::min(w, g.cols - 1 - cell.i); ++di) {
      AddShiftedX(row, cells[g.Linear({cell.i + di, j})], di * g.resolution_m);
    }
    AddShiftedY(m, row, dj * g.resolution_m);
  }
  return PcaFromMoments(m);
}

}  // namespace foothold
