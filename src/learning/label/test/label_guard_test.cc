// CheckLabelRequestHead and its readers without sockets: the Content-Length, Host and Origin
// checks and the token of docs/LABEL.md, "Security".
#include "foothold/learning/label/label_guard.h"

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace foothold {
namespace {

constexpr std::string_view kToken = "00112233445566778899aabbccddeeff";

LabelGuardOptions Guard(int port = 8000) {
  LabelGuardOptions o;
  o.hosts = {"127.0.0.1", "localhost", "127.0.0.1", "::1"};
  o.port = port;
  o.token = std::string(kToken);
  return o;
}

// A POST of the page: every check passes.
LabelRequestHead GoodPost() {
  LabelRequestHead head;
  head.method = "POST";
  head.path = "/api/skip";
  head.headers = {{"Host", "127.0.0.1:8000"},
                  {"Origin", "http://127.0.0.1:8000"},
                  {"Content-Type", "application/json"},
                  {"Content-Length", "14"},
                  {"X-Foothold-Token", kToken}};
  return head;
}

// The error sentence of a refusal, "" when the head passes.
std::string ErrorOf(const LabelRequestHead& head, int expected_status,
                    const LabelGuardOptions& options = Guard()) {
  const auto refusal = CheckLabelRequestHead(head, options);
  if (!refusal) {
    EXPECT_EQ(expected_status, 0);
    return "";
  }
  EXPECT_EQ(refusal->status, expected_status) << refusal->body;
  return nlohmann::json::parse(refusal->body)["error"].get<std::string>();
}

LabelRequestHead With(LabelRequestHead head, std::string_view name, std::string_view value) {
  head.headers.emplace_back(name, value);
  return head;
}

LabelRequestHead Without(LabelRequestHead head, std::string_view name) {
  std::erase_if(head.headers, [&](const auto& h) { return h.first == name; });
  return head;
}

TEST(LabelGuard, ContentLengthIsPlainDecimalDigits) {
  EXPECT_EQ(ParseContentLength("0"), 0u);
  EXPECT_EQ(ParseContentLength("14"), 14u);
  EXPECT_EQ(ParseContentLength("0014"), 14u);
  EXPECT_EQ(ParseContentLength("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(ParseContentLength("99999999999999999999999"),
            std::numeric_limits<std::uint64_t>::max());  // saturates: over any limit
  for (const char* bad : {"", "0x20", "-5", "+5", "1 4", " 14", "14 ", "1e3", "14;", "١٤"}) {
    EXPECT_FALSE(ParseContentLength(bad).has_value()) << bad;
  }
}

TEST(LabelGuard, HostNamesTheServerWithItsPort) {
  const LabelGuardOptions o = Guard();
  for (const char* good : {"127.0.0.1:8000", "localhost:8000", "LOCALHOST:8000", "[::1]:8000"}) {
    EXPECT_TRUE(HostNamesServer(good, o)) << good;
  }
  EXPECT_TRUE(HostNamesServer("192.168.1.5:8000", o, "192.168.1.5"));  // the connection's address
  for (const char* bad :
       {"evil.com", "evil.com:8000", "127.0.0.1", "127.0.0.1:80", "127.0.0.1:", "127.0.0.1:8000x",
        "127.0.0.1:+8000", ":8000", "[::1]", "[::1:8000", "[::1]8000", "::1:8000",
        "127.0.0.1.evil.com:8000", "localhost:08000x", ""}) {
    EXPECT_FALSE(HostNamesServer(bad, o)) << bad;
  }
  // The port may be left out only when it is 80, as a browser does.
  EXPECT_TRUE(HostNamesServer("localhost", Guard(80)));
  EXPECT_TRUE(HostNamesServer("localhost:80", Guard(80)));
}

TEST(LabelGuard, RefusesEachProblemWithOneSentence) {
  EXPECT_EQ(ErrorOf(GoodPost(), 0), "");
  LabelRequestHead put = GoodPost();
  put.method = "PUT";
  EXPECT_EQ(ErrorOf(put, 405), "method PUT is not served (GET and POST only)");

  const LabelRequestHead no_length = Without(GoodPost(), "Content-Length");
  EXPECT_EQ(ErrorOf(With(no_length, "Content-Length", "0x20"), 400),
            "Content-Length must be a decimal number of bytes, got \"0x20\"");
  EXPECT_EQ(ErrorOf(With(GoodPost(), "content-length", "14"), 400),
            "Content-Length is given 2 times; a request takes one");
  EXPECT_EQ(ErrorOf(With(GoodPost(), "Transfer-Encoding", "chunked"), 400),
            "a request takes Content-Length or Transfer-Encoding, not both (got Content-Length "
            "\"14\" and Transfer-Encoding \"chunked\")");
  EXPECT_EQ(ErrorOf(With(no_length, "Transfer-Encoding", "gzip, chunked"), 400),
            "Transfer-Encoding must be \"chunked\", got \"gzip, chunked\"");
  EXPECT_EQ(
      ErrorOf(With(With(no_length, "Transfer-Encoding", "chunked"), "Transfer-Encoding", "chunked"),
              400),
      "Transfer-Encoding is given 2 times; a request takes one");
  EXPECT_EQ(ErrorOf(With(no_length, "Transfer-Encoding", "Chunked"), 0), "");
  EXPECT_EQ(ErrorOf(no_length, 411),
            "POST /api/skip needs a Content-Length (or Transfer-Encoding: chunked)");

  EXPECT_EQ(ErrorOf(Without(GoodPost(), "Host"), 400), "the request has no Host header");
  EXPECT_EQ(ErrorOf(With(GoodPost(), "Host", "127.0.0.1:8000"), 400),
            "Host is given 2 times; a request takes one");
  EXPECT_EQ(ErrorOf(With(Without(GoodPost(), "Host"), "Host", "evil.com"), 403),
            "Host \"evil.com\" is not this server (127.0.0.1:8000 or localhost:8000)");
  EXPECT_EQ(ErrorOf(With(Without(GoodPost(), "Origin"), "Origin", "http://evil.com"), 403),
            "Origin \"http://evil.com\" is not the page's own origin http://127.0.0.1:8000: the "
            "label server answers its own page only");
  // The origin of the page loaded as localhost does not post as 127.0.0.1, nor https.
  EXPECT_EQ(ErrorOf(With(Without(GoodPost(), "Origin"), "Origin", "http://localhost:8000"), 403),
            "Origin \"http://localhost:8000\" is not the page's own origin "
            "http://127.0.0.1:8000: the label server answers its own page only");
  EXPECT_EQ(ErrorOf(With(Without(GoodPost(), "Origin"), "Origin", "https://127.0.0.1:8000"), 403),
            "Origin \"https://127.0.0.1:8000\" is not the page's own origin "
            "http://127.0.0.1:8000: the label server answers its own page only");
  EXPECT_EQ(ErrorOf(With(GoodPost(), "Origin", "http://127.0.0.1:8000"), 403),
            "Origin is given 2 times; a request takes one");
  EXPECT_EQ(ErrorOf(Without(GoodPost(), "Origin"), 0), "");  // no Origin: not a browser's POST

  EXPECT_EQ(ErrorOf(Without(GoodPost(), "X-Foothold-Token"), 403),
            "POST /api/skip needs the header X-Foothold-Token: the session's token, which the "
            "page served at / carries");
  EXPECT_EQ(ErrorOf(With(Without(GoodPost(), "X-Foothold-Token"), "x-foothold-token",
                         "00112233445566778899aabbccddeefe"),
                    403),
            "X-Foothold-Token \"00112233445566778899aabbccddeefe\" is not this session's token "
            "(reload the page served at /)");
  EXPECT_EQ(ErrorOf(With(GoodPost(), "X-Foothold-Token", kToken), 403),
            "X-Foothold-Token is given 2 times; a request takes one");
  LabelGuardOptions no_token = Guard();
  no_token.token.clear();
  EXPECT_EQ(
      ErrorOf(With(Without(GoodPost(), "X-Foothold-Token"), "X-Foothold-Token", ""), 403, no_token),
      "X-Foothold-Token \"\" is not this session's token (reload the page served at /)");

  const LabelRequestHead untyped = Without(GoodPost(), "Content-Type");
  EXPECT_EQ(ErrorOf(With(untyped, "Content-Type", "text/plain"), 415),
            "POST /api/skip needs Content-Type: application/json, got \"text/plain\"");
  EXPECT_EQ(ErrorOf(With(untyped, "Content-Type", "application/jsonx"), 415),
            "POST /api/skip needs Content-Type: application/json, got \"application/jsonx\"");
  EXPECT_EQ(ErrorOf(untyped, 415), "POST /api/skip needs Content-Type: application/json, got none");
  EXPECT_EQ(ErrorOf(With(untyped, "Content-Type", "Application/JSON ; charset=utf-8"), 0), "");
  EXPECT_EQ(ErrorOf(With(GoodPost(), "Content-Type", "application/json"), 415),
            "Content-Type is given 2 times; a request takes one");
}

TEST(LabelGuard, PageFilesNeedOnlyTheHostAndTheApiTheToken) {
  LabelRequestHead page;
  page.method = "GET";
  page.path = "/label.js";
  page.headers = {{"Host", "localhost:8000"}};
  EXPECT_EQ(ErrorOf(page, 0), "");
  page.path = "/api/group";
  EXPECT_EQ(ErrorOf(page, 403),
            "GET /api/group needs the header X-Foothold-Token: the session's token, which the "
            "page served at / carries");
  page.headers.emplace_back("X-Foothold-Token", kToken);
  EXPECT_EQ(ErrorOf(page, 0), "");
  page.method = "HEAD";
  EXPECT_EQ(ErrorOf(page, 0), "");
  page.headers[0].second = "evil.com:8000";  // DNS rebinding reads nothing either
  page.path = "/";
  EXPECT_EQ(ErrorOf(page, 403),
            "Host \"evil.com:8000\" is not this server (127.0.0.1:8000 or localhost:8000)");
}

TEST(LabelGuard, TokensAreRandomHex) {
  const std::string a = MakeLabelToken();
  const std::string b = MakeLabelToken();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace foothold
