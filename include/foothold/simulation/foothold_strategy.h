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

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/planning/leg_check.h"
#include "foothold/robot/robot_model.h"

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

/// The names of the Strategy values, one per value, in the order messages list them.
inline constexpr EnumNameTable<Strategy, 4> kStrategyNames{{{Strategy::kStatic, "static"},
                                                            {Strategy::kLine, "line"},
                                                            {Strategy::kRect, "rect"},
                                                            {Strategy::kRectCheck, "rect+check"}}};

/// "static", "line", "rect" or "rect+check".
std::string_view StrategyName(Strategy strategy);
/// Parses a strategy name; InputError naming `what` otherwise.
Strategy ParseStrategy(std::string_view text, std::string_view what);

/// The paper's failure rate of a strategy (Section 6.2: 69 %, 28 %, 5 % for the three groups);
/// nullopt for ours.
std::optional<double> PaperFailureRate(Strategy strategy);

/// Everything a strategy needs to choose a foothold for one swing.
struct FootholdRequest {
  Leg leg{Leg::kLF};
  /// Nominal body pose whose default foothold (Eq. 4) the candidate region is centred on.
  BodyPose2 selection_pose;
  /// Body centre height used for reachability in the selection [m].
  double selection_body_z_W{0.0};
  /// rect+check only: the poses the leg must clear with its foot on candidate p_W (the
  /// touchdown pose and the nominal poses of the stance that follows) ...
  CheckPosesOf check_poses;
  /// ... and a check of the swing to candidate p_W: nullopt when it can be flown, otherwise why
  /// not. Either may be empty (not checked).
  ExtraCandidateCheck swing_check;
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
  /// rect+check found no candidate that passes in the rectangle and chose one in the rectangle
  /// widened by StrategyOptions::widen_factor.
  bool widened{false};
  std::string reason;  ///< Why nothing was chosen (empty otherwise).
};

/// Parameters of the foothold choice.
struct StrategyOptions {
  SelectionOptions selection;  ///< Region, exclusions, circle average (Section 6.1).
  /// rect+check only: the leg check, with the thigh and shank capsule radii of the simulated
  /// robot (RobotSimParams).
  LegCheckOptions check;
  /// Static gait: where the default foothold's own cell is unmapped, the mean of the mapped
  /// cells within this radius is its height [m].
  double static_fallback_radius_m{0.03};
  /// rect+check only: when no candidate of the rectangle passes the leg check, the rectangle's
  /// extents (ahead, behind, side) times this factor are searched before a candidate that does
  /// not clear is taken; 1 or less searches the rectangle only.
  double widen_factor{2.0};
};

/// Chooses the foothold of `request.leg` with `strategy` on `map`. `weights` are unused by
/// kStatic.
FootholdChoice ChooseFoothold(Strategy strategy, const RobotModel& model, const ElevationMap& map,
                              const CostWeights& weights, const FootholdRequest& request,
                              const StrategyOptions& options);

}  // namespace foothold
