#pragma once
/// @file
/// Small parsing helpers shared by the point cloud readers (not part of the public API).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/io/point_cloud.h"

namespace foothold::internal {

/// Every point a file holds, finite or not, in file order, and the format that was parsed
/// (one of the CloudReadResult::format names).
struct ParsedCloud {
  std::vector<Eigen::Vector3d> points;
  std::string format;
};

/// Throws InputError("point cloud '<path>' <problem>"); `problem` completes the sentence.
[[noreturn]] void ThrowCloudError(const std::string& path, const std::string& problem);

/// Parses a whole token as a double: decimal or exponent notation, an optional leading '+' or
/// '-', and "nan"/"inf"/"infinity" (any case). std::nullopt if anything is left over or the
/// token is empty. A finite literal beyond the double range (e.g. 1e999) gives +-infinity, as
/// strtod does.
std::optional<double> ParseDoubleToken(std::string_view token);

/// Parses a whole token as a non-negative integer (decimal digits only).
std::optional<std::uint64_t> ParseCountToken(std::string_view token);

/// Splits `line` at runs of spaces and tabs into `tokens` (cleared first); no empty tokens.
void SplitWhitespace(std::string_view line, std::vector<std::string_view>& tokens);

/// `text` without leading and trailing spaces, tabs and carriage returns.
std::string_view Trim(std::string_view text);

/// A short printable excerpt of `text` for error messages: at most 24 characters, anything
/// outside printable ASCII shown as '?', "..." appended when cut.
std::string Excerpt(std::string_view text);

/// Iterates over the lines of a buffer. A line excludes its '\n' and a trailing '\r'.
class LineCursor {
 public:
  /// Starts at byte `position` of `text`, which is line `first_line_number` (1-based).
  explicit LineCursor(std::string_view text, std::size_t position = 0,
                      std::size_t first_line_number = 1)
      : text_(text), position_(position), next_line_number_(first_line_number) {}

  /// Reads the next line into `line`; false at the end of the buffer.
  bool Next(std::string_view& line);
  /// 1-based number of the line last returned by Next().
  std::size_t line_number() const { return next_line_number_ - 1; }
  /// Byte offset just after the line last returned (after its '\n').
  std::size_t position() const { return position_; }

 private:
  std::string_view text_;
  std::size_t position_;
  std::size_t next_line_number_;
};

/// Binary scalar types of PCD fields and PLY properties.
enum class ScalarType {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64
};

/// Size of one value of `type` in bytes.
std::size_t ScalarSize(ScalarType type);

/// Loads one value of `type` from `bytes` (unaligned), little endian unless `big_endian`,
/// widened to double (exact for all types except 64-bit integers beyond 2^53).
double LoadScalar(const unsigned char* bytes, ScalarType type, bool big_endian);

/// Rounds a value parsed from text to the precision of `type` the way a binary file of that
/// type would hold it: float32 values are rounded to float (beyond its range to +-infinity);
/// other types are returned unchanged.
double RoundToDeclaredType(double value, ScalarType type);

/// Appends the shortest decimal text that reads back as exactly `value` (std::to_chars).
void AppendShortest(std::string& out, double value);

/// Appends the coordinates of `cloud`: as text, one point per line, x y z separated by
/// `separator` in shortest round-trip form; or, when `separator` is '\0', as raw little-endian
/// float64 triples.
void AppendCoordinates(std::string& out, const PointCloud& cloud, char separator);

}  // namespace foothold::internal
