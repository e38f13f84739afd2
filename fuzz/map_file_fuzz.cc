// libFuzzer entry point for the map file loader and what runs on a loaded map. LoadElevationMap
// reads a file, so each input is written to one temporary file per process (its name fixed at
// the first input) and loaded. A map that loads is then used as `foothold select` uses it: the
// four legs selected at its centre and at its corner, with the paper's weights and the default
// (extended) ones, rectangle and line, with and without the leg check. A mutated header gives
// maps of any resolution and origin, which is where the reader's consumers crashed or hung
// (cells of 0.25 m or 1e-12 m, an origin at 1e300 m). A rejected input throws InputError
// (expected); anything else (another exception, a crash, a sanitizer report) is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "foothold/base/error.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/robot_model.h"

namespace {

const std::string& FuzzPath() {
  static const std::string path =
      "/tmp/foothold_map_fuzz_" + std::to_string(static_cast<long>(::getpid())) + ".map";
  return path;
}

const foothold::CostWeights& DefaultWeights() {
  static const foothold::CostWeights w =
      foothold::LoadWeights(std::string(FOOTHOLD_SOURCE_DIR) + "/data/weights/default.json");
  return w;
}

// Every selection the command line can run on `map`; InputError (a region or disk beyond its
// limits for this map) is an answer.
void SelectOn(const foothold::ElevationMap& map, std::uint8_t knob) {
  using namespace foothold;
  const GridGeometry& g = map.geometry();
  const RobotModel model = RobotModel::Paper();
  const Eigen::Vector2d centre = g.origin + 0.5 * Eigen::Vector2d(g.cols, g.rows) * g.resolution_m;
  for (const Eigen::Vector2d& p : {centre, g.origin}) {
    for (int variant = 0; variant < 4; ++variant) {
      SelectionOptions options;
      options.mode = variant % 2 == 0 ? SelectionMode::kRect : SelectionMode::kLine;
      const CostWeights& weights = variant < 2 ? PaperWeights() : DefaultWeights();
      try {
        const BodyPose2 pose{p, (knob % 16) * 0.4};
        if (variant == 2) {
          SelectFootholdsChecked(model, map, weights, pose, options);
        } else {
          SelectFootholds(model, map, weights, pose, options);
        }
      } catch (const InputError&) {
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = FuzzPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  if (std::fclose(f) != 0) std::abort();
  try {
    const foothold::ElevationMap map = foothold::LoadElevationMap(path);
    SelectOn(map, size > 0 ? data[size - 1] : 0);
  } catch (const foothold::InputError&) {
  }
  return 0;
}
