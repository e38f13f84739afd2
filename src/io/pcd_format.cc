#include "pcd_format.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "foothold/base/error.h"
#include "lzf.h"

namespace foothold::internal {
namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string name;
  std::size_t size{4};
  char type{'F'};
  std::size_t count{1};
  ScalarType scalar{ScalarType::kFloat32};
  std::size_t byte_offset{0};   // of the field inside one point record [bytes]
  std::size_t value_offset{0};  // index of the field's first value on an ascii line
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t point_bytes{0};
  std::size_t values_per_point{0};
  std::uint64_t points{0};
  PcdData data{PcdData::kAscii};
  std::size_t body_offset{0};      // first byte after the DATA line
  std::size_t body_first_line{0};  // 1-based line number of that byte
  std::size_t xyz[3]{0, 0, 0};     // indices into fields of x, y, z
};

std::string Join(const std::vector<std::string_view>& tokens, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < tokens.size(); ++i) {
    if (!out.empty()) out += ' ';
    out += tokens[i];
  }
  return out;
}

std::optional<ScalarType> PcdScalarType(char type, std::size_t size) {
  switch (type) {
    case 'F':
      if (size == 4) return ScalarType::kFloat32;
      if (size == 8) return ScalarType::kFloat64;
      return std::nullopt;
    case 'I':
      if (size == 1) return ScalarType::kInt8;
      if (size == 2) return ScalarType::kInt16;
      if (size == 4) return ScalarType::kInt32;
      if (size == 8) return ScalarType::kInt64;
      return std::nullopt;
    case 'U':
      if (size == 1) return ScalarType::kUInt8;
      if (size == 2) return ScalarType::kUInt16;
      if (size == 4) return ScalarType::kUInt32;
      if (size == 8) return ScalarType::kUInt64;
      return std::nullopt;
    default: return std::nullopt;
  }
}

// The header's entries as written, before they are checked against each other.
struct PcdEntries {
  std::vector<std::string_view> names;   // FIELDS (or COLUMNS)
  std::vector<std::string_view> sizes;   // SIZE
  std::vector<std::string_view> types;   // TYPE
  std::vector<std::string_view> counts;  // COUNT; empty when absent
  std::optional<std::uint64_t> width;
  std::optional<std::uint64_t> height;
  std::optional<std::uint64_t> points;
};

// Whether `key` names a PCD header entry.
bool IsPcdHeaderKey(std::string_view key) {
  return key == "VERSION" || key == "FIELDS" || key == "COLUMNS" || key == "SIZE" ||
         key == "TYPE" || key == "COUNT" || key == "WIDTH" || key == "HEIGHT" ||
         key == "VIEWPOINT" || key == "POINTS" || key == "DATA";
}

// The one non-negative integer of the header entry `tokens` (WIDTH, HEIGHT or POINTS) found
// `at` a header line.
std::uint64_t CountValue(const std::vector<std::string_view>& tokens, const std::string& at,
                         const std::string& path) {
  const auto value =
      tokens.size() == 2 ? ParseCountToken(tokens[1]) : std::optional<std::uint64_t>();
  if (!value) {
    ThrowCloudError(path, "has the header entry " + std::string(tokens[0]) + " '" +
                              Excerpt(Join(tokens, 1)) + "'" + at +
                              ", which is not one non-negative integer");
  }
  return *value;
}

// The encoding of the body that the DATA entry `tokens` found `at` a header line names.
PcdData ParseDataKind(const std::vector<std::string_view>& tokens, const std::string& at,
                      const std::string& path) {
  const std::string kind = tokens.size() == 2 ? std::string(tokens[1]) : Join(tokens, 1);
  if (kind == "ascii") return PcdData::kAscii;
  if (kind == "binary") return PcdData::kBinary;
  if (kind == "binary_compressed") return PcdData::kBinaryCompressed;
  ThrowCloudError(path, "has 'DATA " + Excerpt(kind) + "'" + at +
                            "; supported are ascii, binary and binary_compressed");
}

// Reads the header's lines up to the DATA line: the entries, and the body's encoding and start
// into `header`. Throws for an unknown or a repeated entry and for a missing DATA line.
PcdEntries ReadHeaderEntries(std::string_view bytes, const std::string& path, PcdHeader& header) {
  const auto fail = [&](const std::string& problem) { ThrowCloudError(path, problem); };
  LineCursor cursor(bytes);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::set<std::string_view> seen;
  PcdEntries e;
  std::optional<PcdData> data;
  while (cursor.Next(line)) {
    SplitWhitespace(line, tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    const std::string at = " (header line " + std::to_string(cursor.line_number()) + ")";
    if (!IsPcdHeaderKey(key)) {
      fail("is not a valid PCD file: header line " + std::to_string(cursor.line_number()) +
           " starts with '" + Excerpt(key) + "', which is not a PCD header entry");
    }
    if (!seen.insert(key == "COLUMNS" ? std::string_view("FIELDS") : key).second) {
      fail("repeats the header entry " + std::string(key) + at);
    }
    if (key == "FIELDS" || key == "COLUMNS") {
      e.names.assign(tokens.begin() + 1, tokens.end());
      if (e.names.empty()) fail("has a header entry " + std::string(key) + " without fields" + at);
    } else if (key == "SIZE") {
      e.sizes.assign(tokens.begin() + 1, tokens.end());
    } else if (key == "TYPE") {
      e.types.assign(tokens.begin() + 1, tokens.end());
    } else if (key == "COUNT") {
      e.counts.assign(tokens.begin() + 1, tokens.end());
    } else if (key == "WIDTH") {
      e.width = CountValue(tokens, at, path);
    } else if (key == "HEIGHT") {
      e.height = CountValue(tokens, at, path);
    } else if (key == "POINTS") {
      e.points = CountValue(tokens, at, path);
    } else if (key == "DATA") {
      data = ParseDataKind(tokens, at, path);
      header.body_offset = cursor.position();
      header.body_first_line = cursor.line_number() + 1;
      break;
    }
    // VERSION and VIEWPOINT do not affect the points.
  }
  if (!data) {
    fail("has no DATA line ending its header (not a PCD file, or a truncated header)");
  }
  header.data = *data;
  return e;
}

// Throws unless there are FIELDS and SIZE, TYPE and COUNT (if given) have a value for each.
void CheckFieldLists(const PcdEntries& e, const std::string& path) {
  if (e.names.empty()) ThrowCloudError(path, "has no FIELDS entry in its header");
  const auto check_list = [&](const std::vector<std::string_view>& list, const char* key) {
    if (list.size() != e.names.size()) {
      ThrowCloudError(path, "has " + std::to_string(list.size()) + " values in its header entry " +
                                key + " for the " + std::to_string(e.names.size()) + " FIELDS " +
                                Excerpt(Join(e.names, 0)));
    }
  };
  check_list(e.sizes, "SIZE");
  check_list(e.types, "TYPE");
  if (!e.counts.empty()) check_list(e.counts, "COUNT");
}

// Field i of the checked lists with its type, size [bytes] and count; its offsets left 0.
PcdField ParseField(const PcdEntries& e, std::size_t i, const std::string& path) {
  const auto fail = [&](const std::string& problem) { ThrowCloudError(path, problem); };
  PcdField field;
  field.name = std::string(e.names[i]);
  const auto size = ParseCountToken(e.sizes[i]);
  const auto count =
      e.counts.empty() ? std::optional<std::uint64_t>(1) : ParseCountToken(e.counts[i]);
  field.type = e.types[i].size() == 1 ? e.types[i][0] : '?';
  const auto scalar = size ? PcdScalarType(field.type, *size) : std::nullopt;
  if (!scalar) {
    fail("declares field '" + Excerpt(field.name) + "' with TYPE " + Excerpt(e.types[i]) +
         " and SIZE " + Excerpt(e.sizes[i]) + ", which is not a PCD type (F 4/8, I or U 1/2/4/8)");
  }
  if (!count || *count == 0 || *count > 1u << 20) {
    fail("declares field '" + Excerpt(field.name) + "' with COUNT " +
         (e.counts.empty() ? std::string("1") : Excerpt(e.counts[i])) +
         ", which is not a positive integer");
  }
  field.size = static_cast<std::size_t>(*size);
  field.count = static_cast<std::size_t>(*count);
  field.scalar = *scalar;
  return field;
}

// Records field i in `xyz` when it is x, y or z; throws when that axis was seen before or the
// field has more than one value.
void NoteAxisField(const PcdField& field, std::size_t i, std::optional<std::size_t> (&xyz)[3],
                   const std::string& path) {
  for (int axis = 0; axis < 3; ++axis) {
    if (field.name != kAxisNames[axis]) continue;
    if (xyz[axis]) ThrowCloudError(path, "declares the field '" + field.name + "' twice");
    if (field.count != 1) {
      ThrowCloudError(path, "declares field '" + field.name + "' with COUNT " +
                                std::to_string(field.count) + "; x, y and z must be single values");
    }
    xyz[axis] = i;
  }
}

// The fields of the checked lists into `header`, each at its byte offset in a point record and
// its value offset on an ascii line, and which of them are x, y and z (throws when one lacks).
void LayOutFields(const PcdEntries& e, const std::string& path, PcdHeader& header) {
  std::optional<std::size_t> xyz[3];
  for (std::size_t i = 0; i < e.names.size(); ++i) {
    PcdField field = ParseField(e, i, path);
    field.byte_offset = header.point_bytes;
    field.value_offset = header.values_per_point;
    header.point_bytes += field.size * field.count;
    header.values_per_point += field.count;
    NoteAxisField(field, i, xyz, path);
    header.fields.push_back(std::move(field));
  }
  std::string missing;
  for (int axis = 0; axis < 3; ++axis) {
    if (!xyz[axis]) missing += std::string(missing.empty() ? "" : ", ") + kAxisNames[axis];
  }
  if (!missing.empty()) {
    ThrowCloudError(path, "lacks the field(s) " + missing + " (its FIELDS are " +
                              Excerpt(Join(e.names, 0)) + "), so it holds no x, y, z coordinates");
  }
  for (int axis = 0; axis < 3; ++axis) header.xyz[axis] = *xyz[axis];
}

// The number of points: WIDTH x HEIGHT (HEIGHT 1 when absent), which POINTS must equal if
// given, or else POINTS.
std::uint64_t PointCount(const PcdEntries& e, const std::string& path) {
  const auto fail = [&](const std::string& problem) { ThrowCloudError(path, problem); };
  if (e.width) {
    const std::uint64_t h = e.height.value_or(1);
    if (h != 0 && *e.width > std::numeric_limits<std::uint64_t>::max() / h) {
      fail("declares WIDTH " + std::to_string(*e.width) + " and HEIGHT " + std::to_string(h) +
           ", too many points");
    }
    if (e.points && *e.points != *e.width * h) {
      fail("has a header whose WIDTH " + std::to_string(*e.width) + " x HEIGHT " +
           std::to_string(h) + " = " + std::to_string(*e.width * h) + " disagrees with POINTS " +
           std::to_string(*e.points));
    }
    return *e.width * h;
  }
  if (e.points) return *e.points;
  ThrowCloudError(path,
                  "has neither WIDTH nor POINTS in its header, so its point count is unknown");
}

PcdHeader ParseHeader(std::string_view bytes, const std::string& path) {
  PcdHeader header;
  const PcdEntries entries = ReadHeaderEntries(bytes, path, header);
  CheckFieldLists(entries, path);
  LayOutFields(entries, path, header);
  header.points = PointCount(entries, path);
  return header;
}

std::string PointsOfBytes(const PcdHeader& header) {
  return std::to_string(header.points) + " points of " + std::to_string(header.point_bytes) +
         " bytes";
}

void ReadBinaryRecords(const unsigned char* body, const PcdHeader& header,
                       std::vector<Eigen::Vector3d>& points) {
  const PcdField* f[3] = {&header.fields[header.xyz[0]], &header.fields[header.xyz[1]],
                          &header.fields[header.xyz[2]]};
  points.resize(header.points);
  for (std::size_t i = 0; i < header.points; ++i) {
    const unsigned char* record = body + i * header.point_bytes;
    for (int axis = 0; axis < 3; ++axis) {
      points[i][axis] = LoadScalar(record + f[axis]->byte_offset, f[axis]->scalar, false);
    }
  }
}

void ReadBinary(std::string_view body, const PcdHeader& header, const std::string& path,
                std::vector<Eigen::Vector3d>& points) {
  const std::uint64_t complete = body.size() / header.point_bytes;
  if (complete < header.points) {
    ThrowCloudError(path,
                    "is truncated or its header overstates the point count: the header "
                    "declares " +
                        PointsOfBytes(header) + " but the binary body holds " +
                        std::to_string(body.size()) + " bytes (" + std::to_string(complete) +
                        " complete points)");
  }
  if (body.size() != header.points * header.point_bytes) {
    ThrowCloudError(path, "has " + std::to_string(body.size()) +
                              " bytes of binary data, more than the " + PointsOfBytes(header) +
                              " its header declares (" +
                              std::to_string(header.points * header.point_bytes) + " bytes)");
  }
  ReadBinaryRecords(reinterpret_cast<const unsigned char*>(body.data()), header, points);
}

void ReadBinaryCompressed(std::string_view body, const PcdHeader& header, const std::string& path,
                          std::vector<Eigen::Vector3d>& points) {
  if (body.size() < 8) {
    ThrowCloudError(path, "is truncated: its binary_compressed body has " +
                              std::to_string(body.size()) +
                              " bytes, fewer than the 8 of its two size fields");
  }
  std::uint32_t compressed_size = 0;
  std::uint32_t uncompressed_size = 0;
  std::memcpy(&compressed_size, body.data(), 4);
  std::memcpy(&uncompressed_size, body.data() + 4, 4);
  if (header.points > std::numeric_limits<std::uint32_t>::max() / header.point_bytes ||
      header.points * header.point_bytes != uncompressed_size) {
    ThrowCloudError(path, "has a header that declares " + PointsOfBytes(header) +
                              " but a compressed block that unpacks to " +
                              std::to_string(uncompressed_size) + " bytes");
  }
  const std::string_view rest = body.substr(8);
  if (rest.size() < compressed_size) {
    ThrowCloudError(path, "is truncated: its compressed block declares " +
                              std::to_string(compressed_size) + " bytes but only " +
                              std::to_string(rest.size()) + " follow");
  }
  // PCL pads the file after the compressed block with zeros (the real ANYmal scan has 3901
  // such bytes); anything else there means the sizes are wrong.
  const std::string_view trailer = rest.substr(compressed_size);
  for (const char c : trailer) {
    if (c != 0) {
      ThrowCloudError(path, "has " + std::to_string(trailer.size()) +
                                " bytes after its compressed block that are not zero padding");
    }
  }
  // A lying uncompressed size must not allocate gigabytes for a short file.
  if (uncompressed_size > std::uint64_t{compressed_size} * kLzfMaxExpansion) {
    ThrowCloudError(path, "has a compressed block of " + std::to_string(compressed_size) +
                              " bytes that claims to unpack to " +
                              std::to_string(uncompressed_size) + " bytes, more than the " +
                              std::to_string(kLzfMaxExpansion) + "-fold LZF can expand");
  }
  std::vector<unsigned char> unpacked(uncompressed_size);
  const auto written = LzfDecompress(
      {reinterpret_cast<const unsigned char*>(rest.data()), compressed_size}, unpacked);
  if (!written || *written != uncompressed_size) {
    ThrowCloudError(path, "has corrupt compressed data (LZF): it does not unpack to the " +
                              std::to_string(uncompressed_size) + " bytes it declares");
  }
  // binary_compressed stores each field's values for all points contiguously, fields in order.
  points.resize(header.points);
  for (int axis = 0; axis < 3; ++axis) {
    const PcdField& f = header.fields[header.xyz[axis]];
    const unsigned char* column = unpacked.data() + f.byte_offset * header.points;
    for (std::size_t i = 0; i < header.points; ++i) {
      points[i][axis] = LoadScalar(column + i * f.size, f.scalar, false);
    }
  }
}

void ReadAscii(std::string_view bytes, const PcdHeader& header, const std::string& path,
               std::vector<Eigen::Vector3d>& points) {
  const std::string_view body = bytes.substr(header.body_offset);
  // Never trust the declared count for the allocation: each value needs at least two bytes.
  points.reserve(
      std::min<std::uint64_t>(header.points, body.size() / (2 * header.values_per_point) + 1));
  const PcdField* f[3] = {&header.fields[header.xyz[0]], &header.fields[header.xyz[1]],
                          &header.fields[header.xyz[2]]};
  LineCursor cursor(bytes, header.body_offset, header.body_first_line);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (cursor.Next(line)) {
    SplitWhitespace(line, tokens);
    if (tokens.empty()) continue;
    const std::string at = "line " + std::to_string(cursor.line_number());
    if (points.size() == header.points) {
      ThrowCloudError(path, "holds more points than the " + std::to_string(header.points) +
                                " its header declares (extra data at " + at + ")");
    }
    if (tokens.size() != header.values_per_point) {
      ThrowCloudError(path, "has " + std::to_string(tokens.size()) + " values on " + at +
                                " but its fields need " + std::to_string(header.values_per_point));
    }
    Eigen::Vector3d p;
    for (int axis = 0; axis < 3; ++axis) {
      const std::string_view token = tokens[f[axis]->value_offset];
      const auto value = ParseDoubleToken(token);
      if (!value) {
        ThrowCloudError(path, "has '" + Excerpt(token) + "' on " + at + " where field " +
                                  f[axis]->name + " needs a number");
      }
      p[axis] = RoundToDeclaredType(*value, f[axis]->scalar);
    }
    points.push_back(p);
  }
  if (points.size() < header.points) {
    ThrowCloudError(path,
                    "is truncated or its header overstates the point count: the header "
                    "declares " +
                        std::to_string(header.points) + " points but the ascii body holds " +
                        std::to_string(points.size()));
  }
}

void AppendHeader(std::string& out, std::size_t n, const char* data) {
  const std::string count = std::to_string(n);
  out +=
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\n"
      "TYPE F F F\nCOUNT 1 1 1\nWIDTH " +
      count +
      "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS " +
      count + "\nDATA " + data + "\n";
}

}  // namespace

ParsedCloud ParsePcd(std::string_view bytes, const std::string& path) {
  const PcdHeader header = ParseHeader(bytes, path);
  ParsedCloud result;
  switch (header.data) {
    case PcdData::kAscii:
      result.format = "pcd-ascii";
      ReadAscii(bytes, header, path, result.points);
      break;
    case PcdData::kBinary:
      result.format = "pcd-binary";
      ReadBinary(bytes.substr(header.body_offset), header, path, result.points);
      break;
    case PcdData::kBinaryCompressed:
      result.format = "pcd-binary_compressed";
      ReadBinaryCompressed(bytes.substr(header.body_offset), header, path, result.points);
      break;
  }
  return result;
}

std::string SerializePcd(const PointCloud& cloud, bool ascii) {
  std::string out;
  AppendHeader(out, cloud.size(), ascii ? "ascii" : "binary");
  AppendCoordinates(out, cloud, ascii ? ' ' : '\0');
  return out;
}

}  // namespace foothold::internal
