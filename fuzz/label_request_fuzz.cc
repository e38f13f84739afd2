// libFuzzer target: one request of the label server's JSON API (HandleLabelRequest, the code
// behind every route of `foothold label`) on a session over a small analytic map. The input is
// METHOD '\n' PATH '\n' BODY (a missing part is empty). Labels go to a temporary folder, removed
// at exit. Finds: a crash, an uncaught exception, a 500 (an internal error), an unknown status or
// an answer that is not JSON.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/label/label_api.h"
#include "foothold/label/label_session.h"
#include "foothold/map/elevation_map.h"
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::string_view method = NextPart(input);
  const std::string_view path = NextPart(input);
  const std::string_view body = input;

  Harness& h = TheHarness();
  if (h.session->done() || h.session->summary().saved >= kSavesPerSession) h.Reset();
  const LabelApiResponse r = HandleLabelRequest(*h.session, h.view, method, path, body);
  const std::vector<int> known{200, 400, 404, 405, 413};
  if (std::find(known.begin(), known.end(), r.status) == known.end()) std::abort();
  const nlohmann::json answer = nlohmann::json::parse(r.body);  // throws (a finding) if not JSON
  if (r.status >= 400 && !answer.at("error").is_string()) std::abort();
  return 0;
}
