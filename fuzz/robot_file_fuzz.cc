// libFuzzer target: the input as the content of a robot model file, read as JSON and as YAML
// (ParseRobotModel, the reader behind every --robot option). A model read is written back
// (RobotModelToJsonString) and read again, and must come back the same. Finds: a crash, an
// exception other than InputError, or a model the writer changes.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "foothold/base/error.h"
#include "foothold/robot/robot_model.h"

namespace {

void ReadBack(const std::string& text, bool yaml) {
  using namespace foothold;
  RobotModel model;
  try {
    model = ParseRobotModel(text, yaml, yaml ? "fuzz input (YAML)" : "fuzz input (JSON)");
  } catch (const InputError&) {
    return;  // a bad file, told as such
  }
  const RobotModel again = ParseRobotModel(RobotModelToJsonString(model), false, "written model");
  if (RobotModelToJsonString(again) != RobotModelToJsonString(model)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ReadBack(text, /*yaml=*/false);
  ReadBack(text, /*yaml=*/true);
  return 0;
}
