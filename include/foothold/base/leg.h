#pragma once
/// @file
/// Leg names and the side/end of the body each leg sits on (docs/ROBOT.md, "Frames").

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace foothold {

/// The four legs: left front, right front, left back, right back (docs/ROBOT.md, "Frames").
enum class Leg { kLF = 0, kRF = 1, kLB = 2, kRB = 3 };

/// All legs in the canonical order LF, RF, LB, RB (the column order of Table 4 and Table 6).
inline constexpr std::array<Leg, 4> kAllLegs{Leg::kLF, Leg::kRF, Leg::kLB, Leg::kRB};

/// Returns "LF", "RF", "LB" or "RB".
std::string_view LegName(Leg leg);

/// Parses "LF", "RF", "LB", "RB" (case-insensitive); std::nullopt for anything else.
std::optional<Leg> ParseLeg(std::string_view name);

/// Parses a leg name or throws InputError naming `what` (e.g. "--leg") and the bad value.
Leg ParseLegOrThrow(std::string_view name, std::string_view what);

/// True for LF and RF.
constexpr bool IsFront(Leg leg) {
  return leg == Leg::kLF || leg == Leg::kRF;
}
/// True for LF and LB.
constexpr bool IsLeft(Leg leg) {
  return leg == Leg::kLF || leg == Leg::kLB;
}
/// Index 0..3 in kAllLegs order.
constexpr int LegIndex(Leg leg) {
  return static_cast<int>(leg);
}

}  // namespace foothold
