#include "ply_format.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "foothold/base/error.h"

namespace foothold::internal {
namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyProperty {
  std::string name;
  bool is_list{false};
  ScalarType type{ScalarType::kFloat32};      // of the value, or of a list's items
  ScalarType count_type{ScalarType::kUInt8};  // of a list's length
};

struct PlyElement {
  std::string name;
  std::uint64_t count{0};
  std::vector<PlyProperty> properties;
  bool has_list{false};
  std::size_t fixed_bytes{0};  // bytes of one instance when it has no list property
};

struct PlyHeader {
  PlyEncoding encoding{PlyEncoding::kAscii};
  std::vector<PlyElement> elements;
  std::size_t vertex_element{0};
  std::size_t xyz[3]{0, 0, 0};  // indices into the vertex element's properties
  std::size_t body_offset{0};
  std::size_t body_first_line{0};
};

std::optional<ScalarType> PlyScalarType(std::string_view name) {
  if (name == "char" || name == "int8") return ScalarType::kInt8;
  if (name == "uchar" || name == "uint8") return ScalarType::kUInt8;
  if (name == "short" || name == "int16") return ScalarType::kInt16;
  if (name == "ushort" || name == "uint16") return ScalarType::kUInt16;
  if (name == "int" || name == "int32") return ScalarType::kInt32;
  if (name == "uint" || name == "uint32") return ScalarType::kUInt32;
  if (name == "float" || name == "float32") return ScalarType::kFloat32;
  if (name == "double" || name == "float64") return ScalarType::kFloat64;
  return std::nullopt;
}

// Throws unless the first line of `cursor` is "ply".
void RequirePlyMagic(LineCursor& cursor, const std::string& path) {
  std::string_view line;
  if (!cursor.Next(line) || Trim(line) != "ply") {
    ThrowCloudError(
        path, "is not a valid PLY file: its first line is '" + Excerpt(line) + "', not 'ply'");
  }
}

// The scalar type a property line found `at` a header line names `name`.
ScalarType PropertyType(std::string_view name, const std::string& at, const std::string& path) {
  const auto type = PlyScalarType(name);
  if (!type)
    ThrowCloudError(path, "has the unknown PLY property type '" + Excerpt(name) + "'" + at);
  return *type;
}

// The encoding of the body that the format line `tokens` (`line`, found `at`) names.
PlyEncoding ParseFormatLine(const std::vector<std::string_view>& tokens, std::string_view line,
                            const std::string& at, const std::string& path) {
  if (tokens.size() != 3) {
    ThrowCloudError(path, "has a malformed format line '" + Excerpt(line) + "'" + at);
  }
  if (tokens[1] == "ascii") return PlyEncoding::kAscii;
  if (tokens[1] == "binary_little_endian") return PlyEncoding::kBinaryLittleEndian;
  if (tokens[1] == "binary_big_endian") return PlyEncoding::kBinaryBigEndian;
  ThrowCloudError(path, "has the unknown PLY format '" + Excerpt(tokens[1]) + "'" + at +
                            "; supported are ascii, binary_little_endian and binary_big_endian");
}

// The element that the element line `tokens` (`line`, found `at`) declares, without properties.
PlyElement ParseElementLine(const std::vector<std::string_view>& tokens, std::string_view line,
                            const std::string& at, const std::string& path) {
  const auto count = tokens.size() == 3 ? ParseCountToken(tokens[2]) : std::nullopt;
  if (!count) ThrowCloudError(path, "has a malformed element line '" + Excerpt(line) + "'" + at);
  return PlyElement{std::string(tokens[1]), *count, {}, false, 0};
}

// Adds the property of the property line `tokens` (`line`, found `at`) to `element`, with the
// bytes of a scalar one.
void AddPropertyLine(const std::vector<std::string_view>& tokens, std::string_view line,
                     const std::string& at, const std::string& path, PlyElement& element) {
  PlyProperty property;
  if (tokens.size() == 5 && tokens[1] == "list") {
    property.is_list = true;
    property.count_type = PropertyType(tokens[2], at, path);
    property.type = PropertyType(tokens[3], at, path);
    property.name = std::string(tokens[4]);
    if (property.count_type == ScalarType::kFloat32 ||
        property.count_type == ScalarType::kFloat64) {
      ThrowCloudError(
          path, "declares the list '" + Excerpt(property.name) + "' with a float length type" + at);
    }
    element.has_list = true;
  } else if (tokens.size() == 3) {
    property.type = PropertyType(tokens[1], at, path);
    property.name = std::string(tokens[2]);
    element.fixed_bytes += ScalarSize(property.type);
  } else {
    ThrowCloudError(path, "has a malformed property line '" + Excerpt(line) + "'" + at);
  }
  element.properties.push_back(std::move(property));
}

// Reads the header's lines after "ply" up to end_header: the encoding, the elements and where
// the body starts. Throws for a bad line and when end_header or the format line is missing.
PlyHeader ReadHeaderLines(LineCursor& cursor, const std::string& path) {
  const auto fail = [&](const std::string& problem) { ThrowCloudError(path, problem); };
  std::string_view line;
  PlyHeader header;
  bool have_format = false;
  bool have_end = false;
  std::vector<std::string_view> tokens;
  while (cursor.Next(line)) {
    SplitWhitespace(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    const std::string at = " (header line " + std::to_string(cursor.line_number()) + ")";
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      header.encoding = ParseFormatLine(tokens, line, at, path);
      have_format = true;
    } else if (key == "element") {
      header.elements.push_back(ParseElementLine(tokens, line, at, path));
    } else if (key == "property") {
      if (header.elements.empty()) fail("declares a property before any element" + at);
      AddPropertyLine(tokens, line, at, path, header.elements.back());
    } else if (key == "end_header") {
      header.body_offset = cursor.position();
      header.body_first_line = cursor.line_number() + 1;
      have_end = true;
      break;
    } else {
      fail("is not a valid PLY file: header line " + std::to_string(cursor.line_number()) +
           " starts with '" + Excerpt(key) + "', which is not a PLY header keyword");
    }
  }
  if (!have_end) fail("has no end_header line (not a PLY file, or a truncated header)");
  if (!have_format) fail("has no format line in its PLY header");
  return header;
}

// The index of the first element named "vertex"; throws when there is none.
std::size_t VertexElement(const PlyHeader& header, const std::string& path) {
  std::optional<std::size_t> vertex;
  for (std::size_t e = 0; e < header.elements.size() && !vertex; ++e) {
    if (header.elements[e].name == "vertex") vertex = e;
  }
  if (!vertex) ThrowCloudError(path, "has no 'vertex' element in its PLY header");
  return *vertex;
}

// The indices of the properties x, y and z of the vertex `element` into `out`; throws when one
// is missing, repeated or a list.
void LocateVertexXyz(const PlyElement& element, const std::string& path, std::size_t (&out)[3]) {
  const auto fail = [&](const std::string& problem) { ThrowCloudError(path, problem); };
  std::optional<std::size_t> xyz[3];
  std::string names;
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    const PlyProperty& property = element.properties[i];
    names += (names.empty() ? "" : " ") + property.name;
    for (int axis = 0; axis < 3; ++axis) {
      if (property.name != kAxisNames[axis]) continue;
      if (xyz[axis]) fail("declares the vertex property '" + property.name + "' twice");
      if (property.is_list) fail("declares the vertex property '" + property.name + "' as a list");
      xyz[axis] = i;
    }
  }
  std::string missing;
  for (int axis = 0; axis < 3; ++axis) {
    if (!xyz[axis]) missing += std::string(missing.empty() ? "" : ", ") + kAxisNames[axis];
  }
  if (!missing.empty()) {
    fail("lacks the vertex property(ies) " + missing + " (its vertex properties are '" +
         Excerpt(names) + "'), so it holds no x, y, z coordinates");
  }
  for (int axis = 0; axis < 3; ++axis) out[axis] = *xyz[axis];
}

PlyHeader ParseHeader(std::string_view bytes, const std::string& path) {
  LineCursor cursor(bytes);
  RequirePlyMagic(cursor, path);
  PlyHeader header = ReadHeaderLines(cursor, path);
  header.vertex_element = VertexElement(header, path);
  LocateVertexXyz(header.elements[header.vertex_element], path, header.xyz);
  return header;
}

/// Reads binary instances, checking every access against the end of the buffer.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::size_t position, bool big_endian,
               const std::string& path)
      : data_(reinterpret_cast<const unsigned char*>(bytes.data())),
        size_(bytes.size()),
        position_(position),
        big_endian_(big_endian),
        path_(path) {}

  std::size_t remaining() const { return size_ - position_; }
  std::size_t position() const { return position_; }

  /// Skips all instances of `element` (an element before the vertices).
  void Skip(const PlyElement& element) {
    if (!element.has_list) {
      if (element.fixed_bytes > 0 && element.count > remaining() / element.fixed_bytes) {
        Truncated("inside the element '" + element.name + "' that precedes the vertices");
      }
      position_ += element.count * element.fixed_bytes;
      return;
    }
    for (std::uint64_t k = 0; k < element.count; ++k) {
      for (const PlyProperty& property : element.properties) {
        SkipProperty(property, "inside the element '" + element.name + "'");
      }
    }
  }

  /// Reads one vertex instance; x, y, z go to `p` (indices in `xyz`).
  void ReadVertex(const PlyElement& element, const std::size_t xyz[3], Eigen::Vector3d& p,
                  std::uint64_t index) {
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      const PlyProperty& property = element.properties[i];
      if (property.is_list) {
        SkipProperty(property, "inside vertex " + std::to_string(index));
        continue;
      }
      const std::size_t size = ScalarSize(property.type);
      if (remaining() < size) Truncated("inside vertex " + std::to_string(index));
      for (int axis = 0; axis < 3; ++axis) {
        if (xyz[axis] == i) p[axis] = LoadScalar(data_ + position_, property.type, big_endian_);
      }
      position_ += size;
    }
  }

  /// Reads all vertices of a vertex element without list properties (fixed stride).
  void ReadFixedVertices(const PlyElement& element, const std::size_t xyz[3],
                         std::vector<Eigen::Vector3d>& points) {
    const std::uint64_t complete = remaining() / element.fixed_bytes;
    if (complete < element.count) {
      ThrowCloudError(path_,
                      "is truncated or its header overstates the vertex count: the "
                      "header declares " +
                          std::to_string(element.count) + " vertices of " +
                          std::to_string(element.fixed_bytes) +
                          " bytes but the binary body holds " + std::to_string(complete) +
                          " complete vertices");
    }
    std::size_t offsets[3];
    ScalarType types[3];
    for (int axis = 0; axis < 3; ++axis) {
      offsets[axis] = 0;
      for (std::size_t i = 0; i < xyz[axis]; ++i) {
        offsets[axis] += ScalarSize(element.properties[i].type);
      }
      types[axis] = element.properties[xyz[axis]].type;
    }
    points.resize(element.count);
    for (std::uint64_t k = 0; k < element.count; ++k) {
      const unsigned char* record = data_ + position_ + k * element.fixed_bytes;
      for (int axis = 0; axis < 3; ++axis) {
        points[k][axis] = LoadScalar(record + offsets[axis], types[axis], big_endian_);
      }
    }
    position_ += element.count * element.fixed_bytes;
  }

 private:
  [[noreturn]] void Truncated(const std::string& where) const {
    ThrowCloudError(path_, "is truncated: its binary body ends " + where);
  }

  void SkipProperty(const PlyProperty& property, const std::string& where) {
    if (!property.is_list) {
      const std::size_t size = ScalarSize(property.type);
      if (remaining() < size) Truncated(where);
      position_ += size;
      return;
    }
    const std::size_t count_size = ScalarSize(property.count_type);
    if (remaining() < count_size) Truncated(where);
    const double length = LoadScalar(data_ + position_, property.count_type, big_endian_);
    position_ += count_size;
    if (length < 0 || length != std::floor(length)) {
      ThrowCloudError(path_, "has the invalid list length " + std::to_string(length) + " " + where);
    }
    const std::size_t size = ScalarSize(property.type);
    if (static_cast<std::uint64_t>(length) > remaining() / size) Truncated(where);
    position_ += static_cast<std::size_t>(length) * size;
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t position_;
  bool big_endian_;
  const std::string& path_;
};

void ReadBinary(std::string_view bytes, const PlyHeader& header, const std::string& path,
                std::vector<Eigen::Vector3d>& points) {
  BinaryReader reader(bytes, header.body_offset, header.encoding == PlyEncoding::kBinaryBigEndian,
                      path);
  for (std::size_t e = 0; e < header.vertex_element; ++e) reader.Skip(header.elements[e]);
  const PlyElement& vertex = header.elements[header.vertex_element];
  if (!vertex.has_list) {
    reader.ReadFixedVertices(vertex, header.xyz, points);
  } else {
    points.reserve(std::min<std::uint64_t>(vertex.count, reader.remaining()));
    for (std::uint64_t k = 0; k < vertex.count; ++k) {
      Eigen::Vector3d p;
      reader.ReadVertex(vertex, header.xyz, p, k);
      points.push_back(p);
    }
  }
  if (header.vertex_element + 1 == header.elements.size() && reader.remaining() > 0) {
    ThrowCloudError(path, "has " + std::to_string(reader.remaining()) + " bytes after the " +
                              std::to_string(vertex.count) + " vertices its header declares");
  }
}

void ReadAscii(std::string_view bytes, const PlyHeader& header, const std::string& path,
               std::vector<Eigen::Vector3d>& points) {
  LineCursor cursor(bytes, header.body_offset, header.body_first_line);
  std::string_view line;
  std::vector<std::string_view> tokens;
  const auto next_line = [&]() {
    while (cursor.Next(line)) {
      SplitWhitespace(line, tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  };
  for (std::size_t e = 0; e < header.vertex_element; ++e) {
    const PlyElement& element = header.elements[e];
    for (std::uint64_t k = 0; k < element.count; ++k) {
      if (!next_line()) {
        ThrowCloudError(path, "is truncated: its ascii body ends inside the element '" +
                                  element.name + "' that precedes the vertices");
      }
    }
  }
  const PlyElement& vertex = header.elements[header.vertex_element];
  const std::size_t remaining_bytes = bytes.size() - header.body_offset;
  points.reserve(std::min<std::uint64_t>(vertex.count, remaining_bytes / 6 + 1));
  for (std::uint64_t k = 0; k < vertex.count; ++k) {
    if (!next_line()) {
      ThrowCloudError(path,
                      "is truncated or its header overstates the vertex count: the "
                      "header declares " +
                          std::to_string(vertex.count) + " vertices but the ascii body holds " +
                          std::to_string(k));
    }
    const std::string at = "line " + std::to_string(cursor.line_number());
    const auto bad_count = [&]() {
      ThrowCloudError(path, "has " + std::to_string(tokens.size()) + " values on " + at +
                                ", which do not match the vertex properties of its header");
    };
    Eigen::Vector3d p;
    std::size_t t = 0;
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
      const PlyProperty& property = vertex.properties[i];
      if (t >= tokens.size()) bad_count();
      if (property.is_list) {
        const auto length = ParseCountToken(tokens[t]);
        if (!length) {
          ThrowCloudError(path, "has '" + Excerpt(tokens[t]) + "' on " + at + " where the list '" +
                                    property.name + "' needs its length");
        }
        if (*length > tokens.size() - t - 1) bad_count();
        t += 1 + *length;
        continue;
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (header.xyz[axis] != i) continue;
        const auto value = ParseDoubleToken(tokens[t]);
        if (!value) {
          ThrowCloudError(path, "has '" + Excerpt(tokens[t]) + "' on " + at + " where property " +
                                    property.name + " needs a number");
        }
        p[axis] = RoundToDeclaredType(*value, property.type);
      }
      ++t;
    }
    if (t != tokens.size()) bad_count();
    points.push_back(p);
  }
  if (header.vertex_element + 1 == header.elements.size() && next_line()) {
    ThrowCloudError(path, "holds more vertices than the " + std::to_string(vertex.count) +
                              " its header declares (extra data at line " +
                              std::to_string(cursor.line_number()) + ")");
  }
}

}  // namespace

ParsedCloud ParsePly(std::string_view bytes, const std::string& path) {
  const PlyHeader header = ParseHeader(bytes, path);
  ParsedCloud result;
  if (header.encoding == PlyEncoding::kAscii) {
    result.format = "ply-ascii";
    ReadAscii(bytes, header, path, result.points);
  } else {
    result.format = "ply-binary";
    ReadBinary(bytes, header, path, result.points);
  }
  return result;
}

std::string SerializePly(const PointCloud& cloud, bool ascii) {
  std::string out = std::string("ply\nformat ") + (ascii ? "ascii" : "binary_little_endian") +
                    " 1.0\ncomment foothold point cloud, metres\nelement vertex " +
                    std::to_string(cloud.size()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  AppendCoordinates(out, cloud, ascii ? ' ' : '\0');
  return out;
}

}  // namespace foothold::internal
