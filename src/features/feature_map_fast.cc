// The fast PCA: per-cell moments combined over the disk of cells with exact local shifts, then a
// closed-form 3x3 eigen solver. Numerics: docs/FEATURES.md, "Fast path".
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "foothold/core/error.h"
#include "foothold/features/cell_disk.h"
#include "foothold/features/feature_map.h"
#include "foothold/features/symmetric_eigen3.h"

// Tells the compiler that a loop's arrays do not overlap, so that it vectorises it.
#if defined(__clang__)
#define FOOTHOLD_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define FOOTHOLD_IVDEP _Pragma("GCC ivdep")
#else
#define FOOTHOLD_IVDEP
#endif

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

// Halley steps of the row-batched solver, run on every lane (on rough terrain three leave
// no lane to the fallback measurably); a lane whose last step is not below
// kBatchSettled * trace (or that fails any other check of SolveSymmetricEigen3) is redone by the
// scalar solver. With cubic convergence such a last step leaves an error far below rounding.
constexpr int kBatchHalleySteps = 3;
constexpr double kBatchSettled = 1e-9;

// Row-batched PCA: the scatter matrices and SolveSymmetricEigen3's algorithm for a whole row of
// cells at once, one stage at a time, so that independent cells fill the pipeline and the
// arithmetic vectorises (the scalar solver is one long dependency chain per cell). The final
// per-cell step is scalar: validity, the choice of cross product, FinishPca. Same results as
// PcaFromMoments to rounding (tested).
class PcaBatch {
 public:
  explicit PcaBatch(std::size_t n)
      : cxx_(n),
        cxy_(n),
        cxz_(n),
        cyy_(n),
        cyz_(n),
        czz_(n),
        c0_(n),
        c1_(n),
        c2_(n),
        l1_(n),
        step_(n),
        l2_(n),
        l3_(n),
        frobenius_(n),
        f_(n),
        df_(n) {}

  // Moments of n cells in component arrays (see Component), results to out[i * stride].
  void Run(const double* const* m, std::size_t n, PcaResult* out, std::size_t stride) {
    using Row = Eigen::Map<const Eigen::ArrayXd>;
    const auto c = [&](int k) { return Row(m[k], static_cast<Eigen::Index>(n)); };
    const Eigen::Index len = static_cast<Eigen::Index>(n);
    auto cxx = cxx_.head(len), cxy = cxy_.head(len), cxz = cxz_.head(len), cyy = cyy_.head(len),
         cyz = cyz_.head(len), czz = czz_.head(len), c0 = c0_.head(len), c1 = c1_.head(len),
         c2 = c2_.head(len), l = l1_.head(len), step = step_.head(len), l2 = l2_.head(len),
         l3 = l3_.head(len), frobenius = frobenius_.head(len);
    // Eq. 15 from the moments (as PcaFromMoments). Lanes with no points give NaN, skipped below.
    auto f = f_.head(len), df = df_.head(len);
    {
      auto& inv_n = f;  // scratch: evaluated once, not per use
      inv_n = c(0).inverse();
      cxx = c(4) - (c(1) * inv_n) * c(1);
      cxy = c(5) - (c(1) * inv_n) * c(2);
      cxz = c(6) - (c(1) * inv_n) * c(3);
      cyy = c(7) - (c(2) * inv_n) * c(2);
      cyz = c(8) - (c(2) * inv_n) * c(3);
      czz = c(9) - (c(3) * inv_n) * c(3);
    }
    c2 = cxx + cyy + czz;
    c1 = cxx * cyy - cxy * cxy + cxx * czz - cxz * cxz + cyy * czz - cyz * cyz;
    c0 = cxx * (cyy * czz - cyz * cyz) - cxy * (cxy * czz - cyz * cxz) +
         cxz * (cxy * cyz - cyy * cxz);
    frobenius =
        (cxx * cxx + cyy * cyy + czz * czz + 2.0 * (cxy * cxy + cxz * cxz + cyz * cyz)).sqrt();
    l = c0 / c1;
    for (int k = 0; k < kBatchHalleySteps; ++k) {
      f = c0 - l * (c1 - l * (c2 - l));
      df = -c1 + l * (2.0 * c2 - 3.0 * l);
      step = 2.0 * f * df / (2.0 * df * df - f * (2.0 * c2 - 6.0 * l));
      l -= step;
    }
    {
      const auto sum = c2 - l;
      l2 = c1 - l * sum;  // the product l2 l3 for now
      l3 = 0.5 * (sum + (sum * sum - 4.0 * l2).max(0.0).sqrt());
      l2 = l2 / l3;
    }
    for (std::size_t i = 0; i < n; ++i) {
      PcaResult& r = out[i * stride];
      const auto points = static_cast<std::uint32_t>(m[0][i]);
      if (points < kPcaMinPoints) {
        r = internal::InvalidPca(points, PcaStatus::kTooFewPoints);
        continue;
      }
      const double a00 = cxx_[i], a01 = cxy_[i], a02 = cxz_[i], a11 = cyy_[i], a12 = cyz_[i],
                   a22 = czz_[i], trace = c2_[i], l1 = l1_[i];
      const bool settled = c1_[i] > internal::kEigenRankTwoFloor * trace * trace &&
                           std::abs(step_[i]) <= kBatchSettled * trace && std::isfinite(l1) &&
                           l2_[i] - l1 >= internal::kEigenJacobiGap * (l3_[i] - l1);
      if (!settled) {
        const auto e = internal::SolveSymmetricEigen3(a00, a01, a02, a11, a12, a22);
        r = internal::FinishPca(points, e.l1, e.l2, e.l3, e.v1, trace, frobenius_[i]);
        continue;
      }
      // SolveSymmetricEigen3's eigenvector: the largest cross product of rows of A - l1 I.
      const Eigen::Vector3d r0(a00 - l1, a01, a02), r1(a01, a11 - l1, a12), r2(a02, a12, a22 - l1);
      const Eigen::Vector3d x01 = r0.cross(r1), x02 = r0.cross(r2), x12 = r1.cross(r2);
      const double n01 = x01.squaredNorm(), n02 = x02.squaredNorm(), n12 = x12.squaredNorm();
      Eigen::Vector3d v;
      if (n01 >= n02 && n01 >= n12) {
        v = x01 * (1.0 / std::sqrt(n01));
      } else if (n02 >= n12) {
        v = x02 * (1.0 / std::sqrt(n02));
      } else {
        v = x12 * (1.0 / std::sqrt(n12));
      }
      const double e2 = std::clamp(l2_[i], l1, l3_[i]);
      r = internal::FinishPca(points, l1, e2, std::max(l3_[i], e2), v, trace, frobenius_[i]);
    }
  }

 private:
  Eigen::ArrayXd cxx_, cxy_, cxz_, cyy_, cyz_, czz_, c0_, c1_, c2_, l1_, step_, l2_, l3_,
      frobenius_, f_, df_;
};

// Both disks of a FeatureMap and the widths they need.
struct Disks {
  std::array<CellDisk, kFeatureRadiusCount> disk;
  int reach{0};      // max reach over the disks
  int max_width{0};  // max half-width over the disks
};

Disks MakeDisks(const FeatureOptions& options, double resolution) {
  Disks d{{CellDisk(options.radii_m[0], resolution), CellDisk(options.radii_m[1], resolution)}};
  for (const auto& disk : d.disk) {
    d.reach = std::max(d.reach, disk.reach());
    for (int dj = -disk.reach(); dj <= disk.reach(); ++dj) {
      d.max_width = std::max(d.max_width, disk.half_width(dj));
    }
  }
  return d;
}

// Moment components of the structure-of-arrays rows below (one array per component).
enum Component : int { kN, kSx, kSy, kSz, kSxx, kSxy, kSxz, kSyy, kSyz, kSzz, kComponents };

// Computes rows [j_begin, j_end) of `out`. Keeps a ring of horizontal span sums
// H_w(i, row) = moments of cells (i - w .. i + w, row) about the centre of (i, row), for every
// half-width w <= max_width and the rows within reach of the current one, then sums the spans
// of each disk's rows about the query centre (DESIGN.md 3.4 disk = one span per row). Arrays
// are per component and contiguous along i so that the compiler vectorises across cells.
void ComputeRows(const ElevationMap& map, const Disks& disks, int j_begin, int j_end,
                 FeatureMap& out) {
  const std::size_t cols = static_cast<std::size_t>(map.cols());
  const int rows = map.rows();
  const double res = map.resolution();
  const auto& cells = map.all_moments();
  const int wmax = disks.max_width;
  const std::size_t pad = static_cast<std::size_t>(wmax);
  const std::size_t stride = cols + 2 * pad;  // padded cell row: zeros beyond both edges
  const int ring = 2 * disks.reach + 1;
  const std::size_t width_stride = kComponents * cols;
  const std::size_t row_stride = static_cast<std::size_t>(wmax + 1) * width_stride;
  std::vector<double> cell(kComponents * stride, 0.0);
  std::vector<double> spans(row_stride * static_cast<std::size_t>(ring));
  std::vector<double> acc(kComponents * cols);
  PcaBatch batch(cols);
  // H_w of `row`, component m, at column 0.
  const auto span = [&](int row, int w, int m) {
    return spans.data() + static_cast<std::size_t>(row % ring) * row_stride +
           static_cast<std::size_t>(w) * width_stride + static_cast<std::size_t>(m) * cols;
  };
  const auto build_row = [&](int row) {
    const CellMoments* c = cells.data() + static_cast<std::size_t>(row) * cols;
    double* const cn = cell.data() + pad;  // column i of component m at cn[m * stride + i]
    for (std::size_t i = 0; i < cols; ++i) {
      const CellMoments& m = c[i];
      cn[kN * stride + i] = static_cast<double>(m.count);
      cn[kSx * stride + i] = m.sx;
      cn[kSy * stride + i] = m.sy;
      cn[kSz * stride + i] = m.sz;
      cn[kSxx * stride + i] = m.sxx;
      cn[kSxy * stride + i] = m.sxy;
      cn[kSxz * stride + i] = m.sxz;
      cn[kSyy * stride + i] = m.syy;
      cn[kSyz * stride + i] = m.syz;
      cn[kSzz * stride + i] = m.szz;
    }
    for (int m = 0; m < kComponents; ++m) {
      std::copy_n(cn + m * stride, cols, span(row, 0, m));
    }
    for (int w = 1; w <= wmax; ++w) {
      // Add cells i - w and i + w, whose centres lie dx = -+ w res from the centre of i
      // (AddShiftedX, both at once; the padding supplies zeros beyond the edges).
      const double dx = w * res;
      const double* l = cn - w;  // component m of cell i - w at l[m * stride + i]
      const double* r = cn + w;
      const double* p = span(row, w - 1, 0);  // component m of H_{w-1} at p[m * cols + i]
      double* h = span(row, w, 0);
      const std::size_t c = cols, t = stride;
      FOOTHOLD_IVDEP
      for (std::size_t i = 0; i < c; ++i) {
        const double ln = l[kN * t + i], rn = r[kN * t + i];
        const double lsx = l[kSx * t + i], rsx = r[kSx * t + i];
        const double lsy = l[kSy * t + i], rsy = r[kSy * t + i];
        const double lsz = l[kSz * t + i], rsz = r[kSz * t + i];
        h[kN * c + i] = p[kN * c + i] + (ln + rn);
        h[kSx * c + i] = p[kSx * c + i] + (lsx + rsx) + dx * (rn - ln);
        h[kSy * c + i] = p[kSy * c + i] + (lsy + rsy);
        h[kSz * c + i] = p[kSz * c + i] + (lsz + rsz);
        h[kSxx * c + i] = p[kSxx * c + i] + (l[kSxx * t + i] + r[kSxx * t + i]) +
                          dx * (2.0 * (rsx - lsx) + dx * (ln + rn));
        h[kSxy * c + i] = p[kSxy * c + i] + (l[kSxy * t + i] + r[kSxy * t + i]) + dx * (rsy - lsy);
        h[kSxz * c + i] = p[kSxz * c + i] + (l[kSxz * t + i] + r[kSxz * t + i]) + dx * (rsz - lsz);
        h[kSyy * c + i] = p[kSyy * c + i] + (l[kSyy * t + i] + r[kSyy * t + i]);
        h[kSyz * c + i] = p[kSyz * c + i] + (l[kSyz * t + i] + r[kSyz * t + i]);
        h[kSzz * c + i] = p[kSzz * c + i] + (l[kSzz * t + i] + r[kSzz * t + i]);
      }
    }
  };
  const int first = std::max(0, j_begin - disks.reach);
  int built = first;  // rows [first, built) are in the ring
  for (int j = j_begin; j < j_end; ++j) {
    const int need = std::min(rows, j + disks.reach + 1);
    for (; built < need; ++built) build_row(built);
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      const CellDisk& disk = disks.disk[static_cast<std::size_t>(k)];
      std::fill(acc.begin(), acc.end(), 0.0);
      const int dj_lo = std::max(-disk.reach(), -j);
      const int dj_hi = std::min(disk.reach(), rows - 1 - j);
      for (int dj = dj_lo; dj <= dj_hi; ++dj) {
        // Span sums of row j + dj, whose centres lie dy = dj res from row j (AddShiftedY).
        const int w = disk.half_width(dj);
        const int row = j + dj;
        const double dy = dj * res;
        const double* h = span(row, w, 0);  // components at h + m * cols
        double* a = acc.data();
        const std::size_t c = cols;
        // One fused pass per row (the arrays are disjoint; FOOTHOLD_IVDEP says so).
        FOOTHOLD_IVDEP
        for (std::size_t i = 0; i < c; ++i) {
          const double hn = h[kN * c + i], hsx = h[kSx * c + i], hsy = h[kSy * c + i],
                       hsz = h[kSz * c + i];
          a[kN * c + i] += hn;
          a[kSx * c + i] += hsx;
          a[kSy * c + i] += hsy + dy * hn;
          a[kSz * c + i] += hsz;
          a[kSxx * c + i] += h[kSxx * c + i];
          a[kSxy * c + i] += h[kSxy * c + i] + dy * hsx;
          a[kSxz * c + i] += h[kSxz * c + i];
          a[kSyy * c + i] += h[kSyy * c + i] + dy * (2.0 * hsy + dy * hn);
          a[kSyz * c + i] += h[kSyz * c + i] + dy * hsz;
          a[kSzz * c + i] += h[kSzz * c + i];
        }
      }
      const double* m[kComponents];
      for (int c = 0; c < kComponents; ++c) m[c] = acc.data() + static_cast<std::size_t>(c) * cols;
      batch.Run(m, cols, &out.mutable_at_linear(static_cast<std::size_t>(j) * cols, k),
                kFeatureRadiusCount);
    }
  }
}

}  // namespace

FeatureMap ComputeFeatureMapFast(const ElevationMap& map, const FeatureOptions& options,
                                 int threads) {
  options.Validate();
  FeatureMap out(map.geometry(), options);
  if (map.rows() == 0 || map.cols() == 0) return out;
  const Disks disks = MakeDisks(options, map.resolution());
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::clamp(n, 1, map.rows());
  if (n == 1) {
    ComputeRows(map, disks, 0, map.rows(), out);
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
        ComputeRows(map, disks, j0, j1, out);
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
  const CellDisk disk(radius_m, g.resolution);
  const auto& cells = map.all_moments();
  Moments m;
  for (int dj = -disk.reach(); dj <= disk.reach(); ++dj) {
    const int j = cell.j + dj;
    if (j < 0 || j >= g.rows) continue;
    const int w = disk.half_width(dj);
    Moments row;
    for (int di = std::max(-w, -cell.i); di <= std::min(w, g.cols - 1 - cell.i); ++di) {
      AddShiftedX(row, cells[g.Linear({cell.i + di, j})], di * g.resolution);
    }
    AddShiftedY(m, row, dj * g.resolution);
  }
  return PcaFromMoments(m);
}

}  // namespace foothold
