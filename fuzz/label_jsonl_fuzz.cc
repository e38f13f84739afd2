// libFuzzer target: the input as the content of a label file (JSON Lines), read by
// ParseLabelGroups, the reader of `foothold train`, `evaluate` and `label`. Every group read is
// written back (LabelGroupToJson) and read again, and must come back the same. Finds: a crash,
// an exception other than InputError, or a group the writer refuses or changes.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/learning/label_group.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace foothold;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<LabelGroup> groups;
  try {
    groups = ParseLabelGroups(text, "fuzz input");
  } catch (const InputError&) {
    return 0;  // a bad file, told as such
  }
  for (const LabelGroup& g : groups) {
    const std::string line = LabelGroupToJson(g).dump();  // InputError here is a finding
    const std::vector<LabelGroup> again = ParseLabelGroups(line, "written line");
    if (again.size() != 1 || again[0].leg != g.leg || again[0].order != g.order) std::abort();
    for (int c = 0; c < kGroupSize; ++c) {
      const auto k = static_cast<std::size_t>(c);
      if (again[0].features[k] != g.features[k]) std::abort();
    }
  }
  return 0;
}
