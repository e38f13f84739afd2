#include "foothold/learning/label/label_guard.h"

#include <array>
#include <cstdio>
#include <limits>
#include <random>

#include "foothold/base/json_parse.h"

namespace foothold {
namespace {

char LowerAscii(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (LowerAscii(a[k]) != LowerAscii(b[k])) return false;
  }
  return true;
}

bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}

// A header's value as an error message quotes it: in double quotes, one line, 80 characters.
std::string Quoted(std::string_view value) {
  std::string out(1, '"');  // appended, not "\"" + ...: GCC 12 warns of a false -Wrestrict there
  out += QuoteForMessage(value);
  out += '"';
  return out;
}

// The values of header `name` in `head`, in the order received.
std::vector<std::string_view> ValuesOf(const LabelRequestHead& head, std::string_view name) {
  std::vector<std::string_view> values;
  for (const auto& [key, value] : head.headers) {
    if (EqualsIgnoringCase(key, name)) values.push_back(value);
  }
  return values;
}

std::string TimesGiven(std::string_view name, std::size_t count) {
  return std::string(name) + " is given " + std::to_string(count) + " times; a request takes one";
}

// "name:port" of the server as the messages show it: the first host of the options.
std::string ServerAddress(const LabelGuardOptions& options) {
  std::string name = options.hosts.empty() ? std::string("127.0.0.1") : options.hosts.front();
  if (name.find(':') != std::string::npos) name = "[" + name + "]";
  return name + ":" + std::to_string(options.port);
}

// Whether the media type of `content_type` (before any ';') is application/json.
bool IsJsonContentType(std::string_view content_type) {
  const std::size_t semicolon = content_type.find(';');
  std::string_view type = content_type.substr(0, semicolon);
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) type.remove_suffix(1);
  return EqualsIgnoringCase(type, "application/json");
}

// Equal texts, compared in a time that does not depend on where they first differ.
bool SameToken(std::string_view given, std::string_view token) {
  if (given.size() != token.size()) return false;
  unsigned char diff = 0;
  for (std::size_t k = 0; k < token.size(); ++k) {
    diff |= static_cast<unsigned char>(given[k] ^ token[k]);
  }
  return diff == 0;
}

std::optional<LabelApiResponse> CheckFraming(const LabelRequestHead& head) {
  const std::vector<std::string_view> lengths = ValuesOf(head, "Content-Length");
  const std::vector<std::string_view> encodings = ValuesOf(head, "Transfer-Encoding");
  if (lengths.size() > 1) return LabelApiError(TimesGiven("Content-Length", lengths.size()), 400);
  if (lengths.size() == 1 && !ParseContentLength(lengths.front())) {
    return LabelApiError(
        "Content-Length must be a decimal number of bytes, got " + Quoted(lengths.front()), 400);
  }
  if (encodings.size() > 1) {
    return LabelApiError(TimesGiven("Transfer-Encoding", encodings.size()), 400);
  }
  if (!lengths.empty() && !encodings.empty()) {
    return LabelApiError(
        "a request takes Content-Length or Transfer-Encoding, not both (got Content-Length " +
            Quoted(lengths.front()) + " and Transfer-Encoding " + Quoted(encodings.front()) + ")",
        400);
  }
  if (encodings.size() == 1 && !EqualsIgnoringCase(encodings.front(), "chunked")) {
    return LabelApiError("Transfer-Encoding must be \"chunked\", got " + Quoted(encodings.front()),
                         400);
  }
  if (head.method == "POST" && lengths.empty() && encodings.empty()) {
    return LabelApiError("POST " + QuoteForMessage(head.path) +
                             " needs a Content-Length (or Transfer-Encoding: chunked)",
                         411);
  }
  return std::nullopt;
}

std::optional<LabelApiResponse> CheckOrigin(const LabelRequestHead& head,
                                            const LabelGuardOptions& options) {
  const std::vector<std::string_view> hosts = ValuesOf(head, "Host");
  if (hosts.empty()) return LabelApiError("the request has no Host header", 400);
  if (hosts.size() > 1) return LabelApiError(TimesGiven("Host", hosts.size()), 400);
  const std::string_view host = hosts.front();
  if (!HostNamesServer(host, options, head.local_address)) {
    return LabelApiError("Host " + Quoted(host) + " is not this server (" + ServerAddress(options) +
                             " or localhost:" + std::to_string(options.port) + ")",
                         403);
  }
  const std::vector<std::string_view> origins = ValuesOf(head, "Origin");
  if (origins.size() > 1) return LabelApiError(TimesGiven("Origin", origins.size()), 403);
  if (origins.size() == 1) {
    const std::string own = "http://" + std::string(host);
    if (!EqualsIgnoringCase(origins.front(), own)) {
      return LabelApiError("Origin " + Quoted(origins.front()) + " is not the page's own origin " +
                               QuoteForMessage(own) +
                               ": the label server answers its own page only",
                           403);
    }
  }
  return std::nullopt;
}

std::optional<LabelApiResponse> CheckToken(const LabelRequestHead& head,
                                           const LabelGuardOptions& options) {
  const std::string name(kLabelTokenHeader);
  const std::vector<std::string_view> tokens = ValuesOf(head, name);
  if (tokens.size() > 1) return LabelApiError(TimesGiven(name, tokens.size()), 403);
  if (tokens.empty()) {
    return LabelApiError(QuoteForMessage(head.method) + " " + QuoteForMessage(head.path) +
                             " needs the header " + name +
                             ": the session's token, which the page served at / carries",
                         403);
  }
  if (options.token.empty() || !SameToken(tokens.front(), options.token)) {
    return LabelApiError(name + " " + Quoted(tokens.front()) +
                             " is not this session's token (reload the page served at /)",
                         403);
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::uint64_t> ParseContentLength(std::string_view value) {
  if (value.empty()) return std::nullopt;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t n = 0;
  for (const char c : value) {
    if (!IsDigit(c)) return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    n = n > (kMax - digit) / 10 ? kMax : n * 10 + digit;
  }
  return n;
}

bool HostNamesServer(std::string_view host, const LabelGuardOptions& options,
                     std::string_view local_address) {
  // Split "name:port", "[v6]:port", "name" or "[v6]".
  std::string_view name = host;
  std::string_view port;
  if (!host.empty() && host.front() == '[') {
    const std::size_t close = host.find(']');
    if (close == std::string_view::npos) return false;
    name = host.substr(1, close - 1);
    const std::string_view rest = host.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return false;
      port = rest.substr(1);
      if (port.empty()) return false;
    }
  } else {
    const std::size_t colon = host.find(':');
    if (colon != std::string_view::npos) {
      name = host.substr(0, colon);
      port = host.substr(colon + 1);
      if (port.empty()) return false;
    }
  }
  if (name.empty()) return false;
  if (port.empty()) {
    if (options.port != 80) return false;  // a browser leaves out only the default port
  } else {
    const std::optional<std::uint64_t> number = ParseContentLength(port);  // 1*DIGIT as well
    if (!number || *number != static_cast<std::uint64_t>(options.port)) return false;
  }
  for (const std::string& known : options.hosts) {
    if (EqualsIgnoringCase(name, known)) return true;
  }
  return !local_address.empty() && EqualsIgnoringCase(name, local_address);
}

std::optional<LabelApiResponse> CheckLabelRequestHead(const LabelRequestHead& head,
                                                      const LabelGuardOptions& options) {
  if (head.method != "GET" && head.method != "HEAD" && head.method != "POST") {
    return LabelApiError(
        "method " + QuoteForMessage(head.method) + " is not served (GET and POST only)", 405);
  }
  if (auto refusal = CheckFraming(head)) return refusal;
  if (auto refusal = CheckOrigin(head, options)) return refusal;
  const bool post = head.method == "POST";
  if (post || head.path.substr(0, 5) == "/api/") {
    if (auto refusal = CheckToken(head, options)) return refusal;
  }
  if (post) {
    const std::vector<std::string_view> types = ValuesOf(head, "Content-Type");
    if (types.size() > 1) return LabelApiError(TimesGiven("Content-Type", types.size()), 415);
    if (types.empty() || !IsJsonContentType(types.front())) {
      return LabelApiError("POST " + QuoteForMessage(head.path) +
                               " needs Content-Type: application/json, got " +
                               (types.empty() ? std::string("none") : Quoted(types.front())),
                           415);
    }
  }
  return std::nullopt;
}

std::string MakeLabelToken() {
  std::random_device device;
  std::string token;
  for (int k = 0; k < 4; ++k) {
    std::array<char, 9> hex{};
    std::snprintf(hex.data(), hex.size(), "%08x", static_cast<unsigned>(device()));
    token += hex.data();
  }
  return token;
}

}  // namespace foothold
