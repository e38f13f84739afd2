#include "foothold/walk/foothold_strategy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "foothold/core/error.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/walk/walk_map.h"

namespace foothold {
namespace {

std::string Fixed(double v, int digits = 3) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

// Smallest clearance between a capsule a-b of radius `radius` and the map's obstacle cells
// (cells higher than `obstacle_z`); +inf when no obstacle cell is near.
double CapsuleClearance(const ElevationMap& map, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        double radius, double obstacle_z, const LegCheckOptions& options) {
  const double length = (b - a).norm();
  const int samples =
      std::max(2, static_cast<int>(std::ceil(length / options.sample_spacing_m)) + 1);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(s) / (samples - 1));
    const MapHeightStats h = HeightsInDisc(map, p.head<2>(), radius + options.clearance_m);
    if (h.valid == 0 || h.max_z <= obstacle_z) continue;
    best = std::min(best, p.z() - radius - h.max_z);
  }
  return best;
}

}  // namespace

std::string_view StrategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::kStatic: return "static";
    case Strategy::kLine: return "line";
    case Strategy::kRect: return "rect";
    case Strategy::kRectCheck: return "rect+check";
  }
  FOOTHOLD_CHECK(false, "unknown strategy " << static_cast<int>(strategy));
}

Strategy ParseStrategy(std::string_view text, std::string_view what) {
  for (const Strategy s : kAllStrategies) {
    if (text == StrategyName(s)) return s;
  }
  throw InputError(std::string(what) + ": unknown strategy '" + std::string(text) +
                   "' (expected static, line, rect or rect+check)");
}

std::optional<double> PaperFailureRate(Strategy strategy) {
  // Section 6.2: "The walking failure rate of the first group of experiment is 69 %, the second
  // group is 28 %, and the last group is merely 5 %".
  switch (strategy) {
    case Strategy::kStatic: return 0.69;
    case Strategy::kLine: return 0.28;
    case Strategy::kRect: return 0.05;
    case Strategy::kRectCheck: return std::nullopt;
  }
  return std::nullopt;
}

LegCheckResult CheckLegAgainstMap(const RobotModel& model, const ElevationMap& map, Leg leg,
                                  const Eigen::Vector3d& p_W_foot,
                                  const std::vector<CheckPose>& poses, double thigh_radius_m,
                                  double shank_radius_m, const LegCheckOptions& options) {
  LegCheckResult result;
  result.min_clearance_m = std::numeric_limits<double>::infinity();
  // 1. The ground under the foot: level and mapped.
  const MapHeightStats support =
      HeightsInDisc(map, p_W_foot.head<2>(), model.foot_radius + options.support_margin_m);
  if (support.valid_fraction() < options.support_min_mapped) {
    result.reason = "support: only " + Fixed(100.0 * support.valid_fraction(), 0) +
                    " % of the ground under the foot is mapped";
    return result;
  }
  if (support.max_z - p_W_foot.z() > options.support_tolerance_m) {
    result.reason =
        "support: a rise of " + Fixed(support.max_z - p_W_foot.z()) + " m next to the foot";
    return result;
  }
  if (p_W_foot.z() - support.min_z > options.support_tolerance_m) {
    result.reason =
        "support: a drop of " + Fixed(p_W_foot.z() - support.min_z) + " m under the foot";
    return result;
  }
  // 2. The leg at every pose: reachable, thigh and shank clear of the obstacle cells.
  const double obstacle_z = p_W_foot.z() + options.obstacle_above_foot_m;
  std::optional<JointAngles> reference;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const CheckPose& cp = poses[k];
    const IkResult ik = LegIkWorld(model, leg, cp.pose, cp.body_z_W, p_W_foot, reference);
    if (!ik.ok()) {
      result.reason = "unreachable at pose " + std::to_string(k) + ": " + ik.failure;
      return result;
    }
    reference = ik.joints;
    const LegSegments seg = LegSegmentsInWorld(model, leg, cp.pose, cp.body_z_W, *ik.joints);
    const Eigen::Vector3d sphere_center = seg.foot + Eigen::Vector3d(0, 0, model.foot_radius);
    const double thigh =
        CapsuleClearance(map, seg.link_c_end, seg.knee, thigh_radius_m, obstacle_z, options);
    const double shank =
        CapsuleClearance(map, seg.knee, sphere_center, shank_radius_m, obstacle_z, options);
    result.min_clearance_m = std::min({result.min_clearance_m, thigh, shank});
    if (thigh < options.clearance_m || shank < options.clearance_m) {
      const bool is_thigh = thigh < shank;
      result.clearance_only = true;
      result.reason = std::string(is_thigh ? "thigh" : "shank") + " clearance " +
                      Fixed(is_thigh ? thigh : shank) + " m at pose " + std::to_string(k);
      return result;
    }
  }
  result.ok = true;
  return result;
}

FootholdChoice ChooseFoothold(Strategy strategy, const RobotModel& model, const ElevationMap& map,
                              const CostWeights& weights, const FootholdRequest& request,
                              const StrategyOptions& options) {
  FootholdChoice choice;
  choice.p_W_default = DefaultFoothold(model, request.selection_pose, request.leg);
  if (strategy == Strategy::kStatic) {
    const std::optional<double> z =
        FootholdElevation(map, choice.p_W_default, options.static_fallback_radius_m);
    if (!z) {
      choice.reason = "the default foothold of " + std::string(LegName(request.leg)) +
                      " and its surroundings are unmapped";
      return choice;
    }
    choice.p_W = Eigen::Vector3d(choice.p_W_default.x(), choice.p_W_default.y(), *z);
    return choice;
  }
  SelectionOptions selection = options.selection;
  selection.mode = strategy == Strategy::kLine ? SelectionMode::kLine : SelectionMode::kRect;
  const LegSelection sel = SelectLegFoothold(model, map, weights, request.selection_pose,
                                             request.selection_body_z_W, request.leg, selection);
  choice.candidates = sel.candidates;
  if (!sel.chosen) {
    choice.reason = sel.NoChoiceReason();
    return choice;
  }
  const auto point_of = [&](std::size_t k) {
    const RegionCell& rc = sel.cells[k];
    return Eigen::Vector3d(rc.p_W.x(), rc.p_W.y(), *map.elevation(rc.cell));
  };
  if (strategy != Strategy::kRectCheck) {
    choice.p_W = point_of(*sel.chosen);
    return choice;
  }
  // rect+check: candidates from best to worst (the selector's own order: averaged cost, then raw
  // cost, then row-major index), the first whose leg clears the map wins.
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < sel.cells.size(); ++k) {
    if (sel.cells[k].verdict == CellVerdict::kCandidate) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const RegionCell& ca = sel.cells[a];
    const RegionCell& cb = sel.cells[b];
    if (ca.averaged != cb.averaged) return ca.averaged < cb.averaged;
    return ca.cost < cb.cost;
  });
  std::string first_reason;
  std::optional<Eigen::Vector3d> fallback;
  double best_clearance = -std::numeric_limits<double>::infinity();
  for (const std::size_t k : order) {
    const Eigen::Vector3d p = point_of(k);
    const std::vector<CheckPose> poses =
        request.check_poses ? request.check_poses(p) : std::vector<CheckPose>{};
    LegCheckResult check =
        CheckLegAgainstMap(model, map, request.leg, p, poses, options.thigh_radius_m,
                           options.shank_radius_m, options.check);
    if (check.ok && request.swing_check) {
      if (std::optional<std::string> bad = request.swing_check(p)) {
        check.ok = false;
        check.reason = *bad;
      }
    }
    if (check.ok) {
      choice.p_W = p;
      return choice;
    }
    if (first_reason.empty()) first_reason = check.reason;
    ++choice.rejected_by_check;
    // Remaining clearance is only known for the poses checked before the failing one; the pose
    // that failed sets the minimum.
    if (check.clearance_only && check.min_clearance_m > best_clearance) {
      if (!request.swing_check || !request.swing_check(p)) {
        best_clearance = check.min_clearance_m;
        fallback = p;
      }
    }
  }
  if (fallback) {
    choice.p_W = fallback;
    choice.check_fallback = true;
    return choice;
  }
  choice.reason = "none of the " + std::to_string(order.size()) + " candidates of " +
                  std::string(LegName(request.leg)) +
                  " passed the leg check (best: " + first_reason + ")";
  return choice;
}

}  // namespace foothold
