#pragma once
/// @file
/// PLY (Stanford polygon) files: header parsing and validation, the vertex element of ascii,
/// binary_little_endian and binary_big_endian bodies, and writing.

#include <string>
#include <string_view>

#include "foothold/io/point_cloud.h"
#include "parse_util.h"

namespace foothold::internal {

/// Parses the vertices of a PLY file; `path` only names the file in errors. Elements before
/// `vertex` are skipped (their sizes checked), elements after it are ignored.
/// @throws InputError for a malformed header, no vertex element or no x/y/z property, or a
///   body that does not hold the declared vertices (see docs/POINT_CLOUDS.md).
ParsedCloud ParsePly(std::string_view bytes, const std::string& path);

/// The bytes of a PLY file with one element `vertex` of properties `double x, y, z`,
/// binary_little_endian, or ascii (shortest round-trip decimal text) when `ascii`.
/// Precondition: all points finite.
std::string SerializePly(const PointCloud& cloud, bool ascii);

}  // namespace foothold::internal
