#include "foothold/base/format.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <sstream>

namespace foothold {

std::string FormatPrintf(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::va_list measure;
  va_copy(measure, args);
  const int length = std::vsnprintf(nullptr, 0, format, measure);
  va_end(measure);
  std::string out(static_cast<std::size_t>(std::max(length, 0)) + 1, '\0');
  std::vsnprintf(out.data(), out.size(), format, args);
  va_end(args);
  out.resize(static_cast<std::size_t>(std::max(length, 0)));
  return out;
}

std::string FormatFixed(double value, int digits) {
  // More decimals than any caller prints; a double has 17 significant digits.
  constexpr int kMaxDigits = 30;
  return FormatPrintf("%.*f", std::clamp(digits, 0, kMaxDigits), value);
}

std::string FormatSignificant(double value, int digits) {
  constexpr int kMaxDigits = 30;
  std::ostringstream os;
  os.precision(std::clamp(digits, 1, kMaxDigits));
  os << value;
  return os.str();
}

std::string FormatPercent(double fraction, int digits, std::string_view unit) {
  std::string text = FormatFixed(100.0 * fraction, digits);
  text += unit;
  return text;
}

}  // namespace foothold
