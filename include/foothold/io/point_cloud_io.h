#pragma once
/// @file
/// Reading and writing point cloud files (PCD, PLY, XYZ/CSV text) with validation: a file whose
/// header and body disagree, that lacks x/y/z, or that is truncated is rejected with an InputError
/// naming the file; it is never padded with zeros. Non-finite points are dropped and counted.
/// See docs/POINT_CLOUDS.md for the formats, what is validated and which reader handles what.

#include <cstddef>
#include <string>
#include <string_view>

#include "foothold/io/point_cloud.h"

namespace foothold {

/// What ReadPointCloud found in a file.
struct CloudReadResult {
  /// The finite points of the file, in file order, in the file's frame and units (assumed metres).
  PointCloud cloud;
  /// Number of points the file holds (as parsed), finite or not.
  std::size_t points_read{0};
  /// Points with a NaN or infinite x, y or z coordinate; dropped from `cloud` and counted here.
  std::size_t dropped_nonfinite{0};
  /// The format that was parsed: "pcd-ascii", "pcd-binary", "pcd-binary_compressed", "ply-ascii",
  /// "ply-binary", "xyz" or "csv".
  std::string format;
};

/// The file formats of ReadPointCloud, chosen from the extension.
enum class PointCloudFormat { kPcd, kPly, kXyz, kCsv };

/// The format of `path` from its extension (case-insensitive): .pcd, .ply, .xyz/.txt, .csv.
/// @throws InputError naming `path` (as `role`, e.g. "point cloud") for any other extension.
PointCloudFormat PointCloudFormatFromPath(const std::string& path,
                                          const std::string& role = "point cloud");

/// Parses the bytes of a point cloud file of `format` held in memory, with every check of
/// ReadPointCloud; `name` stands for the file in messages ("point cloud '<name>' ...").
/// @throws InputError as ReadPointCloud does.
CloudReadResult ReadPointCloudFromBuffer(std::string_view bytes, PointCloudFormat format,
                                         const std::string& name);

/// Reads a point cloud file chosen by its extension (case-insensitive):
///  - `.pcd`: PCD v0.7 with DATA ascii, binary or binary_compressed (LZF);
///  - `.ply`: PLY with format ascii, binary_little_endian or binary_big_endian (vertex x, y, z);
///  - `.xyz`, `.txt`, `.csv`: text, one point per line, x y z first and extra columns ignored;
///    separators space, tab or comma; empty lines and lines starting with '#' are skipped.
/// Coordinates are returned as doubles (float fields are widened exactly).
/// The file is read whole (ReadWholeFile, at most kMaxReadFileBytes = 4 GiB).
/// @throws InputError (one sentence naming `path`) if the file is missing, a directory,
///   unreadable, larger than kMaxReadFileBytes, read short, empty, has an unknown extension, a
///   malformed or lying header (more points declared than the body holds), a truncated body, no
///   x/y/z fields, non-numeric text (the message gives the line number), a finite coordinate
///   beyond kMaxPointCoordinateM (the message gives the point's index and value), or no finite
///   point at all.
CloudReadResult ReadPointCloud(const std::string& path);

/// Writes `cloud` to `path`, the format chosen by the extension (case-insensitive):
///  - `.pcd`: PCD v0.7, fields x y z as float64 (SIZE 8, TYPE F); DATA binary by default, or
///    DATA ascii when `ascii` is true;
///  - `.ply`: PLY with vertex properties `double x, y, z`; binary_little_endian by default, or
///    ascii when `ascii` is true;
///  - `.xyz`, `.txt` (space separated) and `.csv` (comma separated, with an "x,y,z" header
///    line): text; `ascii` is ignored.
/// Text is the shortest decimal form that reads back as the same double, so every format
/// round-trips through ReadPointCloud bit-exactly.
/// The file is written atomically (WriteFileAtomically): on failure no partial file is left.
/// @throws InputError naming `path` for an unknown extension, an empty cloud, a non-finite
///   point or one beyond kMaxPointCoordinateM (the message gives its index), or an I/O failure.
void WritePointCloud(const std::string& path, const PointCloud& cloud, bool ascii = false);

}  // namespace foothold
