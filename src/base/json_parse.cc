#include "foothold/base/json_parse.h"

#include <filesystem>
#include <optional>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"

namespace foothold {
namespace {

using Json = nlohmann::json;

// Thrown from nlohmann's parser callback and turned into InputError (it names no input).
struct TooDeep {};

// Characters of nlohmann's parse error kept in a message: its own text takes up to about 110
// characters before the token it quotes ("...; last read: '<token>'"), which gets the rest.
constexpr std::size_t kMaxParserMessageChars = 200;

std::string Dump(const Json& scalar) {
  return scalar.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string DumpString(const std::string& s, std::size_t max_chars) {
  // Only the part that can be shown is escaped; a cut character becomes U+FFFD.
  return Dump(Json(s.size() > max_chars ? s.substr(0, max_chars + 1) : s));
}

// Appends the compact JSON of `value` to `out` until `out` is longer than `max_chars`. Every
// level of nesting appends at least one character first, so the recursion is at most
// max_chars + 1 deep whatever the depth of `value`.
void AppendJson(const Json& value, std::size_t max_chars, std::string& out) {
  if (out.size() > max_chars) return;
  if (value.is_array()) {
    out += '[';
    bool first = true;
    for (const Json& element : value) {
      if (out.size() > max_chars) return;
      if (!first) out += ',';
      first = false;
      AppendJson(element, max_chars, out);
    }
    out += ']';
  } else if (value.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (out.size() > max_chars) return;
      if (!first) out += ',';
      first = false;
      out += DumpString(it.key(), max_chars);
      out += ':';
      AppendJson(it.value(), max_chars, out);
    }
    out += '}';
  } else if (value.is_string()) {
    out += DumpString(value.get_ref<const std::string&>(), max_chars);
  } else {
    out += Dump(value);
  }
}

bool IsUtf8Continuation(char c) {
  return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

}  // namespace

std::string QuoteForMessage(std::string_view text, std::size_t max_chars) {
  bool cut = false;
  if (text.size() > max_chars) {
    std::size_t end = max_chars;
    while (end > 0 && IsUtf8Continuation(text[end])) --end;  // keep whole characters
    text = text.substr(0, end);
    cut = true;
  }
  std::string out(text);
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) c = ' ';
  }
  if (cut) out += "...";
  return out;
}

std::string JsonForMessage(const Json& value, std::size_t max_chars) {
  std::string out;
  AppendJson(value, max_chars, out);
  return QuoteForMessage(out, max_chars);
}

void RequireTextSize(std::string_view text, std::string_view what, std::size_t max_bytes) {
  if (text.size() > max_bytes) {
    throw InputError(std::string(what) + ": " + std::to_string(text.size()) +
                     " bytes, more than the limit of " + std::to_string(max_bytes) + " bytes");
  }
}

namespace {

// Thrown from the parser callback when the bounded array holds too many elements.
struct TooManyElements {
  std::size_t limit;
};

// ParseJson for either JSON type (sorted or insertion-ordered objects); with `bound`, the
// top-level array `bound->key` may hold at most the number `bound->limit_of` gives.
template <class J>
J ParseJsonAs(std::string_view text, std::string_view what, std::size_t max_bytes,
              const TopLevelArrayBound* bound = nullptr) {
  RequireTextSize(text, what, max_bytes);
  // State of the bound: the top-level values seen so far, the key being read, the elements
  // counted in the bounded array.
  nlohmann::ordered_json head = nlohmann::ordered_json::object();
  std::string key;
  bool in_bounded = false;
  std::optional<std::size_t> limit;
  std::size_t elements = 0;
  // nlohmann passes the number of enclosing arrays and objects; the outermost one gets 0.
  const typename J::parser_callback_t callback = [&](int depth, typename J::parse_event_t event,
                                                     J& parsed) {
    using E = typename J::parse_event_t;
    if ((event == E::array_start || event == E::object_start) && depth >= kMaxJsonDepth) {
      throw TooDeep{};
    }
    if (bound == nullptr) return true;
    if (depth == 1 && event == E::key) key = parsed.template get<std::string>();
    if (depth == 1 && event == E::array_start && key == bound->key) {
      in_bounded = true;
      limit = bound->limit_of(head);
    } else if (depth == 1 &&
               (event == E::value || event == E::object_end || event == E::array_end)) {
      in_bounded = false;
      if (key != bound->key && head.size() < 64) {
        head[key] = nlohmann::ordered_json::parse(parsed.dump());
      }
    } else if (in_bounded && depth == 2 &&
               (event == E::value || event == E::object_end || event == E::array_end)) {
      if (limit && ++elements > *limit) throw TooManyElements{*limit};
    }
    return true;
  };
  try {
    return J::parse(text.begin(), text.end(), callback);
  } catch (const TooManyElements& e) {
    throw InputError(std::string(what) + ": \"" + bound->key + "\" holds more than the " +
                     std::to_string(e.limit) + " elements its other keys allow (reading stopped)");
  } catch (const TooDeep&) {
    throw InputError(std::string(what) + ": arrays and objects nest deeper than " +
                     std::to_string(kMaxJsonDepth) +
                     " levels, the limit of foothold's JSON readers");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string(what) + ": not valid JSON (" +
                     QuoteForMessage(e.what(), kMaxParserMessageChars) + ")");
  }
}

}  // namespace

Json ParseJson(std::string_view text, std::string_view what, std::size_t max_bytes) {
  return ParseJsonAs<Json>(text, what, max_bytes);
}

nlohmann::ordered_json ParseOrderedJson(std::string_view text, std::string_view what,
                                        std::size_t max_bytes) {
  return ParseJsonAs<nlohmann::ordered_json>(text, what, max_bytes);
}

nlohmann::ordered_json ParseOrderedJson(std::string_view text, std::string_view what,
                                        std::size_t max_bytes, const TopLevelArrayBound& bound) {
  return ParseJsonAs<nlohmann::ordered_json>(text, what, max_bytes, &bound);
}

}  // namespace foothold
