#include "text_format.h"

#include <vector>

namespace foothold::internal {
namespace {

bool IsAxisName(std::string_view field, char axis) {
  return field.size() == 1 && (field[0] == axis || field[0] == axis - 'a' + 'A');
}

void SplitFields(std::string_view line, std::vector<std::string_view>& fields) {
  if (line.find(',') == std::string_view::npos) {
    SplitWhitespace(line, fields);
    return;
  }
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        Trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

}  // namespace

ParsedCloud ParseText(std::string_view bytes, const std::string& path, const std::string& format) {
  ParsedCloud result;
  result.format = format;
  LineCursor cursor(bytes);
  std::string_view line;
  std::vector<std::string_view> fields;
  bool first_data_line = true;
  while (cursor.Next(line)) {
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    SplitFields(trimmed, fields);
    const std::string at = "line " + std::to_string(cursor.line_number());
    if (first_data_line) {
      first_data_line = false;
      if (fields.size() >= 3 && IsAxisName(fields[0], 'x') && IsAxisName(fields[1], 'y') &&
          IsAxisName(fields[2], 'z')) {
        continue;
      }
    }
    if (fields.size() < 3) {
      ThrowCloudError(path, "has " + std::to_string(fields.size()) + " value(s) on " + at + " ('" +
                                Excerpt(trimmed) + "') but needs at least x, y and z");
    }
    Eigen::Vector3d p;
    for (int axis = 0; axis < 3; ++axis) {
      const auto value = ParseDoubleToken(fields[axis]);
      if (!value) {
        ThrowCloudError(path, "has the non-numeric value '" + Excerpt(fields[axis]) + "' on " + at +
                                  " where " + "xyz"[axis] + " is expected");
      }
      p[axis] = *value;
    }
    result.points.push_back(p);
  }
  return result;
}

std::string SerializeText(const PointCloud& cloud, bool csv) {
  std::string out = csv ? "x,y,z\n" : "";
  AppendCoordinates(out, cloud, csv ? ',' : ' ');
  return out;
}

}  // namespace foothold::internal
