#include "foothold/simulation/walk_map.h"

#include <string>

#include "foothold/base/error.h"

namespace foothold {

std::string_view MapSourceName(MapSource source) {
  const std::optional<std::string_view> name = EnumName(kMapSourceNames, source);
  FOOTHOLD_CHECK(name, "unknown map source " << static_cast<int>(source));
  return *name;
}

MapSource ParseMapSource(std::string_view text, std::string_view what) {
  if (const std::optional<MapSource> source = ParseEnum(kMapSourceNames, text)) return *source;
  throw InputError(std::string(what) + ": unknown map source '" + std::string(text) +
                   "' (expected " + JoinEnumNames(kMapSourceNames) + ")");
}

std::optional<double> FootholdElevation(const ElevationMap& map, const Eigen::Vector2d& p_W,
                                        double fallback_radius_m) {
  if (std::optional<double> z = map.ElevationAt(p_W)) return z;
  const MapHeightStats s = HeightsInDisc(map, p_W, fallback_radius_m);
  if (s.valid == 0) return std::nullopt;
  return s.mean_z;
}

}  // namespace foothold
