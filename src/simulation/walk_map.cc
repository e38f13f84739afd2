#include "foothold/simulation/walk_map.h"

#include <string>

#include "foothold/base/error.h"

namespace foothold {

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

std::optional<double> FootholdElevation(const ElevationMap& map, const Eigen::Vector2d& p_W,
                                        double fallback_radius_m) {
  if (std::optional<double> z = map.ElevationAt(p_W)) return z;
  const MapHeightStats s = HeightsInDisc(map, p_W, fallback_radius_m);
  if (s.valid == 0) return std::nullopt;
  return s.mean_z;
}

}  // namespace foothold
