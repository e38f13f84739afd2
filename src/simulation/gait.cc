#include "foothold/simulation/gait.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/option_check.h"

namespace foothold {
namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "gait parameter";

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Closest point to p on the segment a-b.
Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + s * ab;
}

// Twice the signed area of the triangle (positive when counter-clockwise).
double DoubleArea(const SupportTriangle& t) {
  return Cross(t[1] - t[0], t[2] - t[0]);
}

}  // namespace

void GaitParams::Validate() const {
  if (!(std::isfinite(max_trunk_tilt_deg) && max_trunk_tilt_deg >= 0.0 &&
        max_trunk_tilt_deg <= 45.0)) {
    throw UsageError("gait parameter max_trunk_tilt_deg must be in [0, 45] degrees");
  }
  RequirePositive(stride_m, kOwner, "stride_m");
  RequireNonNegative(lookahead_cycles, kOwner, "lookahead_cycles");
  RequireNonNegative(stability_margin_m, kOwner, "stability_margin_m");
  RequirePositive(shift_time_s, kOwner, "shift_time_s");
  RequirePositive(lift_time_s, kOwner, "lift_time_s");
  RequirePositive(transfer_time_s, kOwner, "transfer_time_s");
  RequirePositive(lower_time_s, kOwner, "lower_time_s");
  RequirePositive(search_speed_mps, kOwner, "search_speed_mps");
  RequireNonNegative(search_depth_m, kOwner, "search_depth_m");
  RequireNonNegative(search_reach_m, kOwner, "search_reach_m");
  if (!std::isfinite(swing_clearance_m)) {
    throw UsageError("gait parameter swing_clearance_m must be finite");
  }
  if (!(std::isfinite(min_swing_clearance_m) && min_swing_clearance_m <= swing_clearance_m)) {
    throw UsageError(
        "gait parameter min_swing_clearance_m must be finite and at most "
        "swing_clearance_m");
  }
  RequireNonNegative(swing_corridor_m, kOwner, "swing_corridor_m");
  RequireNonNegative(max_raise_m, kOwner, "max_raise_m");
  RequirePositive(raise_step_m, kOwner, "raise_step_m");
  RequirePositive(max_joint_speed_rad_s, kOwner, "max_joint_speed_rad_s");
  RequirePositive(touchdown_force_N, kOwner, "touchdown_force_N");
  RequireNonNegative(preload_m, kOwner, "preload_m");
  RequirePositive(control_period_s, kOwner, "control_period_s");
  RequireNonNegative(settle_time_s, kOwner, "settle_time_s");
  for (std::size_t a = 0; a < sequence.size(); ++a) {
    for (std::size_t b = a + 1; b < sequence.size(); ++b) {
      if (sequence[a] == sequence[b]) {
        throw UsageError("gait sequence names leg " + std::string(LegName(sequence[a])) +
                         " twice; each leg must swing once per cycle");
      }
    }
  }
}

double SmoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

double SignedDistanceInTriangle(const SupportTriangle& triangle, const Eigen::Vector2d& p) {
  const double area2 = DoubleArea(triangle);
  FOOTHOLD_CHECK(std::abs(area2) > 1e-12, "degenerate support triangle");
  const double orientation = area2 > 0.0 ? 1.0 : -1.0;
  double inside = std::numeric_limits<double>::infinity();
  bool is_inside = true;
  double outside = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = triangle[k];
    const Eigen::Vector2d& b = triangle[(k + 1) % 3];
    const Eigen::Vector2d ab = b - a;
    // Distance to the side's line, positive on the interior side.
    const double d = orientation * Cross(ab, p - a) / ab.norm();
    if (d < 0.0) is_inside = false;
    inside = std::min(inside, d);
    outside = std::min(outside, (ClosestOnSegment(a, b, p) - p).norm());
  }
  return is_inside ? inside : -outside;
}

std::optional<SupportTriangle> InsetTriangle(const SupportTriangle& triangle, double margin_m) {
  const double area2 = DoubleArea(triangle);
  FOOTHOLD_CHECK(std::abs(area2) > 1e-12, "degenerate support triangle");
  const double orientation = area2 > 0.0 ? 1.0 : -1.0;
  // Inradius = area / semi-perimeter.
  double perimeter = 0.0;
  for (int k = 0; k < 3; ++k) perimeter += (triangle[(k + 1) % 3] - triangle[k]).norm();
  const double inradius = std::abs(area2) / perimeter;
  if (margin_m >= inradius) return std::nullopt;
  // Each side's line moved inwards by the margin: point a_k + margin n_k, direction ab_k.
  std::array<Eigen::Vector2d, 3> point, dir;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d ab = triangle[(k + 1) % 3] - triangle[k];
    const Eigen::Vector2d n = orientation * Eigen::Vector2d(-ab.y(), ab.x()) / ab.norm();
    point[k] = triangle[k] + margin_m * n;
    dir[k] = ab;
  }
  // Vertex k of the inset triangle is where the lines of sides k-1 and k meet.
  SupportTriangle out;
  for (int k = 0; k < 3; ++k) {
    const int prev = (k + 2) % 3;
    const double denom = Cross(dir[prev], dir[k]);
    const double s = Cross(point[k] - point[prev], dir[k]) / denom;
    out[k] = point[prev] + s * dir[prev];
  }
  return out;
}

Eigen::Vector2d ClosestPointInTriangle(const SupportTriangle& triangle, const Eigen::Vector2d& p) {
  if (SignedDistanceInTriangle(triangle, p) >= 0.0) return p;
  Eigen::Vector2d best = triangle[0];
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d c = ClosestOnSegment(triangle[k], triangle[(k + 1) % 3], p);
    const double d = (c - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

Eigen::Vector3d SwingProfile::At(double t_s, const GaitParams& gait) const {
  const double t_lift = gait.lift_time_s;
  const double t_transfer = t_lift + gait.transfer_time_s;
  const double t_lower = t_transfer + gait.lower_time_s;
  Eigen::Vector3d p;
  if (t_s < t_lift) {
    p.head<2>() = start_W.head<2>();
    p.z() = start_W.z() + (apex_z_W - start_W.z()) * SmoothStep(t_s / t_lift);
  } else if (t_s < t_transfer) {
    const double s = SmoothStep((t_s - t_lift) / gait.transfer_time_s);
    p.head<2>() = start_W.head<2>() + s * (end_W.head<2>() - start_W.head<2>());
    p.z() = apex_z_W;
  } else if (t_s < t_lower) {
    p.head<2>() = end_W.head<2>();
    p.z() = apex_z_W + (end_W.z() - apex_z_W) * SmoothStep((t_s - t_transfer) / gait.lower_time_s);
  } else {
    p.head<2>() = end_W.head<2>();
    const double below = std::min(gait.search_depth_m, (t_s - t_lower) * gait.search_speed_mps);
    p.z() = end_W.z() - below;
  }
  return p;
}

bool SwingProfile::SearchExhausted(double t_s, const GaitParams& gait) const {
  return t_s >= NominalDuration(gait) + gait.search_depth_m / gait.search_speed_mps;
}

}  // namespace foothold
