#include "foothold/io/point_cloud.h"

#include "foothold/base/error.h"

namespace foothold {

CloudBounds ComputeBounds(const PointCloud& cloud) {
  FOOTHOLD_CHECK(!cloud.empty(), "bounds of an empty cloud");
  CloudBounds b{cloud.points.front(), cloud.points.front()};
  for (const auto& p : cloud.points) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

}  // namespace foothold
