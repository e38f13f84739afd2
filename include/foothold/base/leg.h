#pragma once
/// @file
/// Leg names, the side/end of the body each leg sits on (docs/ROBOT.md, "Frames"), and PerLeg,
/// one value per leg indexed by Leg.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "foothold/base/enum_names.h"

namespace foothold {

/// The four legs: left front, right front, left back, right back (docs/ROBOT.md, "Frames").
enum class Leg { kLF = 0, kRF = 1, kLB = 2, kRB = 3 };

/// All legs in the canonical order LF, RF, LB, RB (the column order of Table 4 and Table 6).
inline constexpr std::array<Leg, 4> kAllLegs{Leg::kLF, Leg::kRF, Leg::kLB, Leg::kRB};

/// The names of the Leg values, one per value, in the order messages list them.
inline constexpr EnumNameTable<Leg, 4> kLegNames{
    {{Leg::kLF, "LF"}, {Leg::kRF, "RF"}, {Leg::kLB, "LB"}, {Leg::kRB, "RB"}}};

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

/// One value of type T per leg, stored in kAllLegs order (LF, RF, LB, RB) and indexed by Leg:
/// the per-foot arrays of Section 5.2 (a weight vector, a default foothold, a count per leg).
/// Iterating visits the four values in kAllLegs order. Units are those of T.
template <class T>
class PerLeg {
 public:
  /// Four value-initialised values (zero for arithmetic T, the default constructor otherwise).
  constexpr PerLeg() = default;
  /// The four values of LF, RF, LB and RB.
  constexpr PerLeg(T lf, T rf, T lb, T rb)
      : values_{std::move(lf), std::move(rf), std::move(lb), std::move(rb)} {}
  /// The same value `fill` for every leg.
  constexpr explicit PerLeg(const T& fill) : values_{fill, fill, fill, fill} {}
  /// The four values of an array in kAllLegs order (implicit, so that a function returning
  /// std::array<T, 4> feeds a PerLeg).
  constexpr PerLeg(const std::array<T, 4>& values) : values_(values) {}

  /// The value of `leg`.
  constexpr T& operator[](Leg leg) { return values_[static_cast<std::size_t>(leg)]; }
  /// The value of `leg`.
  constexpr const T& operator[](Leg leg) const { return values_[static_cast<std::size_t>(leg)]; }

  /// The four values in kAllLegs order.
  constexpr const std::array<T, 4>& values() const { return values_; }
  /// Number of values: 4.
  static constexpr std::size_t size() { return 4; }

  /// First value (LF); iteration follows kAllLegs order.
  constexpr T* begin() { return values_.data(); }
  /// Past the last value (RB).
  constexpr T* end() { return values_.data() + 4; }
  /// First value (LF); iteration follows kAllLegs order.
  constexpr const T* begin() const { return values_.data(); }
  /// Past the last value (RB).
  constexpr const T* end() const { return values_.data() + 4; }

  /// True when every leg's values compare equal (needs T == T).
  friend bool operator==(const PerLeg& a, const PerLeg& b) { return a.values_ == b.values_; }
  /// True when some leg's values differ (needs T == T).
  friend bool operator!=(const PerLeg& a, const PerLeg& b) { return !(a == b); }

 private:
  std::array<T, 4> values_{};
};

}  // namespace foothold
