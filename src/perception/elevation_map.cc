#include "foothold/perception/elevation_map.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/perception/hole_filling.h"

namespace foothold {

namespace {
// docs/MAP_FORMAT.md, "The grid": the epsilon that puts 1.98 m into cell 198 at 1 cm cells (Table
// 6).
constexpr double kIndexEpsilon = 1e-9;

// The cell (i, j) of world point (x, y) on grid g, as GridGeometry::CellAt finds it; false outside
// the grid. floor(u) >= 0 iff u >= 0 and floor(u) < n iff u < n for an integer n, and for u >= 0
// the conversion to int truncates, which is floor: the same cell without calling floor().
inline bool CellOf(const GridGeometry& g, double x, double y, int& i, int& j) {
  const double u = (x - g.origin.x()) / g.resolution_m + kIndexEpsilon;
  const double v = (y - g.origin.y()) / g.resolution_m + kIndexEpsilon;
  if (!(u >= 0.0 && v >= 0.0 && u < g.cols && v < g.rows)) return false;
  i = static_cast<int>(u);
  j = static_cast<int>(v);
  return true;
}

// The shortest text that reads back as `v` (std::to_chars), for values in messages.
std::string Shortest(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

// True when p lies in the closed crop box xmin, xmax, ymin, ymax, zmin, zmax (MapOptions::crop).
inline bool InsideCrop(const std::array<double, 6>& b, const Eigen::Vector3d& p) {
  return p.x() >= b[0] && p.x() <= b[1] && p.y() >= b[2] && p.y() <= b[3] && p.z() >= b[4] &&
         p.z() <= b[5];
}

// Adds point p_W to moments m of its cell (i, j): x, y relative to the cell centre
// (GridGeometry::CellCenter), z relative to z_ref.
inline void AddToMoments(const GridGeometry& g, double z_ref, int i, int j,
                         const Eigen::Vector3d& p_W, CellMoments& m) {
  const double x = p_W.x() - (g.origin.x() + (i + 0.5) * g.resolution_m);
  const double y = p_W.y() - (g.origin.y() + (j + 0.5) * g.resolution_m);
  const double z = p_W.z() - z_ref;
  ++m.count;
  m.sx += x;
  m.sy += y;
  m.sz += z;
  m.sxx += x * x;
  m.sxy += x * y;
  m.sxz += x * z;
  m.syy += y * y;
  m.syz += y * z;
  m.szz += z * z;
}

// Adds a stream of points to the cells of a map with the moments of the current cell held in
// registers: consecutive points of a scan mostly share a cell, and the sums of each cell still
// take its points one by one in stream order, as ElevationMap::AddPoint would.
class MomentStream {
 public:
  MomentStream(const GridGeometry& g, double z_ref, std::vector<CellMoments>& cells)
      : g_(g), z_ref_(z_ref), cells_(cells) {}
  ~MomentStream() { Flush(); }

  /// AddPoint: false (and nothing added) outside the grid.
  bool Add(const Eigen::Vector3d& p_W) {
    int i, j;
    if (!CellOf(g_, p_W.x(), p_W.y(), i, j)) return false;
    const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(g_.cols) +
                          static_cast<std::size_t>(i);
    if (k != current_) {
      Flush();
      current_ = k;
      m_ = cells_[k];
      new_cells_ += m_.count == 0;  // the first point of this cell
    }
    AddToMoments(g_, z_ref_, i, j, p_W, m_);
    return true;
  }
  void Flush() {
    if (current_ != kNone) cells_[current_] = m_;
    current_ = kNone;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const GridGeometry& g_;
  double z_ref_;
  std::vector<CellMoments>& cells_;
  std::size_t current_{kNone};
  CellMoments m_;
  std::size_t new_cells_{0};

 public:
  /// Cells that got their first point from this stream.
  std::size_t new_cells() const { return new_cells_; }
};

}  // namespace

CellIndex GridGeometry::UncheckedCellAt(const Eigen::Vector2d& p_W) const {
  return {static_cast<int>(std::floor((p_W.x() - origin.x()) / resolution_m + kIndexEpsilon)),
          static_cast<int>(std::floor((p_W.y() - origin.y()) / resolution_m + kIndexEpsilon))};
}

std::optional<CellIndex> GridGeometry::CellAt(const Eigen::Vector2d& p_W) const {
  CellIndex c;
  if (!CellOf(*this, p_W.x(), p_W.y(), c.i, c.j)) return std::nullopt;
  return c;
}

Eigen::Vector2d GridGeometry::CellCenter(CellIndex c) const {
  return {origin.x() + (c.i + 0.5) * resolution_m, origin.y() + (c.j + 0.5) * resolution_m};
}

ElevationMap::ElevationMap(const GridGeometry& g, double z_ref)
    : geometry_(g), z_ref_(z_ref), cells_(g.cell_count()) {
  FOOTHOLD_CHECK(g.resolution_m > 0.0 && g.cols >= 0 && g.rows >= 0,
                 "bad grid " << g.cols << "x" << g.rows << " at " << g.resolution_m);
}

bool ElevationMap::AddPoint(const Eigen::Vector3d& p_W) {
  int i, j;
  if (!CellOf(geometry_, p_W.x(), p_W.y(), i, j)) return false;
  const std::size_t k = geometry_.Linear({i, j});
  AddToMoments(geometry_, z_ref_, i, j, p_W, cells_[k]);
  if (!filled_.empty()) filled_[k] = kUnknownHeight;  // measured now: its filled height goes
  return true;
}

const CellMoments& ElevationMap::moments(CellIndex c) const {
  FOOTHOLD_CHECK(geometry_.Contains(c), "cell (" << c.i << "," << c.j << ") outside "
                                                 << geometry_.cols << "x" << geometry_.rows);
  return cells_[geometry_.Linear(c)];
}

std::optional<double> ElevationMap::elevation(CellIndex c) const {
  const CellMoments& m = moments(c);
  if (m.count == 0) return std::nullopt;
  return MeanHeight(m);
}

std::optional<double> ElevationMap::ElevationAt(const Eigen::Vector2d& p_W) const {
  const auto c = geometry_.CellAt(p_W);
  if (!c) return std::nullopt;
  return elevation(*c);
}

std::string_view CellSourceName(CellSource source) {
  return EnumName(kCellSourceNames, source).value_or("unknown");
}

CellSource ElevationMap::source(CellIndex c) const {
  const CellMoments& m = moments(c);
  if (m.count > 0) return CellSource::kMeasured;
  if (!filled_.empty() && !std::isnan(filled_[geometry_.Linear(c)])) return CellSource::kFilled;
  return CellSource::kUnknown;
}

std::optional<double> ElevationMap::filled_elevation(CellIndex c) const {
  if (source(c) != CellSource::kFilled) return std::nullopt;
  return filled_[geometry_.Linear(c)];
}

std::optional<double> ElevationMap::ground_elevation(CellIndex c) const {
  FOOTHOLD_CHECK(geometry_.Contains(c), "cell (" << c.i << "," << c.j << ") outside "
                                                 << geometry_.cols << "x" << geometry_.rows);
  const double z = GroundElevationLinear(geometry_.Linear(c));
  if (std::isnan(z)) return std::nullopt;
  return z;
}

std::size_t ElevationMap::filled_cell_count() const {
  if (filled_.empty()) return 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    n += cells_[k].count == 0 && !std::isnan(filled_[k]);
  }
  return n;
}

void ElevationMap::SetFilledLayer(std::vector<double> heights, double max_width_m) {
  FOOTHOLD_CHECK(heights.size() == cells_.size(),
                 heights.size() << " filled heights for " << cells_.size() << " cells");
  FOOTHOLD_CHECK(std::isfinite(max_width_m) && max_width_m > 0.0,
                 "hole-filling width " << max_width_m);
  for (std::size_t k = 0; k < heights.size(); ++k) {
    if (std::isnan(heights[k])) continue;  // the moments are read only where a height is given
    FOOTHOLD_CHECK(std::isfinite(heights[k]) && cells_[k].count == 0,
                   "filled height " << heights[k] << " for cell " << k << " with "
                                    << cells_[k].count << " points");
  }
  filled_ = std::move(heights);
  fill_holes_m_ = max_width_m;
}

void ElevationMap::ClearFilledLayer() {
  filled_.clear();
  fill_holes_m_ = 0.0;
}

std::size_t ElevationMap::valid_cell_count() const {
  std::size_t n = 0;
  for (const auto& m : cells_) n += m.count > 0;
  return n;
}

std::optional<std::pair<double, double>> ElevationMap::ElevationRange() const {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& m : cells_) {
    if (m.count == 0) continue;
    const double z = z_ref_ + m.sz / m.count;
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  if (lo > hi) return std::nullopt;
  return std::make_pair(lo, hi);
}

void RequireGridWithinLimit(double cols, double rows, double span_x_m, double span_y_m,
                            double resolution_m, const std::string& what) {
  const double cells = cols * rows;
  if (cells <= static_cast<double>(kMaxMapCells)) return;
  // Counts as integers while they are exact, else in exponent form.
  const auto count = [](double v) {
    std::ostringstream out;
    if (v < 1e15) {
      out << static_cast<std::uint64_t>(v);
    } else {
      out.precision(3);
      out << v;
    }
    return out.str();
  };
  std::ostringstream out;
  out.precision(6);
  out << "a map of " << what << ", whose points span " << span_x_m << " m x " << span_y_m
      << " m, at resolution " << resolution_m << " m would have " << count(cols) << " x "
      << count(rows) << " = " << count(cells) << " cells (";
  out.precision(3);
  out << cells * static_cast<double>(kMapBytesPerCell) / 1e9
      << " GB with its features), more than the limit of "
      << static_cast<double>(kMaxMapBytes) / 1e9 << " GB (" << kMaxMapCells
      << " cells); crop the cloud (--crop) or use a coarser resolution";
  throw InputError(out.str());
}

std::optional<std::string> MapOriginProblem(const Eigen::Vector2d& origin,
                                            const CloudBounds& bounds, std::size_t points_in_grid) {
  if (points_in_grid > 0 && origin.x() <= bounds.max.x() && origin.y() <= bounds.max.y()) {
    return std::nullopt;
  }
  std::ostringstream out;
  out.precision(10);
  out << "leaves no point in the grid: the points span x [" << bounds.min.x() << ", "
      << bounds.max.x() << "] and y [" << bounds.min.y() << ", " << bounds.max.y()
      << "] m, and only points with x and y at or above the origin are mapped; give an origin at "
         "or below ("
      << bounds.min.x() << ", " << bounds.min.y() << ") to keep them all";
  return out.str();
}

std::optional<CroppedExtent> ComputeCroppedExtent(const PointCloud& cloud,
                                                  const std::optional<std::array<double, 6>>& crop,
                                                  const std::optional<Eigen::Vector2d>& origin,
                                                  const std::string& what) {
  const auto bad_point = [&](std::size_t k, const char* problem) {
    const Eigen::Vector3d& p = cloud.points[k];
    std::ostringstream out;
    out << what << " has " << problem << " (" << Shortest(p.x()) << ", " << Shortest(p.y()) << ", "
        << Shortest(p.z()) << ") at index " << k;
    throw InputError(out.str());
  };
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  CroppedExtent extent;
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3d& p = cloud.points[k];
    // PointCloud promises finite points; a NaN here would poison the bounds (and the grid size).
    if (!p.allFinite()) bad_point(k, "a non-finite point; drop such points before mapping:");
    if (p.cwiseAbs().maxCoeff() > kMaxPointCoordinateM) {
      bad_point(k, "a point beyond the coordinate limit of +-1e6 m (kMaxPointCoordinateM):");
    }
    if (crop && !InsideCrop(*crop, p)) continue;
    ++extent.kept;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    if (!origin || (p.x() >= origin->x() && p.y() >= origin->y())) ++extent.at_or_above_origin;
  }
  if (extent.kept == 0) return std::nullopt;
  extent.bounds = {lo, hi};
  return extent;
}

bool PointsOnGridLattice(const PointCloud& cloud, const std::optional<std::array<double, 6>>& crop,
                         const Eigen::Vector2d& min_xy, double resolution_m) {
  constexpr std::size_t kMaxSamples = 65536;
  constexpr double kTolerance = 0.05;  // of a cell: rounding of stored coordinates is far below
  constexpr double kShare = 0.95;      // tolerates a few points off the lattice
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / kMaxSamples);
  std::size_t seen = 0, on = 0;
  const auto near_lattice = [&](double v, double v0) {
    const double t = (v - v0) / resolution_m;
    return std::abs(t - std::round(t)) <= kTolerance;
  };
  // Misses beyond (1 - kShare) of all samples decide "no lattice" at once: a scan stops after a
  // few thousand points.
  const double max_misses =
      (1.0 - kShare) * static_cast<double>((cloud.size() + stride - 1) / stride);
  for (std::size_t k = 0; k < cloud.size(); k += stride) {
    const Eigen::Vector3d& p = cloud.points[k];
    if (crop && !InsideCrop(*crop, p)) continue;
    ++seen;
    on += near_lattice(p.x(), min_xy.x()) && near_lattice(p.y(), min_xy.y());
    if (static_cast<double>(seen - on) > max_misses) return false;
  }
  // A handful of points lies on some lattice by chance; a voxel-filtered cloud has many.
  constexpr std::size_t kMinSamples = 64;
  return seen >= kMinSamples && static_cast<double>(on) >= kShare * static_cast<double>(seen);
}

MapBuildResult BuildElevationMap(const PointCloud& cloud, const MapOptions& options,
                                 const std::string& what) {
  if (!(options.resolution_m > 0.0) || !std::isfinite(options.resolution_m)) {
    std::ostringstream out;
    out << "the map resolution must be a positive number of metres, got " << options.resolution_m
        << " for " << what;
    throw InputError(out.str());
  }
  if (options.origin && !options.origin->allFinite()) {
    std::ostringstream out;
    out << "the map origin (" << options.origin->x() << ", " << options.origin->y() << ") for "
        << what << " is not finite";
    throw InputError(out.str());
  }
  if (!std::isfinite(options.fill_holes_m) || options.fill_holes_m < 0.0) {
    std::ostringstream out;
    out << "the hole-filling width must be a finite number of metres >= 0, got "
        << options.fill_holes_m << " for " << what;
    throw InputError(out.str());
  }
  if (cloud.empty()) throw InputError(what + " has no points to map");
  MapBuildStats stats;
  stats.points_in = cloud.size();

  // Pass 1 over the cloud: bounds of the kept points (needed for the grid size, Eq. 7).
  const std::optional<CroppedExtent> extent =
      ComputeCroppedExtent(cloud, options.crop, options.origin, what);
  if (!extent) {
    throw InputError("the crop box keeps none of the " + std::to_string(cloud.size()) +
                     " points of " + what);
  }
  const Eigen::Vector3d lo = extent->bounds.min, hi = extent->bounds.max;
  const std::size_t kept = extent->kept;
  stats.dropped_crop = cloud.size() - kept;

  GridGeometry g;
  g.resolution_m = options.resolution_m;
  g.origin = options.origin ? *options.origin : Eigen::Vector2d(lo.x(), lo.y());  // Eq. 7
  if (!options.origin && options.origin_rule == OriginRule::kAuto &&
      PointsOnGridLattice(cloud, options.crop, g.origin, g.resolution_m)) {
    g.origin -= Eigen::Vector2d::Constant(0.5 * g.resolution_m);  // lattice points at cell centres
    stats.lattice_origin = true;
  }
  if (const auto problem = MapOriginProblem(g.origin, extent->bounds, extent->at_or_above_origin)) {
    std::ostringstream out;
    out.precision(10);
    out << "map option origin (" << g.origin.x() << ", " << g.origin.y() << ") for " << what << " "
        << *problem;
    throw InputError(out.str());
  }
  const double span_x = hi.x() - g.origin.x();
  const double span_y = hi.y() - g.origin.y();
  const double cols = std::floor(span_x / g.resolution_m + kIndexEpsilon) + 1.0;
  const double rows = std::floor(span_y / g.resolution_m + kIndexEpsilon) + 1.0;
  RequireGridWithinLimit(cols, rows, span_x, span_y, g.resolution_m, what);
  g.cols = static_cast<int>(cols);
  g.rows = static_cast<int>(rows);

  // z_ref: a round value near the data, so local z stays small and the file is readable.
  const double z_ref = std::floor(lo.z());
  ElevationMap map(g, z_ref);
  std::size_t measured = 0;  // cells with a point
  {
    // Pass 2: every kept point into its cell (AddPoint, with the current cell in registers).
    MomentStream stream(map.geometry(), z_ref, map.mutable_moments());
    std::size_t used = 0;
    if (!options.crop) {
      for (const auto& p : cloud.points) used += stream.Add(p);
    } else {
      for (const auto& p : cloud.points) {
        if (InsideCrop(*options.crop, p)) used += stream.Add(p);
      }
    }
    stats.points_used = used;
    stats.dropped_outside = kept - used;
    measured = stream.new_cells();
  }
  const HoleFillStats filled = FillHoles(map, options.fill_holes_m, measured);
  stats.filled_cells = filled.filled;
  stats.unknown_cells = filled.unknown_left;
  return {std::move(map), stats};
}

}  // namespace foothold
