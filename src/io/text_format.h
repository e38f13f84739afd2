#pragma once
/// @file
/// Plain text point clouds (.xyz, .txt, .csv): one point per line, x y z first.

#include <string>
#include <string_view>

#include "foothold/io/point_cloud.h"
#include "parse_util.h"

namespace foothold::internal {

/// Parses a text cloud; `path` only names the file in errors. Each non-empty line that does
/// not start with '#' is a point: fields separated by commas (when the line has a comma) or by
/// spaces and tabs; the first three fields are x, y, z, further fields are ignored. The first
/// such line is skipped as a column header when its first three fields are x, y, z (any case).
/// `format` becomes ParsedCloud::format ("xyz" or "csv").
/// @throws InputError naming the line of a non-numeric value or of a line with fewer than
///   three fields.
ParsedCloud ParseText(std::string_view bytes, const std::string& path, const std::string& format);

/// The text of `cloud`, one point per line in shortest round-trip form; comma separated with
/// an "x,y,z" header line when `csv`, else space separated without header.
std::string SerializeText(const PointCloud& cloud, bool csv);

}  // namespace foothold::internal
