#pragma once
/// @file
/// Number formatting without a fixed-size buffer: every finite double, 1e308 included, prints
/// with all its digits, and NaN and infinities print as "nan", "inf" and "-inf".

#include <string>
#include <string_view>

namespace foothold {

/// printf-style formatting into a string exactly as long as the output, e.g.
/// FormatPrintf("%.4f m", 1e300) has all 301 digits before the point (a fixed char buffer would
/// cut it off).
[[gnu::format(printf, 1, 2)]] std::string FormatPrintf(const char* format, ...);

/// `value` in fixed notation with `digits` decimals (printf "%.*f"), e.g. FormatFixed(1.5, 2) is
/// "1.50"; FormatFixed(1e300, 0) has all 301 digits. `digits` is clamped to [0, 30].
std::string FormatFixed(double value, int digits);

/// `value` with `digits` significant digits as a C++ stream prints it (std::ostream with
/// precision(digits), like printf "%.*g"): FormatSignificant(0.5007, 10) is "0.5007",
/// FormatSignificant(1e-12, 10) is "1e-12". `digits` is clamped to [1, 30].
std::string FormatSignificant(double value, int digits);

/// 100 * `fraction` with `digits` decimals (FormatFixed) followed by `unit`: FormatPercent(0.1234,
/// 1) is "12.3 %"; a table whose header says "%" passes unit "" or "%" for its cells.
std::string FormatPercent(double fraction, int digits, std::string_view unit = " %");

}  // namespace foothold
