#pragma once
/// @file
/// Small helpers for writing MJCF text, and the names the writers give that World looks up.

#include <cstdio>
#include <string>

namespace foothold::internal {

/// `value` with 17 significant digits: the XML round-trips every double exactly, so the model
/// MuJoCo compiles has the very numbers the library computed.
inline std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value == 0.0 ? 0.0 : value);
  return buffer;
}

/// Name of the geom of TerrainBox k is this prefix followed by k (terrain_mjcf.cc); World finds
/// the terrain's boxes by it.
inline constexpr const char* kTerrainBoxGeomPrefix = "terrain_box";

}  // namespace foothold::internal
