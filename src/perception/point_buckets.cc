#include "foothold/perception/point_buckets.h"

#include "foothold/base/error.h"

namespace foothold {

PointBuckets::PointBuckets(const GridGeometry& geometry, const PointCloud& cloud,
                           const std::optional<std::array<double, 6>>& crop)
    : geometry_(geometry) {
  const auto inside_crop = [&](const Eigen::Vector3d& p) {
    if (!crop) return true;
    const auto& b = *crop;
    return p.x() >= b[0] && p.x() <= b[1] && p.y() >= b[2] && p.y() <= b[3] && p.z() >= b[4] &&
           p.z() <= b[5];
  };
  // Counting sort: one pass for the counts, one to place the points in cloud order.
  std::vector<std::size_t> cell_of(cloud.size());
  offsets_.assign(geometry.cell_count() + 1, 0);
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const auto& p = cloud.points[k];
    const auto c = inside_crop(p) ? geometry.CellAt(p.head<2>()) : std::nullopt;
    if (!c) {
      cell_of[k] = kNone;
      ++dropped_;
      continue;
    }
    cell_of[k] = geometry.Linear(*c);
    ++offsets_[cell_of[k] + 1];
  }
  for (std::size_t c = 0; c < geometry.cell_count(); ++c) offsets_[c + 1] += offsets_[c];
  points_.resize(offsets_.back());
  std::vector<std::size_t> next(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    if (cell_of[k] == kNone) continue;
    points_[next[cell_of[k]]++] = cloud.points[k];
  }
}

std::span<const Eigen::Vector3d> PointBuckets::points(CellIndex c) const {
  FOOTHOLD_CHECK(geometry_.Contains(c), "cell (" << c.i << "," << c.j << ") outside "
                                                 << geometry_.cols << "x" << geometry_.rows);
  const std::size_t k = geometry_.Linear(c);
  return {points_.data() + offsets_[k], offsets_[k + 1] - offsets_[k]};
}

bool PointBuckets::Matches(const ElevationMap& map) const {
  const GridGeometry& g = map.geometry();
  if (g.cols != geometry_.cols || g.rows != geometry_.rows ||
      g.resolution_m != geometry_.resolution_m || g.origin != geometry_.origin) {
    return false;
  }
  const auto& moments = map.all_moments();
  for (std::size_t k = 0; k < moments.size(); ++k) {
    if (moments[k].count != offsets_[k + 1] - offsets_[k]) return false;
  }
  return true;
}

}  // namespace foothold
