#pragma once
/// @file
/// Name tables of enums: each enum that is written out or read back by name keeps one table of
/// {value, name} pairs, and its Name and Parse functions read that table, so that every name is
/// written once. The names are plain ASCII words (e.g. "rect", "next_swing", "rect+check").

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace foothold {

/// The names of an enum's values: one {value, name} pair per value, in the order the names are
/// listed in messages (JoinEnumNames).
template <class E, std::size_t N>
using EnumNameTable = std::array<std::pair<E, std::string_view>, N>;

/// The name of `value` in `table`; std::nullopt when the table has no entry for it.
template <class E, std::size_t N>
constexpr std::optional<std::string_view> EnumName(const EnumNameTable<E, N>& table, E value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return std::nullopt;
}

/// The value named `text` in `table` (exact, case-sensitive match); std::nullopt for any other
/// text.
template <class E, std::size_t N>
constexpr std::optional<E> ParseEnum(const EnumNameTable<E, N>& table, std::string_view text) {
  for (const auto& [value, name] : table) {
    if (name == text) return value;
  }
  return std::nullopt;
}

/// True when `a` and `b` are the same ASCII text up to the case of letters.
constexpr bool EqualIgnoringAsciiCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  const auto lower = [](char c) {
    return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
  };
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (lower(a[k]) != lower(b[k])) return false;
  }
  return true;
}

/// The value named `text` in `table`, ignoring the case of ASCII letters ("rb" names "RB");
/// std::nullopt for any other text.
template <class E, std::size_t N>
constexpr std::optional<E> ParseEnumIgnoringCase(const EnumNameTable<E, N>& table,
                                                 std::string_view text) {
  for (const auto& [value, name] : table) {
    if (EqualIgnoringAsciiCase(name, text)) return value;
  }
  return std::nullopt;
}

/// The names of `table` in its order, for a message: joined by `separator` except the last two,
/// which are joined by `last_separator`. With the defaults {a, b, c} gives "a, b or c" and {a, b}
/// gives "a or b"; with last_separator ", " it gives "a, b, c" (for "one of a, b, c").
template <class E, std::size_t N>
std::string JoinEnumNames(const EnumNameTable<E, N>& table,
                          std::string_view last_separator = " or ",
                          std::string_view separator = ", ") {
  std::string out;
  for (std::size_t k = 0; k < N; ++k) {
    if (k > 0) out += k + 1 == N ? last_separator : separator;
    out += table[k].second;
  }
  return out;
}

}  // namespace foothold
