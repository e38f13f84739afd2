#include "foothold/base/leg.h"

#include "foothold/base/error.h"

namespace foothold {

std::string_view LegName(Leg leg) {
  const std::optional<std::string_view> name = EnumName(kLegNames, leg);
  FOOTHOLD_CHECK(name, "unknown leg value " << static_cast<int>(leg));
  return *name;
}

std::optional<Leg> ParseLeg(std::string_view name) {
  return ParseEnumIgnoringCase(kLegNames, name);
}

Leg ParseLegOrThrow(std::string_view name, std::string_view what) {
  if (auto leg = ParseLeg(name)) return *leg;
  throw InputError(std::string(what) + ": unknown leg '" + std::string(name) + "' (expected " +
                   JoinEnumNames(kLegNames) + ")");
}

}  // namespace foothold
