#pragma once
/// @file
/// Parsing of numeric command-line values ("1.5,1.43") with errors that name the option.

#include <string>
#include <string_view>
#include <vector>

namespace foothold {

/// Parses exactly `count` comma-separated finite numbers from `text`; InputError naming
/// `option` (e.g. "--center") and the text otherwise.
std::vector<double> ParseNumberList(std::string_view text, std::size_t count,
                                    std::string_view option);

/// Parses one finite number; InputError naming `option` otherwise.
double ParseNumber(std::string_view text, std::string_view option);

}  // namespace foothold
