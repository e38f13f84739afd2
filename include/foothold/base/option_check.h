#pragma once
/// @file
/// The checks of an option's value, where the option struct validates it (core of the error
/// policy in error.h: a bad option value is a UsageError, thrown where the value is checked).
/// One sentence each: "<owner> <name> = <value> must be <expected>", for example
/// "selection option curvature_limit = 0 must be a positive number".

#include <string_view>

namespace foothold {

/// Throws UsageError "<owner> <name> = <value> must be <expected>" (`value` as a stream prints a
/// double: 6 significant digits, nan, inf).
[[noreturn]] void ThrowBadOption(std::string_view owner, std::string_view name, double value,
                                 std::string_view expected);

/// Throws UsageError (ThrowBadOption, expected "a positive number") unless `value` is finite
/// and > 0.
void RequirePositive(double value, std::string_view owner, std::string_view name);

/// Throws UsageError (ThrowBadOption, expected "a number >= 0") unless `value` is finite and
/// >= 0.
void RequireNonNegative(double value, std::string_view owner, std::string_view name);

/// Throws UsageError (ThrowBadOption, expected "a number of <unit> in [min, max]") unless
/// `value` is finite and within [min, max].
void RequireWithin(double value, std::string_view owner, std::string_view name, double min,
                   double max, std::string_view unit);

}  // namespace foothold
