#include "foothold/base/leg.h"

#include <cctype>

#include "foothold/base/error.h"

namespace foothold {

std::string_view LegName(Leg leg) {
  switch (leg) {
    case Leg::kLF: return "LF";
    case Leg::kRF: return "RF";
    case Leg::kLB: return "LB";
    case Leg::kRB: return "RB";
  }
  FOOTHOLD_CHECK(false, "unknown leg value " << static_cast<int>(leg));
}

std::optional<Leg> ParseLeg(std::string_view name) {
  std::string upper;
  for (char c : name)
    upper.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  for (Leg leg : kAllLegs) {
    if (upper == LegName(leg)) return leg;
  }
  return std::nullopt;
}

Leg ParseLegOrThrow(std::string_view name, std::string_view what) {
  if (auto leg = ParseLeg(name)) return *leg;
  throw InputError(std::string(what) + ": unknown leg '" + std::string(name) +
                   "' (expected LF, RF, LB or RB)");
}

}  // namespace foothold
