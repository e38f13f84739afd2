#pragma once
/// @file
/// Typed reads of the keys of the walk's JSON files (trial objects, shard files), each failure an
/// InputError naming the input and the key. Internal to src/simulation.

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace foothold::internal {

using OJson = nlohmann::ordered_json;

/// Throws InputError `what: "key" problem`.
[[noreturn]] void BadKey(std::string_view what, std::string_view key, std::string_view problem);

/// `j` is an object with exactly the keys of `expected`, in its order.
void RequireKeysOf(const OJson& j, const OJson& expected, std::string_view what);

/// The value of `key`; InputError when `j` is not an object or has no `key`.
const OJson& ValueAt(const OJson& j, const char* key, std::string_view what);

/// A number, or NaN for null (nlohmann writes NaN and infinities as null).
double NumberAt(const OJson& j, const char* key, std::string_view what);

/// A whole number in [min, max].
std::uint64_t WholeAt(const OJson& j, const char* key, std::string_view what,
                      std::uint64_t max = std::numeric_limits<int>::max(), std::uint64_t min = 0);

/// WholeAt as an int (max: the largest int).
int IntAt(const OJson& j, const char* key, std::string_view what);

/// A string.
const std::string& StringAt(const OJson& j, const char* key, std::string_view what);

}  // namespace foothold::internal
