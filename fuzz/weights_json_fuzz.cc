// libFuzzer target: the input as the content of a weights file, read by ParseWeights (the
// reader behind every --weights option). Weights read are written back (WeightsToJson) and read
// again, and must come back bit for bit (weight vectors or boosted trees). Finds: a crash, an
// exception other than InputError, or weights the writer refuses or changes.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/planning/cost_weights.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace foothold;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  CostWeights weights;
  try {
    weights = ParseWeights(text, "fuzz input");
  } catch (const InputError&) {
    return 0;  // a bad file, told as such
  }
  const CostWeights again = ParseWeights(WeightsToJson(weights).dump(2), "written weights");
  for (Leg leg : kAllLegs) {
    if (again.ForLeg(leg) != weights.ForLeg(leg)) std::abort();
  }
  if (again.boosted != weights.boosted) std::abort();
  if (again.source != weights.source || again.units != weights.units) std::abort();
  return 0;
}
