// libFuzzer target: one request of the label server (`foothold label`): its head through
// CheckLabelRequestHead (the Content-Length, Transfer-Encoding, Host, Origin, token and
// Content-Type checks, with ParseContentLength and HostNamesServer), and METHOD, PATH and BODY
// through the JSON API (HandleLabelRequest, the code behind every route) on a session over a
// small analytic map, with training off (POST /api/train bodies are parsed and answered 400: one
// training takes a second or more). The input is METHOD '\n' PATH '\n', then header lines "Name:
// value" up to an empty line, then BODY (a missing part is empty). Labels go to a temporary folder,
// removed at exit. Finds: a crash, an uncaught exception, a 500 (an internal error), an unknown
// status, an answer that is not JSON, a head passed with a Content-Length that is not plain digits
// or is repeated, or with a Host or Origin that is not the server's, or without the token.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "foothold/learning/label/label_api.h"
#include "foothold/learning/label/label_guard.h"
#include "foothold/learning/label/label_session.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/robot_model.h"
#include "foothold/terrain/terrain.h"

namespace {

using namespace foothold;

// A fresh session is made after this many saved labels: the label file is rewritten whole on
// every save, so a long-lived session would slow the fuzzer down.
constexpr int kSavesPerSession = 200;

// A floor with one 8 cm block, 2.2 m x 2.2 m at 1 cm: the robot of Table 1 fits near the middle.
ElevationMap MakeMap() {
  TerrainBox block;
  block.center_W = {0.95, 1.05};
  block.length_m = 0.30;
  block.width_m = 0.60;
  block.height_m = 0.08;
  const auto terrain = MakeBoxTerrain({block}, {0.0, 2.2, 0.0, 2.2}, 0.0, "fuzz floor");
  MapOptions options;
  options.origin = Eigen::Vector2d(0.0, 0.0);
  return BuildElevationMap(SampleTerrain(*terrain), options, "fuzz terrain").map;
}

struct Harness {
  Harness() : map(MakeMap()) {
    char pattern[] = "/tmp/foothold_label_fuzz_XXXXXX";
    if (::mkdtemp(pattern) == nullptr) std::abort();
    dir = pattern;
    options.groups.seed = 1;
    options.map_path = "fuzz.map";
    options.labels_path = dir + "/labels.jsonl";
    view.max_patch_cells = 400;  // a small patch keeps GET /api/group fast
    Reset();
  }
  void Reset() {
    session.reset();  // releases the label file's lock
    std::filesystem::remove(options.labels_path);
    session = std::make_unique<LabelSession>(RobotModel::Paper(), map, options);
  }

  ElevationMap map;
  std::string dir;
  LabelSessionOptions options;
  GroupViewOptions view;
  std::unique_ptr<LabelSession> session;
};

Harness& TheHarness() {
  static Harness* harness = [] {
    auto* h = new Harness();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(TheHarness().dir, ec);
    });
    return h;
  }();
  return *harness;
}

// The next '\n'-terminated part of `input` (all of it when there is no '\n').
std::string_view NextPart(std::string_view& input) {
  const std::size_t end = input.find('\n');
  const std::string_view part = input.substr(0, end);
  input = end == std::string_view::npos ? std::string_view() : input.substr(end + 1);
  return part;
}

// The header lines of `input` up to an empty line (or the end), as "Name: value" pairs with the
// blanks around the value removed (as cpp-httplib reads them); a line without ':' is skipped.
std::vector<std::pair<std::string_view, std::string_view>> NextHeaders(std::string_view& input) {
  std::vector<std::pair<std::string_view, std::string_view>> headers;
  while (!input.empty()) {
    std::string_view line = NextPart(input);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) break;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    std::string_view value = line.substr(colon + 1);
    while (!value.empty() && (value.front() == ' ' || value.front() == '\t'))
      value.remove_prefix(1);
    while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.remove_suffix(1);
    headers.emplace_back(line.substr(0, colon), value);
  }
  return headers;
}

bool SameIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// The values of header `name`.
std::vector<std::string_view> Values(const LabelRequestHead& head, std::string_view name) {
  std::vector<std::string_view> values;
  for (const auto& [key, value] : head.headers) {
    if (SameIgnoringCase(key, name)) values.push_back(value);
  }
  return values;
}

// Checks the head and, when it passes, what it must then hold.
void CheckHead(const LabelRequestHead& head) {
  LabelGuardOptions guard;
  guard.hosts = {"127.0.0.1", "localhost", "::1"};
  guard.port = 8000;
  guard.token = "00112233445566778899aabbccddeeff";
  const auto refusal = CheckLabelRequestHead(head, guard);
  if (refusal) {
    const std::vector<int> known{400, 403, 405, 411, 415};
    if (std::find(known.begin(), known.end(), refusal->status) == known.end()) std::abort();
    if (!nlohmann::json::parse(refusal->body).at("error").is_string()) std::abort();
    return;
  }
  const std::vector<std::string_view> lengths = Values(head, "Content-Length");
  if (lengths.size() > 1) std::abort();
  for (const std::string_view length : lengths) {
    if (length.empty() || length.find_first_not_of("0123456789") != std::string_view::npos) {
      std::abort();
    }
  }
  const std::vector<std::string_view> hosts = Values(head, "Host");
  if (hosts.size() != 1 || !HostNamesServer(hosts.front(), guard)) std::abort();
  for (const std::string_view origin : Values(head, "Origin")) {
    if (!SameIgnoringCase(origin, "http://" + std::string(hosts.front()))) std::abort();
  }
  if (head.method == "POST" || head.path.substr(0, 5) == "/api/") {
    const std::vector<std::string_view> tokens = Values(head, kLabelTokenHeader);
    if (tokens.size() != 1 || tokens.front() != guard.token) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::string_view method = NextPart(input);
  const std::string_view path = NextPart(input);
  LabelRequestHead head;
  head.method = method;
  head.path = path;
  head.headers = NextHeaders(input);
  const std::string_view body = input;
  CheckHead(head);
  for (const auto& [name, value] : head.headers) {
    // A parsed length is the digits' value: printing it gives them back without leading zeros.
    const auto length = ParseContentLength(value);
    if (length && *length != std::numeric_limits<std::uint64_t>::max()) {
      std::string_view digits = value;
      while (digits.size() > 1 && digits.front() == '0') digits.remove_prefix(1);
      if (std::to_string(*length) != digits) std::abort();
    }
  }

  Harness& h = TheHarness();
  if (h.session->done() || h.session->summary().saved >= kSavesPerSession) h.Reset();
  const LabelApiResponse r = HandleLabelRequest(*h.session, h.view, method, path, body);
  const std::vector<int> known{200, 400, 404, 405, 413};
  if (std::find(known.begin(), known.end(), r.status) == known.end()) std::abort();
  const nlohmann::json answer = nlohmann::json::parse(r.body);  // throws (a finding) if not JSON
  if (r.status >= 400 && !answer.at("error").is_string()) std::abort();
  return 0;
}
