#include "foothold/base/option_check.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {

void ThrowBadOption(std::string_view owner, std::string_view name, double value,
                    std::string_view expected) {
  std::ostringstream out;
  out << owner << ' ' << name << " = " << value << " must be " << expected;
  throw UsageError(out.str());
}

void RequirePositive(double value, std::string_view owner, std::string_view name) {
  if (!std::isfinite(value) || value <= 0.0)
    ThrowBadOption(owner, name, value, "a positive number");
}

void RequireNonNegative(double value, std::string_view owner, std::string_view name) {
  if (!std::isfinite(value) || value < 0.0) ThrowBadOption(owner, name, value, "a number >= 0");
}

void RequireWithin(double value, std::string_view owner, std::string_view name, double min,
                   double max, std::string_view unit) {
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream expected;
    expected << "a number of " << unit << " in [" << min << ", " << max << "]";
    ThrowBadOption(owner, name, value, expected.str());
  }
}

}  // namespace foothold
