// The row-span engine of the fast PCA. Numerics: docs/FEATURES.md, "Fast implementation".
#include "foothold/perception/disk_pca_rows.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/perception/symmetric_eigen3.h"

// Tells the compiler that a loop's arrays do not overlap, so that it vectorises it.
#if defined(__clang__)
#define FOOTHOLD_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define FOOTHOLD_IVDEP _Pragma("GCC ivdep")
#else
#define FOOTHOLD_IVDEP
#endif

namespace foothold::internal {

namespace {

// Halley steps of the row-batched solver, run on every lane (on rough terrain three leave
// no lane to the fallback measurably); a lane whose last step is not below
// kBatchSettled * trace (or that fails any other check of SolveSymmetricEigen3) is redone by the
// scalar solver. With cubic convergence such a last step leaves an error far below rounding.
constexpr int kBatchHalleySteps = 3;
constexpr double kBatchSettled = 1e-9;

// Cells per batch of the solver when rows are short (a candidate region): enough to amortise the
// stage-by-stage passes, few enough to stay in cache.
constexpr std::size_t kBatchCells = 512;

// Rows of a disk the row sums take at once (2 reach + 1; checked).
constexpr int kMaxDiskRows = 64;

// Moment components of the structure-of-arrays rows below (one array per component).
enum Component : int { kN, kSx, kSy, kSz, kSxx, kSxy, kSxz, kSyy, kSyz, kSzz, kComponents };

// Adds the span sums of one row (component m at h[m * c + i]) whose centres lie dy [m] along y
// from the query centres to the sums (n, sx, ..., szz) of one cell or of a vector of cells
// (AddShiftedY). T is double or a GNU vector of doubles, read with memcpy (any alignment).
template <typename T>
inline void AddShifted(std::array<T, kComponents>& acc, const double* h, std::size_t c, double dy) {
  T hn, hsx, hsy, hsz, hsxx, hsxy, hsxz, hsyy, hsyz, hszz;
  std::memcpy(&hn, h + kN * c, sizeof(T));
  std::memcpy(&hsx, h + kSx * c, sizeof(T));
  std::memcpy(&hsy, h + kSy * c, sizeof(T));
  std::memcpy(&hsz, h + kSz * c, sizeof(T));
  std::memcpy(&hsxx, h + kSxx * c, sizeof(T));
  std::memcpy(&hsxy, h + kSxy * c, sizeof(T));
  std::memcpy(&hsxz, h + kSxz * c, sizeof(T));
  std::memcpy(&hsyy, h + kSyy * c, sizeof(T));
  std::memcpy(&hsyz, h + kSyz * c, sizeof(T));
  std::memcpy(&hszz, h + kSzz * c, sizeof(T));
  acc[kN] += hn;
  acc[kSx] += hsx;
  acc[kSy] += hsy + dy * hn;
  acc[kSz] += hsz;
  acc[kSxx] += hsxx;
  acc[kSxy] += hsxy + dy * hsx;
  acc[kSxz] += hsxz;
  acc[kSyy] += hsyy + dy * (2.0 * hsy + dy * hn);
  acc[kSyz] += hsyz + dy * hsz;
  acc[kSzz] += hszz;
}

// The disk sums of n cells (component m to a[m * a_stride + i]) from the span sums of the disk's
// `rows` rows: row q at h[q] (component m at h[q][m * h_stride + i]), its centres dy[q] [m] from
// the query centres. The sums start at 0.0 and take the rows in order, as a row-by-row pass over
// zeroed sums would, bit for bit; they stay in registers across the rows, a vector of cells at a
// time (GNU vector extensions; a plain loop elsewhere).
FOOTHOLD_SIMD_CLONES
void SumDiskRows(const double* const* h, const double* dy, int rows, std::size_t h_stride,
                 double* a, std::size_t a_stride, std::size_t n) {
  std::size_t i = 0;
#if defined(__GNUC__) || defined(__clang__)
  using V = double __attribute__((vector_size(32)));  // 4 lanes: one AVX2 or two SSE2 registers
  constexpr std::size_t kLanes = sizeof(V) / sizeof(double);
  for (; i + kLanes <= n; i += kLanes) {
    std::array<V, kComponents> acc;
    for (V& x : acc) x = V{} + 0.0;
    for (int q = 0; q < rows; ++q) AddShifted(acc, h[q] + i, h_stride, dy[q]);
    for (int m = 0; m < kComponents; ++m) {
      std::memcpy(a + static_cast<std::size_t>(m) * a_stride + i, &acc[static_cast<std::size_t>(m)],
                  sizeof(V));
    }
  }
#endif
  for (; i < n; ++i) {
    std::array<double, kComponents> acc;
    acc.fill(0.0);
    for (int q = 0; q < rows; ++q) AddShifted(acc, h[q] + i, h_stride, dy[q]);
    for (int m = 0; m < kComponents; ++m) {
      a[static_cast<std::size_t>(m) * a_stride + i] = acc[static_cast<std::size_t>(m)];
    }
  }
}

// H_w = H_{w-1} + cell(i - w) shifted by -w res + cell(i + w) shifted by +w res (AddShiftedX,
// both at once) for n cells: p holds H_{w-1} (component m at p[m * h_stride + i]), l and r the
// cells i - w and i + w (component m at l[m * c_stride + i]), dx = w res [m].
FOOTHOLD_SIMD_CLONES
void AddSpanPair(const double* __restrict p, const double* __restrict l, const double* __restrict r,
                 std::size_t c_stride, double dx, double* __restrict h, std::size_t h_stride,
                 std::size_t n) {
  const std::size_t c = h_stride, t = c_stride;
  FOOTHOLD_IVDEP
  for (std::size_t i = 0; i < n; ++i) {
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

}  // namespace

FeatureDisks::FeatureDisks(const FeatureOptions& options, double resolution_m)
    : disk{CellDisk(options.radii_m[0], resolution_m), CellDisk(options.radii_m[1], resolution_m)} {
  for (const auto& d : disk) {
    reach = std::max(reach, d.reach());
    for (int dj = -d.reach(); dj <= d.reach(); ++dj) {
      max_width = std::max(max_width, d.half_width(dj));
    }
  }
}

PcaBatch::PcaBatch(std::size_t capacity) {
  Reserve(capacity);
}

void PcaBatch::Reserve(std::size_t n) {
  if (static_cast<std::size_t>(cxx_.size()) >= n) return;
  const auto len = static_cast<Eigen::Index>(n);
  for (Eigen::ArrayXd* a : {&cxx_, &cxy_, &cxz_, &cyy_, &cyz_, &czz_, &c0_, &c1_, &c2_, &l1_,
                            &step_, &l2_, &l3_, &frobenius_, &f_, &df_}) {
    a->resize(len);
  }
}

void PcaBatch::Run(const double* const* m, std::size_t n, PcaResult* out, std::size_t stride) {
  Reserve(n);
  using Row = Eigen::Map<const Eigen::ArrayXd>;
  const auto c = [&](int k) { return Row(m[k], static_cast<Eigen::Index>(n)); };
  const Eigen::Index len = static_cast<Eigen::Index>(n);
  auto cxx = cxx_.head(len), cxy = cxy_.head(len), cxz = cxz_.head(len), cyy = cyy_.head(len),
       cyz = cyz_.head(len), czz = czz_.head(len), c0 = c0_.head(len), c1 = c1_.head(len),
       c2 = c2_.head(len), l = l1_.head(len), step = step_.head(len), l2 = l2_.head(len),
       l3 = l3_.head(len), frobenius = frobenius_.head(len);
  // Eq. 15 from the moments (as the scalar PcaFromMoments). Lanes with no points give NaN,
  // skipped below.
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
  c0 =
      cxx * (cyy * czz - cyz * cyz) - cxy * (cxy * czz - cyz * cxz) + cxz * (cxy * cyz - cyy * cxz);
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
      r = InvalidPca(points, PcaStatus::kTooFewPoints);
      continue;
    }
    const double a00 = cxx_[i], a01 = cxy_[i], a02 = cxz_[i], a11 = cyy_[i], a12 = cyz_[i],
                 a22 = czz_[i], trace = c2_[i], l1 = l1_[i];
    const bool settled = c1_[i] > kEigenRankTwoFloor * trace * trace &&
                         std::abs(step_[i]) <= kBatchSettled * trace && std::isfinite(l1) &&
                         l2_[i] - l1 >= kEigenJacobiGap * (l3_[i] - l1);
    if (!settled) {
      const auto e = SolveSymmetricEigen3(a00, a01, a02, a11, a12, a22);
      r = FinishPca(points, e.l1, e.l2, e.l3, e.v1, trace, frobenius_[i]);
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
    r = FinishPca(points, l1, e2, std::max(l3_[i], e2), v, trace, frobenius_[i]);
  }
}

DiskPcaRows::DiskPcaRows(const FeatureOptions& options, double resolution_m)
    : disks_(options, resolution_m), resolution_m_(resolution_m) {
  if (2 * disks_.reach + 1 > kMaxDiskRows) {
    std::ostringstream out;
    out << "the PCA radii (--radii) " << options.radii_m[0] << " and " << options.radii_m[1]
        << " m on a map of resolution " << resolution_m << " m give a disk of "
        << 2 * disks_.reach + 1 << " rows, more than the " << kMaxDiskRows
        << " the feature computation takes; use radii below " << (kMaxDiskRows / 2) * resolution_m
        << " m on this map or a coarser map";
    throw UsageError(out.str());
  }
}

// The columns, rows and strides of one Compute.
struct DiskPcaRows::Window {
  int w0{0}, w1{0};             // the window [w0, w1): the hull of the non-empty spans
  std::size_t max_span{0};      // the longest span
  std::size_t width{0};         // w1 - w0
  std::size_t pad{0};           // the widest half-width
  std::size_t stride{0};        // padded cell row: zeros beyond the map's edges
  int ring{0};                  // rows of the ring, 2 reach + 1
  std::size_t width_stride{0};  // the span sums of one half-width of a ring row
  std::size_t slot_stride{0};   // one ring row
  std::size_t capacity{0};      // the batch: whole output rows, at least kBatchCells cells
  int r_begin{0}, r_end{0};     // the rows the ring takes: [r_begin, r_end)
};

// Keeps a ring of horizontal span sums H_w(i, row) = moments of cells (i - w .. i + w, row) about
// the centre of (i, row), for every half-width w the rows within reach of the current one need,
// then sums the spans of each disk's rows about the query centre (docs/FEATURES.md, "Validity" disk
// = one span per row) into a batch of output cells, which the solver takes once it holds
// kBatchCells cells or the last row. Arrays are per component and contiguous along i so that the
// compiler vectorises across cells. A ring row holds its span sums over the hull of the spans of
// the output rows within reach; columns are counted from the window's first column w0.
void DiskPcaRows::Compute(const ElevationMap& map, int j_begin, int j_end, const int* i_lo,
                          const int* i_hi, PcaResult* out) {
  const int rows = map.rows();
  FOOTHOLD_CHECK(map.resolution_m() == resolution_m_,
                 "map resolution " << map.resolution_m() << " m, engine " << resolution_m_ << " m");
  FOOTHOLD_CHECK(0 <= j_begin && j_begin <= j_end && j_end <= rows,
                 "rows [" << j_begin << ", " << j_end << ") of " << rows);
  Window win = FindWindow(map.cols(), j_begin, j_end, i_lo, i_hi);
  if (win.w0 >= win.w1) return;
  ReserveWorkspace(win);
  FindRingSpans(rows, j_begin, j_end, i_lo, i_hi, win);
  // The batch: acc_ holds the disk sums of `filled` cells, the cells of `out` from `flushed`.
  std::size_t filled = 0, flushed = 0;
  int built = win.r_begin;  // rows [r_begin, built) are in the ring
  for (int j = j_begin; j < j_end; ++j) {
    const int t = j - j_begin;
    if (i_lo[t] >= i_hi[t]) continue;
    built = FillRing(map, win, j, built);
    const std::size_t n = static_cast<std::size_t>(i_hi[t] - i_lo[t]);
    const std::size_t first = static_cast<std::size_t>(i_lo[t] - win.w0);
    if (filled + n > win.capacity) Flush(win, out, filled, flushed);
    SumDisks(win, rows, j, first, n, filled);
    filled += n;
  }
  Flush(win, out, filled, flushed);
}

// The window: the hull of the non-empty spans (each checked), and the longest span.
DiskPcaRows::Window DiskPcaRows::FindWindow(int cols, int j_begin, int j_end, const int* i_lo,
                                            const int* i_hi) const {
  Window win;
  int w0 = cols, w1 = 0;
  std::size_t max_span = 0;
  for (int t = 0; t < j_end - j_begin; ++t) {
    if (i_lo[t] >= i_hi[t]) continue;
    FOOTHOLD_CHECK(0 <= i_lo[t] && i_hi[t] <= cols, "span [" << i_lo[t] << ", " << i_hi[t]
                                                             << ") of row " << j_begin + t << " on "
                                                             << cols << " columns");
    w0 = std::min(w0, i_lo[t]);
    w1 = std::max(w1, i_hi[t]);
    max_span = std::max(max_span, static_cast<std::size_t>(i_hi[t] - i_lo[t]));
  }
  win.w0 = w0;
  win.w1 = w1;
  win.max_span = max_span;
  return win;
}

// The strides of a non-empty window, and room for them in cell_, spans_ and acc_.
void DiskPcaRows::ReserveWorkspace(Window& win) {
  const int reach = disks_.reach;
  const int wmax = disks_.max_width;
  win.width = static_cast<std::size_t>(win.w1 - win.w0);
  win.pad = static_cast<std::size_t>(wmax);
  win.stride = win.width + 2 * win.pad;
  win.ring = 2 * reach + 1;
  win.width_stride = kComponents * win.width;
  win.slot_stride = static_cast<std::size_t>(wmax + 1) * win.width_stride;
  win.capacity = std::max(kBatchCells, win.max_span);
  if (cell_.size() < kComponents * win.stride) cell_.resize(kComponents * win.stride);
  if (spans_.size() < win.slot_stride * static_cast<std::size_t>(win.ring)) {
    spans_.resize(win.slot_stride * static_cast<std::size_t>(win.ring));
  }
  if (acc_.size() < kFeatureRadiusCount * kComponents * win.capacity) {
    acc_.resize(kFeatureRadiusCount * kComponents * win.capacity);
  }
}

// The hull of the spans each ring row must hold, and the widest span sum asked of it.
void DiskPcaRows::FindRingSpans(int rows, int j_begin, int j_end, const int* i_lo, const int* i_hi,
                                Window& win) {
  const int reach = disks_.reach;
  const int r_begin = std::max(0, j_begin - reach);
  const int r_end = std::min(rows, j_end + reach);
  win.r_begin = r_begin;
  win.r_end = r_end;
  const std::size_t ring_rows = static_cast<std::size_t>(r_end - r_begin);
  ring_lo_.assign(ring_rows, win.w1);
  ring_hi_.assign(ring_rows, win.w0);
  ring_width_.assign(ring_rows, -1);
  for (int t = 0; t < j_end - j_begin; ++t) {
    if (i_lo[t] >= i_hi[t]) continue;
    const int j = j_begin + t;
    for (int r = std::max(r_begin, j - reach); r < std::min(r_end, j + reach + 1); ++r) {
      const std::size_t q = static_cast<std::size_t>(r - r_begin);
      ring_lo_[q] = std::min(ring_lo_[q], i_lo[t]);
      ring_hi_[q] = std::max(ring_hi_[q], i_hi[t]);
      for (const CellDisk& disk : disks_.disk) {
        if (std::abs(r - j) <= disk.reach()) {
          ring_width_[q] = std::max(ring_width_[q], disk.half_width(r - j));
        }
      }
    }
  }
}

// H_w of `row`, component m, at window column 0.
inline double* DiskPcaRows::SpanSums(const Window& win, int row, int w, int m) {
  return spans_.data() + static_cast<std::size_t>(row % win.ring) * win.slot_stride +
         static_cast<std::size_t>(w) * win.width_stride + static_cast<std::size_t>(m) * win.width;
}

// Builds the ring rows that output row j needs and are not built yet (those from `built` on);
// returns the new end of the built rows.
int DiskPcaRows::FillRing(const ElevationMap& map, const Window& win, int j, int built) {
  const int reach = disks_.reach;
  const int need = std::min(map.rows(), j + reach + 1);
  for (built = std::max(built, j - reach); built < need; ++built) BuildRingRow(map, win, built);
  return built;
}

// The span sums of ring row `row`, unless no output row within reach needs it.
void DiskPcaRows::BuildRingRow(const ElevationMap& map, const Window& win, int row) {
  const std::size_t q = static_cast<std::size_t>(row - win.r_begin);
  const int lo = ring_lo_[q], hi = ring_hi_[q], wneed = ring_width_[q];
  if (lo >= hi || wneed < 0) return;  // no output row within reach needs it
  LoadCellRow(map, win, row, lo, hi, wneed);
  AddSpanSums(win, row, lo, hi, wneed);
}

// The moments of the cells lo - wneed .. hi + wneed - 1 of `row` into cell_: column i of
// component m at cell_[m * stride + (i - w0 + pad)], zeros beyond the map's edges.
void DiskPcaRows::LoadCellRow(const ElevationMap& map, const Window& win, int row, int lo, int hi,
                              int wneed) {
  const int cols = map.cols();
  const int wmax = disks_.max_width;
  const std::size_t stride = win.stride;
  const CellMoments* c = map.all_moments().data() + static_cast<std::size_t>(row) * cols;
  double* const cn = cell_.data();
  const std::size_t first = static_cast<std::size_t>(lo - win.w0);
  for (int i = lo - wneed; i < hi + wneed; ++i) {
    double* const x = cn + (static_cast<std::size_t>(i - lo + wmax) + first);
    if (i < 0 || i >= cols) {
      for (int m = 0; m < kComponents; ++m) x[m * stride] = 0.0;
      continue;
    }
    const CellMoments& mo = c[i];
    x[kN * stride] = static_cast<double>(mo.count);
    x[kSx * stride] = mo.sx;
    x[kSy * stride] = mo.sy;
    x[kSz * stride] = mo.sz;
    x[kSxx * stride] = mo.sxx;
    x[kSxy * stride] = mo.sxy;
    x[kSxz * stride] = mo.sxz;
    x[kSyy * stride] = mo.syy;
    x[kSyz * stride] = mo.syz;
    x[kSzz * stride] = mo.szz;
  }
}

// H_0 .. H_wneed of the cells lo .. hi - 1 of `row` from the cell row in cell_.
void DiskPcaRows::AddSpanSums(const Window& win, int row, int lo, int hi, int wneed) {
  const double res = resolution_m_;
  const std::size_t stride = win.stride, width = win.width;
  const std::size_t first = static_cast<std::size_t>(lo - win.w0);
  const std::size_t n = static_cast<std::size_t>(hi - lo);
  // Cell lo of component m at c_lo[m * stride].
  const double* const c_lo = cell_.data() + first + win.pad;
  for (int m = 0; m < kComponents; ++m) {
    std::copy_n(c_lo + m * stride, n, SpanSums(win, row, 0, m) + first);
  }
  for (int w = 1; w <= wneed; ++w) {
    // Add cells i - w and i + w, whose centres lie dx = -+ w res from the centre of i
    // (AddShiftedX, both at once; the padding supplies zeros beyond the edges).
    const double dx = w * res;
    const double* l = c_lo - w;  // component m of cell lo + i - w at l[m * stride + i]
    const double* r = c_lo + w;
    const double* p = SpanSums(win, row, w - 1, 0) + first;  // H_{w-1}: m at p[m * width]
    AddSpanPair(p, l, r, stride, dx, SpanSums(win, row, w, 0) + first, width, n);
  }
}

// The disk sums at both radii of the n cells of output row j from window column `first` on into
// the batch after its `filled` cells: acc_ holds, per radius index k and component m, the sums of
// cell number c of the batch at acc_[(k * kComponents + m) * capacity + c].
void DiskPcaRows::SumDisks(const Window& win, int rows, int j, std::size_t first, std::size_t n,
                           std::size_t filled) {
  const double res = resolution_m_;
  const std::size_t capacity = win.capacity;
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    const CellDisk& disk = disks_.disk[static_cast<std::size_t>(k)];
    double* const a = acc_.data() + static_cast<std::size_t>(k) * kComponents * capacity + filled;
    // The span sums of rows j + dj, whose centres lie dy = dj res from row j (AddShiftedY).
    const int dj_lo = std::max(-disk.reach(), -j);
    const int dj_hi = std::min(disk.reach(), rows - 1 - j);
    const double* h[kMaxDiskRows];
    double dy[kMaxDiskRows];
    int q = 0;
    for (int dj = dj_lo; dj <= dj_hi; ++dj, ++q) {
      // Components at h + m * width.
      h[q] = SpanSums(win, j + dj, disk.half_width(dj), 0) + first;
      dy[q] = dj * res;
    }
    SumDiskRows(h, dy, q, win.width, a, capacity, n);
  }
}

// The solver on the `filled` cells of the batch, whose results go to the cells of `out` from
// `flushed` on; empties the batch.
void DiskPcaRows::Flush(const Window& win, PcaResult* out, std::size_t& filled,
                        std::size_t& flushed) {
  for (int k = 0; k < kFeatureRadiusCount && filled > 0; ++k) {
    const double* m[kComponents];
    for (int q = 0; q < kComponents; ++q) {
      m[q] = acc_.data() + (static_cast<std::size_t>(k) * kComponents + q) * win.capacity;
    }
    batch_.Run(m, filled, out + flushed * kFeatureRadiusCount + static_cast<std::size_t>(k),
               kFeatureRadiusCount);
  }
  flushed += filled;
  filled = 0;
}

}  // namespace foothold::internal
