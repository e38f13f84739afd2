// xi of many cells at once. The features are those of terrain_features.cc and
// feature_vector.cc (same formulas, same order of operations); what changes is that the PCA
// comes from the row-span engine and that the per-cell constants (sines and cosines, elevations,
// cell centres, the circle offsets of f3) are computed once per call. docs/FEATURES.md, "Region
// evaluation".
#include "foothold/planning/region_features.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "foothold/base/error.h"
#include "foothold/perception/atan2.h"
#include "foothold/perception/disk_pca_rows.h"

namespace foothold {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kCirclePoints = 8;                  // Section 4.2, f3: eight points around p_c
constexpr int kAngles = 3 * kFeatureRadiusCount;  // f2, f3, f4 at each radius

// out[i] = Atan2(y[i], x[i]): independent evaluations, which the compiler vectorises (this file
// is compiled without errno and trapping semantics, which change no value).
FOOTHOLD_SIMD_CLONES
void Atan2Batch(const double* __restrict y, const double* __restrict x, double* __restrict out,
                std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = internal::Atan2(y[i], x[i]);
}

// The arguments of f2 = atan2(|n_xy|, n_z) (SlopeDeg) and f4 = atan2(n_z, n . D) (UphillDeg) of
// n cells with normals (nx, ny, nz).
FOOTHOLD_SIMD_CLONES
void SlopeAndUphillArguments(std::size_t n, const double* __restrict nx,
                             const double* __restrict ny, const double* __restrict nz, double cos_h,
                             double sin_h, double* __restrict ys, double* __restrict xs,
                             double* __restrict yu, double* __restrict xu) {
  for (std::size_t i = 0; i < n; ++i) {
    ys[i] = std::sqrt(nx[i] * nx[i] + ny[i] * ny[i]);
    xs[i] = nz[i];
    yu[i] = nz[i];
    xu[i] = nx[i] * cos_h + ny[i] * sin_h;
  }
}

// One circle point of f3 for n cells of a row: v = (xq - xc, vy, zq - zc) from each cell's
// p_c to the centre of the cell the point falls in, a = v . n and b = |v x n| from Lagrange's
// identity (nn = |n|^2); multiplies (re, im) by b - i a, raises `bad` to |a| - 0.4 b and adds zq to
// zsum (NaN when a point's cell is invalid or off the map).
FOOTHOLD_SIMD_CLONES
void ConcavityPoint(std::size_t n, const double* __restrict zq, const double* __restrict xq,
                    const double* __restrict xc, const double* __restrict zc, double vy,
                    const double* __restrict nx, const double* __restrict ny,
                    const double* __restrict nz, const double* __restrict nn, double* __restrict re,
                    double* __restrict im, double* __restrict bad, double* __restrict zsum) {
  const double vy2 = vy * vy;
  for (std::size_t i = 0; i < n; ++i) {
    const double vx = xq[i] - xc[i], vz = zq[i] - zc[i];
    const double am = vx * nx[i] + vy * ny[i] + vz * nz[i];
    const double vv = vx * vx + vy2 + vz * vz;
    const double bm = std::sqrt(std::max(vv * nn[i] - am * am, 0.0));
    bad[i] = std::max(bad[i], std::abs(am) - 0.4 * bm);
    zsum[i] += zq[i];
    const double r = re[i] * bm + im[i] * am;
    im[i] = im[i] * bm - re[i] * am;
    re[i] = r;
  }
}

// Offset, in cells along one axis, from cell index i to the cell GridGeometry::CellAt puts the
// point `shift_m` from the centre of i into: floor((c + shift - origin) / res + 1e-9) - i with
// c = origin + (i + 0.5) res. In exact arithmetic that is floor(0.5 + shift / res + 1e-9) for
// every i; in floating point the same as long as that argument is farther from an integer than
// the rounding of the expression, which is below a few eps * (|origin| + |c| + |shift|) / res.
// `magnitude_m` bounds |origin| and |c| over the cells concerned. nullopt when the argument is
// too close to an integer for that (then the caller asks CellAt per cell).
std::optional<int> RobustOffset(double shift_m, double resolution_m, double magnitude_m) {
  const double u = 0.5 + shift_m / resolution_m + 1e-9;
  const double f = std::floor(u);
  const double distance = std::min(u - f, f + 1.0 - u);
  const double rounding = 32.0 * kEps * (3.0 * magnitude_m / resolution_m + std::abs(u) + 2.0);
  if (!(distance > rounding)) return std::nullopt;
  return static_cast<int>(f);
}

// One circle point of f3 at one radius: its offset from p_c and, when robust, the offset of the
// cell containing it.
struct CirclePoint {
  Eigen::Vector2d shift_m;  // r (cos 45k deg, sin 45k deg), as ConcavityDeg computes it
  bool robust{false};
  int di{0}, dj{0};
};

// The arguments of angle q (0: f2, 1: f3, 2: f4) at radius index k of the span cells from flat
// index f0 on, in an [angle][cell] array of `total` cells per angle.
inline double* AngleRow(std::vector<double>& v, int k, int q, std::size_t total, std::size_t f0) {
  return v.data() + (3 * k + q) * total + f0;
}

}  // namespace

// The circle points of f3 at both radii, the margin of cells around the bounding box they reach
// and whether f3 is batched.
struct RegionFeatureEvaluator::CircleOffsets {
  std::array<std::array<CirclePoint, kCirclePoints>, kFeatureRadiusCount> points;
  int margin{1};       // the largest |di|, |dj| of a robust point, at least 1 [cells]
  bool batched{true};  // every point robust and outside the cell itself
};

// Where the elevations (z_) and cell centres (x_center_, y_center_) around the bounding box are:
// column a, row b of the table is map cell (ti0 + a, tj0 + b), `margin` cells beyond the box.
struct RegionFeatureEvaluator::ElevationTable {
  int margin{0};
  int ti0{0}, tj0{0};
  int tw{0}, th{0};  // columns, rows
  std::size_t pitch() const { return static_cast<std::size_t>(tw); }
};

// A row span that holds cells: row j0_ + t, columns [lo, lo + n), its first cell at flat index f0
// and at table row b, column a0.
struct RegionFeatureEvaluator::RowSpan {
  int t{0}, lo{0};
  std::size_t n{0}, f0{0}, b{0}, a0{0};
};

RegionFeatureEvaluator::RegionFeatureEvaluator(const FeatureOptions& options) : options_(options) {
  options_.Validate();
}

RegionFeatureEvaluator::~RegionFeatureEvaluator() = default;
RegionFeatureEvaluator::RegionFeatureEvaluator(RegionFeatureEvaluator&&) noexcept = default;
RegionFeatureEvaluator& RegionFeatureEvaluator::operator=(RegionFeatureEvaluator&&) noexcept =
    default;

const PcaResult& RegionFeatureEvaluator::pca(std::size_t n, int k) const {
  FOOTHOLD_CHECK(n < cells_.size() && k >= 0 && k < kFeatureRadiusCount,
                 "cell " << n << " of " << cells_.size() << ", radius index " << k);
  const CellIndex c = cells_[n];
  const std::size_t t = static_cast<std::size_t>(c.j - j0_);
  return pca_[(row_start_[t] + static_cast<std::size_t>(c.i - lo_[t])) * kFeatureRadiusCount +
              static_cast<std::size_t>(k)];
}

void RegionFeatureEvaluator::Evaluate(const ElevationMap& map, const std::vector<CellIndex>& cells,
                                      const Eigen::Vector2d& p_W_default, double heading_rad,
                                      std::vector<std::optional<FeatureVector>>* xi) {
  FOOTHOLD_CHECK(xi != nullptr, "no output");
  const GridGeometry& g = map.geometry();
  cells_ = cells;
  xi->assign(cells.size(), std::nullopt);
  if (cells.empty()) return;
  FindRowSpans(g, cells);
  const std::size_t max_span = NumberSpanCells();
  ComputeSpanPca(map);
  const CircleOffsets circle = FindCircleOffsets(g);
  const ElevationTable table = FillElevationTable(map, circle.margin);
  const double cos_h = std::cos(heading_rad), sin_h = std::sin(heading_rad);
  ResizeAngleArrays(max_span);
  for (int t = 0; t < static_cast<int>(lo_.size()); ++t) {
    if (lo_[static_cast<std::size_t>(t)] >= hi_[static_cast<std::size_t>(t)]) continue;
    ComputeRowAngleArguments(map, circle, table, RowSpanOf(table, t), cos_h, sin_h);
  }
  EvaluateAngles();
  AssembleVectors(cells, table, p_W_default, cos_h, sin_h, xi);
}

// The bounding box of the cells (rows from j0_, columns [i0_, i0_ + width_)) and the span
// [lo_, hi_) of the cells in each of its rows.
void RegionFeatureEvaluator::FindRowSpans(const GridGeometry& g,
                                          const std::vector<CellIndex>& cells) {
  int i_min = g.cols, i_max = -1, j_min = g.rows, j_max = -1;
  for (const CellIndex c : cells) {
    FOOTHOLD_CHECK(g.Contains(c), "candidate cell (" << c.i << "," << c.j << ") off the map");
    i_min = std::min(i_min, c.i);
    i_max = std::max(i_max, c.i);
    j_min = std::min(j_min, c.j);
    j_max = std::max(j_max, c.j);
  }
  j0_ = j_min;
  i0_ = i_min;
  width_ = i_max - i_min + 1;
  const int height = j_max - j_min + 1;
  lo_.assign(static_cast<std::size_t>(height), i_max + 1);
  hi_.assign(static_cast<std::size_t>(height), i_min);
  for (const CellIndex c : cells) {
    auto& lo = lo_[static_cast<std::size_t>(c.j - j0_)];
    auto& hi = hi_[static_cast<std::size_t>(c.j - j0_)];
    lo = std::min(lo, c.i);
    hi = std::max(hi, c.i + 1);
  }
}

// Numbers the cells of the spans flat, row_start_[t] the first of row j0_ + t (row_start_.back()
// the count); returns the longest span.
std::size_t RegionFeatureEvaluator::NumberSpanCells() {
  const int height = static_cast<int>(lo_.size());
  row_start_.resize(static_cast<std::size_t>(height) + 1);
  row_start_[0] = 0;
  std::size_t max_span = 0;
  for (int t = 0; t < height; ++t) {
    const auto span = static_cast<std::size_t>(
        std::max(0, hi_[static_cast<std::size_t>(t)] - lo_[static_cast<std::size_t>(t)]));
    row_start_[static_cast<std::size_t>(t) + 1] = row_start_[static_cast<std::size_t>(t)] + span;
    max_span = std::max(max_span, span);
  }
  return max_span;
}

// The PCA of the spans at both radii, row after row, into pca_ [flat cell][radius index].
void RegionFeatureEvaluator::ComputeSpanPca(const ElevationMap& map) {
  const GridGeometry& g = map.geometry();
  const std::size_t total = row_start_.back();
  if (!engine_ || engine_->resolution_m() != g.resolution_m) {
    engine_ = std::make_unique<internal::DiskPcaRows>(options_, g.resolution_m);
  }
  pca_.resize(total * kFeatureRadiusCount);
  engine_->Compute(map, j0_, j0_ + static_cast<int>(lo_.size()), lo_.data(), hi_.data(),
                   pca_.data());
}

// The circle points of f3 (ConcavityDeg) and the cells they fall into.
RegionFeatureEvaluator::CircleOffsets RegionFeatureEvaluator::FindCircleOffsets(
    const GridGeometry& g) const {
  const double res = g.resolution_m;
  const double magnitude_x =
      std::max(std::abs(g.origin.x()), std::abs(g.origin.x() + (g.cols + 1.0) * res)) + res;
  const double magnitude_y =
      std::max(std::abs(g.origin.y()), std::abs(g.origin.y() + (g.rows + 1.0) * res)) + res;
  CircleOffsets circle;
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    const double radius_m = options_.radii_m[static_cast<std::size_t>(k)];
    for (int m = 0; m < kCirclePoints; ++m) {
      CirclePoint& p = circle.points[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)];
      const double angle = m * std::numbers::pi / 4.0;
      p.shift_m = radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      const auto di = RobustOffset(p.shift_m.x(), res, magnitude_x);
      const auto dj = RobustOffset(p.shift_m.y(), res, magnitude_y);
      p.robust = di && dj;
      if (p.robust) {
        p.di = *di;
        p.dj = *dj;
        circle.margin = std::max({circle.margin, std::abs(p.di), std::abs(p.dj)});
      }
    }
  }
  // The batched f3 needs every circle point at a fixed offset, none in the cell itself.
  for (const auto& points : circle.points) {
    for (const CirclePoint& p : points) {
      circle.batched = circle.batched && p.robust && (p.di || p.dj);
    }
  }
  return circle;
}

// Elevations G (Eq. 10, NaN where invalid or off the map) and cell centres around the box, `margin`
// cells beyond it on each side.
RegionFeatureEvaluator::ElevationTable RegionFeatureEvaluator::FillElevationTable(
    const ElevationMap& map, int margin) {
  const GridGeometry& g = map.geometry();
  const double res = g.resolution_m;
  const int height = static_cast<int>(lo_.size());
  ElevationTable table;
  table.margin = margin;
  table.ti0 = i0_ - margin;
  table.tj0 = j0_ - margin;
  table.tw = width_ + 2 * margin;
  table.th = height + 2 * margin;
  const int ti0 = table.ti0, tj0 = table.tj0, tw = table.tw, th = table.th;
  z_.resize(static_cast<std::size_t>(tw) * static_cast<std::size_t>(th));
  x_center_.resize(static_cast<std::size_t>(tw));
  y_center_.resize(static_cast<std::size_t>(th));
  for (int b = 0; b < th; ++b) {
    const int j = tj0 + b;
    y_center_[static_cast<std::size_t>(b)] = g.origin.y() + (j + 0.5) * res;  // CellCenter
    double* z = z_.data() + static_cast<std::size_t>(b) * static_cast<std::size_t>(tw);
    for (int a = 0; a < tw; ++a) {
      const int i = ti0 + a;
      if (j < 0 || j >= g.rows || i < 0 || i >= g.cols) {
        z[a] = kNaN;
        continue;
      }
      z[a] = map.GroundElevationLinear(g.Linear({i, j}));  // G, or filled (docs/FEATURES.md)
    }
  }
  for (int a = 0; a < tw; ++a) {
    x_center_[static_cast<std::size_t>(a)] = g.origin.x() + (ti0 + a + 0.5) * res;
  }
  return table;
}

// Elevation of a cell that may lie outside the table (the exact CellAt path).
double RegionFeatureEvaluator::ElevationAt(const ElevationMap& map, const ElevationTable& table,
                                           CellIndex c) const {
  const int a = c.i - table.ti0, b = c.j - table.tj0;
  if (a >= 0 && a < table.tw && b >= 0 && b < table.th) {
    return z_[static_cast<std::size_t>(b) * static_cast<std::size_t>(table.tw) +
              static_cast<std::size_t>(a)];
  }
  const auto z = map.ground_elevation(c);
  return z ? *z : kNaN;
}

// f3 of cell c (centre cx, cy, elevation z_c, normal n) at radius index k, literally as
// ConcavityDeg (cross product, one atan2 per circle point); nullopt when invalid.
std::optional<double> RegionFeatureEvaluator::ConcavityLiteral(
    const ElevationMap& map, const ElevationTable& table, const CircleOffsets& circle, int k,
    CellIndex c, double cx, double cy, double z_c, const Eigen::Vector3d& n) const {
  const GridGeometry& g = map.geometry();
  double sum_deg = 0.0;
  for (const CirclePoint& p : circle.points[static_cast<std::size_t>(k)]) {
    const auto q = g.CellAt(Eigen::Vector2d(cx, cy) + p.shift_m);
    if (!q || *q == c) return std::nullopt;
    const double z = ElevationAt(map, table, *q);
    if (std::isnan(z)) return std::nullopt;
    const Eigen::Vector2d center = g.CellCenter(*q);
    const Eigen::Vector3d v(center.x() - cx, center.y() - cy, z - z_c);
    sum_deg += RadToDeg(internal::Atan2(v.cross(n).norm(), v.dot(n)));
  }
  return sum_deg / 8.0;
}

// Room, structure of arrays, for the validity of each span cell, the arguments of its six angles
// (f2, f3, f4 at both radii), f3 where it is not a batched angle, and the per-cell values of one
// span; every cell starts valid.
void RegionFeatureEvaluator::ResizeAngleArrays(std::size_t max_span) {
  const std::size_t total = row_start_.back();
  complete_.assign(total, 1);
  angle_y_.resize(kAngles * total);
  angle_x_.resize(kAngles * total);
  angle_.resize(kAngles * total);
  concavity_deg_.resize(kFeatureRadiusCount * total);
  for (std::vector<double>* v : {&nx_, &ny_, &nz_, &nn_, &zc_, &re_, &im_, &bad_, &zsum_}) {
    v->resize(max_span);
  }
}

// Row span t, which holds cells (lo_[t] < hi_[t]).
RegionFeatureEvaluator::RowSpan RegionFeatureEvaluator::RowSpanOf(const ElevationTable& table,
                                                                  int t) const {
  RowSpan s;
  s.t = t;
  s.lo = lo_[static_cast<std::size_t>(t)];
  s.n = static_cast<std::size_t>(hi_[static_cast<std::size_t>(t)] - s.lo);
  s.f0 = row_start_[static_cast<std::size_t>(t)];
  s.b = static_cast<std::size_t>(t + table.margin);
  s.a0 = static_cast<std::size_t>(s.lo - table.ti0);
  return s;
}

// The atan2 arguments of the six angles of the cells of one row span and f3 where it is not a
// batched angle; clears complete_ where a feature is invalid.
void RegionFeatureEvaluator::ComputeRowAngleArguments(const ElevationMap& map,
                                                      const CircleOffsets& circle,
                                                      const ElevationTable& table, const RowSpan& s,
                                                      double cos_h, double sin_h) {
  std::copy_n(z_.data() + s.b * table.pitch() + s.a0, s.n, zc_.data());
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    LoadNormals(s, k, cos_h, sin_h);
    // f2 (SlopeDeg) and f4 (UphillDeg): atan2(|n_xy|, n_z) and atan2(n_z, n . D).
    const std::size_t total = row_start_.back();
    SlopeAndUphillArguments(
        s.n, nx_.data(), ny_.data(), nz_.data(), cos_h, sin_h,
        AngleRow(angle_y_, k, 0, total, s.f0), AngleRow(angle_x_, k, 0, total, s.f0),
        AngleRow(angle_y_, k, 2, total, s.f0), AngleRow(angle_x_, k, 2, total, s.f0));
    if (circle.batched) MultiplyCirclePoints(circle, table, s, k);
    ConcavityArguments(map, circle, table, s, k);
  }
}

// The normals of the span's cells at radius index k into nx_, ny_, nz_; clears complete_ where the
// PCA, G of the cell (f3 needs it) or a defined f4 (n' = 0 has no angle) is missing.
void RegionFeatureEvaluator::LoadNormals(const RowSpan& s, int k, double cos_h, double sin_h) {
  const std::size_t n = s.n;
  const PcaResult* pca = pca_.data() + s.f0 * kFeatureRadiusCount + static_cast<std::size_t>(k);
  unsigned char* const complete = complete_.data() + s.f0;
  double *const nx = nx_.data(), *const ny = ny_.data(), *const nz = nz_.data();
  const double* const zc = zc_.data();
  for (std::size_t x = 0; x < n; ++x) {
    const PcaResult& r = pca[x * kFeatureRadiusCount];
    nx[x] = r.normal.x();
    ny[x] = r.normal.y();
    nz[x] = r.normal.z();
    const double along = nx[x] * cos_h + ny[x] * sin_h;
    if (!r.valid || !r.normal.allFinite() || std::isnan(zc[x]) || (along == 0.0 && nz[x] == 0.0)) {
      complete[x] = 0;
    }
  }
}

// f3 (ConcavityDeg): the mean of the angles theta_m = atan2(b_m, a_m) between
// v_m = p_m - p_c and n, a_m = v_m . n, b_m = |v_m x n| = sqrt(|v_m|^2 |n|^2 - a_m^2).
// When every theta_m is within atan(0.4) = 0.381 rad of 90 deg (the usual case: v_m runs
// along the ground and n across it; there b_m from Lagrange's identity is exact to
// rounding), phi_m = theta_m - 90 deg = arg(b_m - i a_m) sum to less than pi in magnitude,
// so the argument of the product of the eight b_m - i a_m is that sum itself: one atan2
// instead of eight, the same mean to rounding. Elsewhere the literal formula.
// This multiplies the eight b_m - i a_m of the span's cells at radius index k into (re_, im_),
// with the largest |a_m| - 0.4 b_m in bad_ and the sum of the points' elevations in zsum_.
void RegionFeatureEvaluator::MultiplyCirclePoints(const CircleOffsets& circle,
                                                  const ElevationTable& table, const RowSpan& s,
                                                  int k) {
  const std::size_t n = s.n, b = s.b, a0 = s.a0, pitch = table.pitch();
  double *const nx = nx_.data(), *const ny = ny_.data(), *const nz = nz_.data(),
                *const zc = zc_.data(), *const re = re_.data(), *const im = im_.data(),
                *const bad = bad_.data(), *const zsum = zsum_.data(), *const nn = nn_.data();
  const double* const xc = x_center_.data() + a0;
  std::fill_n(re, n, 1.0);
  std::fill_n(im, n, 0.0);
  std::fill_n(bad, n, 0.0);
  std::fill_n(zsum, n, 0.0);
  for (std::size_t x = 0; x < n; ++x) nn[x] = nx[x] * nx[x] + ny[x] * ny[x] + nz[x] * nz[x];
  for (const CirclePoint& p : circle.points[static_cast<std::size_t>(k)]) {
    const std::size_t qb = b + static_cast<std::size_t>(p.dj);
    const double* const zq = z_.data() + qb * pitch + a0 + static_cast<std::size_t>(p.di);
    const double* const xq = xc + p.di;
    const double vy = y_center_[qb] - y_center_[b];
    ConcavityPoint(n, zq, xq, xc, zc, vy, nx, ny, nz, nn, re, im, bad, zsum);
  }
}

// The atan2 arguments of f3 at radius index k of the span's cells: the product of
// MultiplyCirclePoints where it gives the angle, else f3 itself by the literal formula (and the
// arguments of an angle of 0); clears complete_ where f3 is invalid.
void RegionFeatureEvaluator::ConcavityArguments(const ElevationMap& map,
                                                const CircleOffsets& circle,
                                                const ElevationTable& table, const RowSpan& s,
                                                int k) {
  const std::size_t n = s.n, total = row_start_.back();
  const int lo = s.lo, j = j0_ + s.t;
  const double yc = y_center_[s.b];
  const bool batched = circle.batched;
  unsigned char* const complete = complete_.data() + s.f0;
  const double *const nx = nx_.data(), *const ny = ny_.data(), *const nz = nz_.data(),
                      *const zc = zc_.data(), *const re = re_.data(), *const im = im_.data(),
                      *const bad = bad_.data(), *const zsum = zsum_.data();
  const double* const xc = x_center_.data() + s.a0;
  double* const y3 = AngleRow(angle_y_, k, 1, total, s.f0);
  double* const x3 = AngleRow(angle_x_, k, 1, total, s.f0);
  double* const f3 = concavity_deg_.data() + static_cast<std::size_t>(k) * total + s.f0;
  for (std::size_t x = 0; x < n; ++x) {
    y3[x] = 0.0;  // unless batched below
    x3[x] = 1.0;
    f3[x] = kNaN;
    if (!complete[x]) continue;
    if (batched) {
      if (std::isnan(zsum[x])) {
        complete[x] = 0;
        continue;
      }
      if (bad[x] <= 0.0 && std::isfinite(re[x]) && std::isfinite(im[x]) &&
          (re[x] != 0.0 || im[x] != 0.0)) {
        y3[x] = im[x];
        x3[x] = re[x];
        continue;
      }
    }
    const auto literal = ConcavityLiteral(map, table, circle, k, {lo + static_cast<int>(x), j},
                                          xc[x], yc, zc[x], {nx[x], ny[x], nz[x]});
    if (!literal) {
      complete[x] = 0;
      continue;
    }
    f3[x] = *literal;
  }
}

// Every atan2 of the region in one batch.
void RegionFeatureEvaluator::EvaluateAngles() {
  Atan2Batch(angle_y_.data(), angle_x_.data(), angle_.data(), kAngles * row_start_.back());
}

// The vectors: (*xi)[n] that of cells[n] where all its features are valid.
void RegionFeatureEvaluator::AssembleVectors(const std::vector<CellIndex>& cells,
                                             const ElevationTable& table,
                                             const Eigen::Vector2d& p_W_default, double cos_h,
                                             double sin_h,
                                             std::vector<std::optional<FeatureVector>>* xi) const {
  const std::size_t total = row_start_.back();
  for (std::size_t n = 0; n < cells.size(); ++n) {
    const CellIndex c = cells[n];
    const std::size_t t = static_cast<std::size_t>(c.j - j0_);
    const std::size_t f = row_start_[t] + static_cast<std::size_t>(c.i - lo_[t]);
    if (!complete_[f]) continue;
    const PcaResult* pca = &pca_[f * kFeatureRadiusCount];
    FeatureVector v;
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      const auto angle = [&](int q) { return angle_[(3 * k + q) * total + f]; };
      const double f3 = concavity_deg_[static_cast<std::size_t>(k) * total + f];
      v(4 * k + 0) = pca[k].curvature;                                       // f1
      v(4 * k + 1) = RadToDeg(angle(0));                                     // f2
      v(4 * k + 2) = std::isnan(f3) ? 90.0 + RadToDeg(angle(1)) / 8.0 : f3;  // f3
      v(4 * k + 3) = RadToDeg(angle(2));                                     // f4
    }
    // f1p, f2p, f3p (ComputePositionFeatures).
    const double dx = x_center_[static_cast<std::size_t>(c.i - table.ti0)] - p_W_default.x();
    const double dy = y_center_[static_cast<std::size_t>(c.j - table.tj0)] - p_W_default.y();
    v(kDistance) = std::sqrt(dx * dx + dy * dy);
    v(kLateral) = dx * -sin_h + dy * cos_h;
    v(kForward) = dx * cos_h + dy * sin_h;
    (*xi)[n] = v;
  }
}

std::vector<std::optional<FeatureVector>> ComputeFeatureVectors(const ElevationMap& map,
                                                                const std::vector<CellIndex>& cells,
                                                                const Eigen::Vector2d& p_W_default,
                                                                double heading_rad,
                                                                const FeatureOptions& options) {
  RegionFeatureEvaluator evaluator(options);
  std::vector<std::optional<FeatureVector>> xi;
  evaluator.Evaluate(map, cells, p_W_default, heading_rad, &xi);
  return xi;
}

}  // namespace foothold
