#pragma once
/// @file
/// The one JSON parser of foothold's readers (label files, weights files, robot model files, the
/// walk's shard files and the label server's request bodies), with the limits that keep hostile
/// input an InputError instead of a crash, and the helpers that keep error messages short when
/// they quote input.
/// The limits are documented in docs/LEARNING.md and docs/LABEL.md.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace foothold {

/// Deepest nesting of arrays and objects ParseJson accepts (a top-level array is level 1).
/// foothold's formats need at most 3 levels (a label line's "features": object, array, array);
/// 64 leaves room for the free-form "training" report of a weights file. nlohmann's parser is
/// iterative, but dumping a value, and any traversal of it, recurse once per level: 100,000
/// levels overflow the stack.
inline constexpr int kMaxJsonDepth = 64;

/// Most characters of an input that an error message quotes; longer text is cut and ends in
/// "...". One terminal line, so that a 5-million-element value gives a one-line message.
inline constexpr std::size_t kMaxQuotedChars = 80;

/// `text` as an error message quotes it: control characters (newlines included) become spaces,
/// and text longer than `max_chars` is cut (at a UTF-8 character boundary) and ends in "...".
std::string QuoteForMessage(std::string_view text, std::size_t max_chars = kMaxQuotedChars);

/// The compact JSON text of `value` as an error message quotes it: at most `max_chars`
/// characters, then "..." (QuoteForMessage). Only the quoted prefix is produced, so a deep or
/// huge value costs O(max_chars) time and stack; invalid UTF-8 in strings is replaced.
std::string JsonForMessage(const nlohmann::json& value, std::size_t max_chars = kMaxQuotedChars);

/// Throws InputError "WHAT: N bytes, more than the limit of MAX bytes" when `text` is longer
/// than `max_bytes`; the size check of ParseJson, for readers of other text formats.
void RequireTextSize(std::string_view text, std::string_view what, std::size_t max_bytes);

/// Parses `text` as one JSON value. `what` names the input in messages, e.g.
/// "label file 'a.jsonl' line 3" or "weights file 'w.json'".
/// @throws InputError "WHAT: ..." when `text` is longer than `max_bytes` (RequireTextSize),
///   when arrays and objects nest deeper than kMaxJsonDepth (naming the limit), or when it is not
///   valid JSON (nlohmann's message, cut by QuoteForMessage).
nlohmann::json ParseJson(std::string_view text, std::string_view what, std::size_t max_bytes);

/// ParseJson keeping every object's keys in the order of the text (nlohmann::ordered_json), for
/// a reader that writes what it read back unchanged (the walk's shard files).
nlohmann::ordered_json ParseOrderedJson(std::string_view text, std::string_view what,
                                        std::size_t max_bytes);

/// A bound on the elements of one top-level array of an object, known from the keys before it:
/// `limit_of` is called when the array under `key` begins, with the top-level values read so far
/// (each a copy; scalars and small objects), and returns the most elements it may hold, or
/// nullopt for no bound (keys missing or malformed: the reader's own checks report them).
struct TopLevelArrayBound {
  std::string key;
  std::function<std::optional<std::size_t>(const nlohmann::ordered_json& head)> limit_of;
};

/// ParseOrderedJson that stops reading as soon as the array of `bound` holds one element more
/// than its bound, so that a file lying about its length costs the time of what it claims, not
/// of what it holds. @throws InputError "WHAT: \"KEY\" holds more than N elements ...".
nlohmann::ordered_json ParseOrderedJson(std::string_view text, std::string_view what,
                                        std::size_t max_bytes, const TopLevelArrayBound& bound);

}  // namespace foothold
