#pragma once
/// @file
/// How a walking robot picks the next foothold of a swinging leg: the three groups of the paper's
/// Section 6.2 experiment (static gait, learned cost on the line, learned cost on the rectangle)
/// and our `rect+check`, which adds a kinematic check of the leg against the map.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/core/geometry.h"
#include "foothold/core/leg.h"
#include "foothold/cost/cost_weights.h"
#include "foothold/map/elevation_map.h"
#include "foothold/robot/robot_model.h"
#include "foothold/select/foothold_selector.h"

namespace foothold {

/// A foothold strategy.
enum class Strategy {
  kStatic,     ///< Default footholds (Eq. 4) of the standard static gait: the paper's group 1.
  kLine,       ///< Learned cost, candidates on the line through the default foothold: group 2.
  kRect,       ///< Learned cost, candidates in the whole rectangle (the paper's method): group 3.
  kRectCheck,  ///< kRect, then the best candidate whose leg clears the map (ours); when none
               ///< clears it fully, the reachable one on level ground with the most clearance.
};

/// Every strategy, in the order of the paper's groups, ours last.
inline constexpr std::array<Strategy, 4> kAllStrategies{Strategy::kStatic, Strategy::kLine,
                                                        Strategy::kRect, Strategy::kRectCheck};

/// "static", "line", "rect" or "rect+check".
std::string_view StrategyName(Strategy strategy);
/// Parses a strategy name; InputError naming `what` otherwise.
Strategy ParseStrategy(std::string_view text, std::string_view what);

/// The paper's failure rate of a strategy (Section 6.2: 69 %, 28 %, 5 % for the three groups);
/// nullopt for ours.
std::optional<double> PaperFailureRate(Strategy strategy);

/// Parameters of the kinematic check of rect+check (docs/EXPERIMENT.md).
struct LegCheckOptions {
  /// Required free space between a thigh or shank capsule and the mapped terrain [m].
  double clearance_m{0.02};
  /// Only cells this much above the foothold count as obstacles for the leg segments [m], so the
  /// ground the foot stands on never "collides" with the lowest part of the shank.
  double obstacle_above_foot_m{0.02};
  /// The ground under the foot: cells within foot_radius + this margin of the foothold [m] ...
  double support_margin_m{0.015};
  /// ... must lie within this height of the foothold's elevation [m] (no edge, no riser) ...
  double support_tolerance_m{0.02};
  /// ... and at least this fraction of them must be mapped.
  double support_min_mapped{0.6};
  /// Spacing of the sample points along the thigh and shank axes [m].
  double sample_spacing_m{0.02};
};

/// A body pose at which a leg must clear the terrain with its foot on the candidate foothold.
struct CheckPose {
  BodyPose2 pose;
  double body_z_W{0.0};  ///< Height of the body centre [m].
};

/// The outcome of the kinematic check of one candidate.
struct LegCheckResult {
  bool ok{false};
  /// Smallest clearance found between a leg segment and an obstacle cell [m] (+inf when no
  /// obstacle cell is near the leg).
  double min_clearance_m{0.0};
  /// Empty when ok; otherwise why the candidate was rejected, e.g. "support: a drop of 0.094 m
  /// under the foot" or "shank clearance -0.013 m at pose 2".
  std::string reason;
  /// True when the support and reach were fine and only the clearance fell short.
  bool clearance_only{false};
};

/// Checks a foothold for `leg` against the map: the ground under the foot must be level and
/// mapped (support), and at every pose of `poses` the leg with its foot on `p_W_foot` must be
/// reachable within Table 2 and its thigh and shank (capsules of radius `thigh_radius_m`,
/// `shank_radius_m`) must keep `clearance_m` from every obstacle cell.
LegCheckResult CheckLegAgainstMap(const RobotModel& model, const ElevationMap& map, Leg leg,
                                  const Eigen::Vector3d& p_W_foot,
                                  const std::vector<CheckPose>& poses, double thigh_radius_m,
                                  double shank_radius_m, const LegCheckOptions& options);

/// Everything a strategy needs to choose a foothold for one swing.
struct FootholdRequest {
  Leg leg{Leg::kLF};
  /// Nominal body pose whose default foothold (Eq. 4) the candidate region is centred on.
  BodyPose2 selection_pose;
  /// Body centre height used for reachability in the selection [m].
  double selection_body_z_W{0.0};
  /// rect+check only: the poses the leg must clear with its foot on candidate p_W (the
  /// touchdown pose and the nominal poses of the stance that follows) ...
  std::function<std::vector<CheckPose>(const Eigen::Vector3d& p_W)> check_poses;
  /// ... and a check of the swing to candidate p_W: nullopt when it can be flown, otherwise why
  /// not. Either may be empty (not checked).
  std::function<std::optional<std::string>(const Eigen::Vector3d& p_W)> swing_check;
};

/// A chosen foothold.
struct FootholdChoice {
  /// Chosen point; z is its mapped elevation [m]. nullopt when nothing could be chosen.
  std::optional<Eigen::Vector3d> p_W;
  Eigen::Vector2d p_W_default{0.0, 0.0};  ///< The default foothold of the request [m].
  int candidates{0};                      ///< Candidates the selector kept (0 for static).
  int rejected_by_check{0};               ///< Candidates rect+check rejected before choosing.
  /// rect+check found no candidate with the full clearance and took the one with the most.
  bool check_fallback{false};
  std::string reason;  ///< Why nothing was chosen (empty otherwise).
};

/// Parameters of the foothold choice.
struct StrategyOptions {
  SelectionOptions selection;  ///< Region, exclusions, circle average (Section 6.1).
  LegCheckOptions check;       ///< rect+check only.
  /// Static gait: where the default foothold's own cell is unmapped, the mean of the mapped
  /// cells within this radius is its height [m].
  double static_fallback_radius_m{0.03};
  double thigh_radius_m{0.035};  ///< Capsule radius of the thigh (RobotSimParams) [m].
  double shank_radius_m{0.025};  ///< Capsule radius of the shank (RobotSimParams) [m].
};

/// Chooses the foothold of `request.leg` with `strategy` on `map`. `weights` are unused by
/// kStatic.
FootholdChoice ChooseFoothold(Strategy strategy, const RobotModel& model, const ElevationMap& map,
                              const CostWeights& weights, const FootholdRequest& request,
                              const StrategyOptions& options);

}  // namespace foothold
