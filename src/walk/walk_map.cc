#include "foothold/walk/walk_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "foothold/core/error.h"

namespace foothold {
namespace {

// Accumulates the heights of cells into MapHeightStats.
struct StatsAccumulator {
  MapHeightStats stats;
  double sum{0.0};
  void Add(const ElevationMap& map, CellIndex c) {
    ++stats.cells;
    const std::optional<double> z = map.elevation(c);
    if (!z) return;
    if (stats.valid == 0) {
      stats.min_z = *z;
      stats.max_z = *z;
    } else {
      stats.min_z = std::min(stats.min_z, *z);
      stats.max_z = std::max(stats.max_z, *z);
    }
    ++stats.valid;
    sum += *z;
  }
  MapHeightStats Finish() {
    if (stats.valid > 0) stats.mean_z = sum / stats.valid;
    return stats;
  }
};

// Distance from p to the segment a-b.
double DistanceToSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

template <typename Inside>
MapHeightStats CollectInBox(const ElevationMap& map, const Eigen::Vector2d& lo,
                            const Eigen::Vector2d& hi, const Inside& inside,
                            const Eigen::Vector2d& p_own) {
  const GridGeometry& g = map.geometry();
  StatsAccumulator acc;
  const CellIndex c_lo = g.UncheckedCellAt(lo);
  const CellIndex c_hi = g.UncheckedCellAt(hi);
  const std::optional<CellIndex> own = g.CellAt(p_own);
  bool own_seen = false;
  for (int j = std::max(0, c_lo.j); j <= std::min(g.rows - 1, c_hi.j); ++j) {
    for (int i = std::max(0, c_lo.i); i <= std::min(g.cols - 1, c_hi.i); ++i) {
      const CellIndex c{i, j};
      if (!inside(g.CellCenter(c))) continue;
      if (own && c == *own) own_seen = true;
      acc.Add(map, c);
    }
  }
  // The cell under the point itself always belongs to its neighbourhood.
  if (own && !own_seen) acc.Add(map, *own);
  return acc.Finish();
}

}  // namespace

std::string_view MapSourceName(MapSource source) {
  switch (source) {
    case MapSource::kCamera: return "camera";
    case MapSource::kPrior: return "prior";
    case MapSource::kExact: return "exact";
  }
  FOOTHOLD_CHECK(false, "unknown map source " << static_cast<int>(source));
}

MapSource ParseMapSource(std::string_view text, std::string_view what) {
  if (text == "camera") return MapSource::kCamera;
  if (text == "prior") return MapSource::kPrior;
  if (text == "exact") return MapSource::kExact;
  throw InputError(std::string(what) + ": unknown map source '" + std::string(text) +
                   "' (expected camera, prior or exact)");
}

MapHeightStats HeightsInDisc(const ElevationMap& map, const Eigen::Vector2d& p_W, double radius_m) {
  const Eigen::Vector2d r(radius_m, radius_m);
  return CollectInBox(
      map, p_W - r, p_W + r,
      [&](const Eigen::Vector2d& c) { return (c - p_W).norm() <= radius_m + 1e-9; }, p_W);
}

MapHeightStats HeightsAlongSegment(const ElevationMap& map, const Eigen::Vector2d& a_W,
                                   const Eigen::Vector2d& b_W, double radius_m) {
  const Eigen::Vector2d r(radius_m, radius_m);
  return CollectInBox(
      map, a_W.cwiseMin(b_W) - r, a_W.cwiseMax(b_W) + r,
      [&](const Eigen::Vector2d& c) { return DistanceToSegment(a_W, b_W, c) <= radius_m + 1e-9; },
      a_W);
}

std::optional<double> FootholdElevation(const ElevationMap& map, const Eigen::Vector2d& p_W,
                                        double fallback_radius_m) {
  if (std::optional<double> z = map.ElevationAt(p_W)) return z;
  const MapHeightStats s = HeightsInDisc(map, p_W, fallback_radius_m);
  if (s.valid == 0) return std::nullopt;
  return s.mean_z;
}

}  // namespace foothold
