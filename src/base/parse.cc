#include "foothold/base/parse.h"

#include <charconv>
#include <cmath>

#include "foothold/base/error.h"

namespace foothold {

double ParseNumber(std::string_view text, std::string_view option) {
  const auto b = text.find_first_not_of(" \t");
  if (b == std::string_view::npos) {
    throw UsageError(std::string(option) + ": expected a number, got an empty value");
  }
  const auto e = text.find_last_not_of(" \t");
  const std::string_view s = text.substr(b, e - b + 1);
  double value = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  // from_chars reports a value beyond the double range as result_out_of_range.
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) {
    throw UsageError(std::string(option) + ": '" + std::string(text) + "' is not a finite number");
  }
  return value;
}

std::vector<std::string> SplitCommaList(std::string_view text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    parts.emplace_back(text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return parts;
    start = comma + 1;
  }
}

std::vector<double> ParseNumberList(std::string_view text, std::size_t count,
                                    std::string_view option) {
  std::vector<double> values;
  for (const std::string& part : SplitCommaList(text)) values.push_back(ParseNumber(part, option));
  if (values.size() != count) {
    throw UsageError(std::string(option) + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got '" + std::string(text) + "'");
  }
  return values;
}

long long ParseWholeNumber(std::string_view text, std::string_view option, long long min,
                           long long max) {
  const double v = ParseNumber(text, option);
  if (!(v >= static_cast<double>(min) && v <= static_cast<double>(max)) || v != std::floor(v)) {
    throw UsageError(std::string(option) + ": '" + std::string(text) +
                     "' is not a whole number from " + std::to_string(min) + " to " +
                     std::to_string(max));
  }
  return static_cast<long long>(v);
}

}  // namespace foothold
