#include "foothold/map/elevation_map.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/core/error.h"

namespace foothold {

namespace {
// DESIGN.md 3.3: the epsilon that puts 1.98 m into cell 198 at 1 cm cells (Table 6).
constexpr double kIndexEpsilon = 1e-9;
}  // namespace

CellIndex GridGeometry::UncheckedCellAt(const Eigen::Vector2d& p_W) const {
  return {static_cast<int>(std::floor((p_W.x() - origin.x()) / resolution + kIndexEpsilon)),
          static_cast<int>(std::floor((p_W.y() - origin.y()) / resolution + kIndexEpsilon))};
}

std::optional<CellIndex> GridGeometry::CellAt(const Eigen::Vector2d& p_W) const {
  const double fi = std::floor((p_W.x() - origin.x()) / resolution + kIndexEpsilon);
  const double fj = std::floor((p_W.y() - origin.y()) / resolution + kIndexEpsilon);
  if (!(fi >= 0.0 && fj >= 0.0 && fi < cols && fj < rows)) return std::nullopt;
  return CellIndex{static_cast<int>(fi), static_cast<int>(fj)};
}

Eigen::Vector2d GridGeometry::CellCenter(CellIndex c) const {
  return {origin.x() + (c.i + 0.5) * resolution, origin.y() + (c.j + 0.5) * resolution};
}

ElevationMap::ElevationMap(const GridGeometry& g, double z_ref)
    : geometry_(g), z_ref_(z_ref), cells_(g.cell_count()) {
  FOOTHOLD_CHECK(g.resolution > 0.0 && g.cols >= 0 && g.rows >= 0,
                 "bad grid " << g.cols << "x" << g.rows << " at " << g.resolution);
}

bool ElevationMap::AddPoint(const Eigen::Vector3d& p_W) {
  const auto c = geometry_.CellAt(p_W.head<2>());
  if (!c) return false;
  const Eigen::Vector2d center = geometry_.CellCenter(*c);
  const double x = p_W.x() - center.x();
  const double y = p_W.y() - center.y();
  const double z = p_W.z() - z_ref_;
  CellMoments& m = cells_[geometry_.Linear(*c)];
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
  return z_ref_ + m.sz / m.count;  // Eq. 10
}

std::optional<double> ElevationMap::ElevationAt(const Eigen::Vector2d& p_W) const {
  const auto c = geometry_.CellAt(p_W);
  if (!c) return std::nullopt;
  return elevation(*c);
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
  if (cloud.empty()) throw InputError(what + " has no points to map");
  MapBuildStats stats;
  stats.points_in = cloud.size();

  auto inside_crop = [&](const Eigen::Vector3d& p) {
    if (!options.crop) return true;
    const auto& b = *options.crop;
    return p.x() >= b[0] && p.x() <= b[1] && p.y() >= b[2] && p.y() <= b[3] && p.z() >= b[4] &&
           p.z() <= b[5];
  };
  // Pass 1 over the cloud: bounds of the kept points (needed for the grid size, Eq. 7).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3d& p = cloud.points[k];
    // PointCloud promises finite points; a NaN here would poison the bounds (and the grid size).
    if (!p.allFinite()) {
      std::ostringstream out;
      out << what << " has a non-finite point (" << p.x() << ", " << p.y() << ", " << p.z()
          << ") at index " << k << "; drop such points before mapping";
      throw InputError(out.str());
    }
    if (!inside_crop(p)) continue;
    ++kept;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  stats.dropped_crop = cloud.size() - kept;
  if (kept == 0)
    throw InputError("the crop box keeps none of the " + std::to_string(cloud.size()) +
                     " points of " + what);

  GridGeometry g;
  g.resolution = options.resolution_m;
  g.origin = options.origin ? *options.origin : Eigen::Vector2d(lo.x(), lo.y());  // Eq. 7
  const double span_x = hi.x() - g.origin.x();
  const double span_y = hi.y() - g.origin.y();
  if (span_x < 0.0 || span_y < 0.0) {
    throw InputError("the map origin (" + std::to_string(g.origin.x()) + ", " +
                     std::to_string(g.origin.y()) + ") lies beyond every point of " + what);
  }
  const double cols = std::floor(span_x / g.resolution + kIndexEpsilon) + 1.0;
  const double rows = std::floor(span_y / g.resolution + kIndexEpsilon) + 1.0;
  if (cols * rows > 4.0e8) {
    throw InputError("a map of " + what + " at resolution " + std::to_string(g.resolution) +
                     " m would have " + std::to_string(cols * rows) +
                     " cells; use a coarser resolution or a crop box");
  }
  g.cols = static_cast<int>(cols);
  g.rows = static_cast<int>(rows);

  // z_ref: a round value near the data, so local z stays small and the file is readable.
  const double z_ref = std::floor(lo.z());
  ElevationMap map(g, z_ref);
  for (const auto& p : cloud.points) {
    if (!inside_crop(p)) continue;
    if (map.AddPoint(p)) {
      ++stats.points_used;
    } else {
      ++stats.dropped_outside;
    }
  }
  return {std::move(map), stats};
}

}  // namespace foothold
