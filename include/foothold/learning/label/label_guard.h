#pragma once
/// @file
/// The checks `foothold label`'s server makes on the head of every request (its request line and
/// headers) before it reads a body or routes it (docs/LABEL.md, "Security"). Without sockets, so
/// tests and the fuzzer call them directly:
///  - the framing: at most one Content-Length, a plain decimal number, not with a
///    Transfer-Encoding, which must be "chunked"; a POST has one of them (400, 411);
///  - cross-site requests: the Host names this server, an Origin is the page's own, every API
///    request carries the session's token and every POST is JSON (400, 403, 415).
/// Refusals are LabelApiResponse values with one sentence naming the header and its value.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "foothold/learning/label/label_api.h"

namespace foothold {

/// The header that carries the session's token; the page sends it with every API request.
inline constexpr std::string_view kLabelTokenHeader = "X-Foothold-Token";

/// What a request's head is checked against: the server's address and the session's token.
struct LabelGuardOptions {
  /// Host names and addresses the server answers to, without the port ("127.0.0.1", "localhost",
  /// the --host address); an IPv6 address without brackets.
  std::vector<std::string> hosts;
  int port{0};        ///< The port the server listens on.
  std::string token;  ///< The session's token (LabelServer makes a random one).
};

/// One request's head as received: header names in any case, values without the surrounding
/// blanks, in the order they came.
struct LabelRequestHead {
  std::string_view method;
  std::string_view path;
  std::vector<std::pair<std::string_view, std::string_view>> headers;
  /// The address the connection reached (the server's side), also accepted as a Host; may be
  /// empty.
  std::string_view local_address;
};

/// The value of a Content-Length header: one or more ASCII digits and nothing else (RFC 9110,
/// 8.6: `1*DIGIT`); values beyond 2^64 - 1 saturate there. Nothing for anything else ("0x20",
/// "-5", "+5", "5 5", "", "1e3").
std::optional<std::uint64_t> ParseContentLength(std::string_view value);

/// Whether the Host header value `host` ("name:port", "[v6]:port", or "name" alone when the port
/// is 80) names this server: a name of options.hosts or `local_address` (case-insensitive) and
/// options.port.
bool HostNamesServer(std::string_view host, const LabelGuardOptions& options,
                     std::string_view local_address = {});

/// The refusal of a request's head, or nothing when it may be served. In this order:
///  - 405 for a method other than GET, HEAD and POST;
///  - 400 for Content-Length given more than once or not a decimal number, Content-Length with
///    Transfer-Encoding, a Transfer-Encoding other than "chunked" or given more than once; 411 for
///    a POST with neither;
///  - 400 for no Host or more than one; 403 for a Host that does not name the server
///    (HostNamesServer), an Origin other than "http://" + that Host (or more than one);
///  - for a path under /api/ and for every POST: 403 without exactly one kLabelTokenHeader equal
///    to options.token;
///  - 415 for a POST whose Content-Type is not application/json (parameters such as
///    "; charset=utf-8" are allowed).
std::optional<LabelApiResponse> CheckLabelRequestHead(const LabelRequestHead& head,
                                                      const LabelGuardOptions& options);

/// A new random token: 32 hexadecimal digits (128 bits from std::random_device).
std::string MakeLabelToken();

}  // namespace foothold
