#pragma once
/// @file
/// Parsing of command-line option values ("1.5,1.43") with errors that name the option. Every
/// function throws UsageError (a bad option value: exit status 2 of the `foothold` program) whose
/// message names the option and quotes the value.

#include <string>
#include <string_view>
#include <vector>

namespace foothold {

/// Parses exactly `count` comma-separated finite numbers from `text`; UsageError naming
/// `option` (e.g. "--center") and the text otherwise.
std::vector<double> ParseNumberList(std::string_view text, std::size_t count,
                                    std::string_view option);

/// Parses one finite number (surrounding spaces allowed; "nan", "inf" and values beyond the
/// double range are rejected); UsageError naming `option` otherwise.
double ParseNumber(std::string_view text, std::string_view option);

/// Parses one whole number in [min, max] (written as an integer or as a number such as "1e3");
/// UsageError naming `option`, the value and the range otherwise.
long long ParseWholeNumber(std::string_view text, std::string_view option, long long min,
                           long long max);

/// The comma-separated items of `text`, in order, empty items kept ("a,,b" gives three).
std::vector<std::string> SplitCommaList(std::string_view text);

}  // namespace foothold
