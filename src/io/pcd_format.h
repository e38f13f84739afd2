#pragma once
/// @file
/// PCD (Point Cloud Library) files: header parsing and validation, DATA ascii, binary and
/// binary_compressed bodies, and writing.

#include <string>
#include <string_view>

#include "foothold/io/point_cloud.h"
#include "parse_util.h"

namespace foothold::internal {

/// Parses the bytes of a PCD file; `path` only names the file in errors.
/// @throws InputError for a malformed header, missing x/y/z fields, or a body that does not
///   hold exactly the declared points (see docs/POINT_CLOUDS.md).
ParsedCloud ParsePcd(std::string_view bytes, const std::string& path);

/// The bytes of a PCD v0.7 file with fields x y z as float64 (TYPE F, SIZE 8), DATA binary or
/// DATA ascii (shortest round-trip decimal text). Precondition: all points finite.
std::string SerializePcd(const PointCloud& cloud, bool ascii);

}  // namespace foothold::internal
