#include "foothold/core/parse.h"

#include <charconv>
#include <cmath>

#include "foothold/core/error.h"

namespace foothold {

double ParseNumber(std::string_view text, std::string_view option) {
  std::string s(text);
  // Trim surrounding spaces.
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  if (b == std::string::npos) {
    throw InputError(std::string(option) + ": expected a number, got an empty value");
  }
  s = s.substr(b, e - b + 1);
  double value = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) {
    throw InputError(std::string(option) + ": '" + std::string(text) + "' is not a finite number");
  }
  return value;
}

std::vector<double> ParseNumberList(std::string_view text, std::size_t count,
                                    std::string_view option) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view part = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    values.push_back(ParseNumber(part, option));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count) {
    throw InputError(std::string(option) + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got '" + std::string(text) + "'");
  }
  return values;
}

}  // namespace foothold
