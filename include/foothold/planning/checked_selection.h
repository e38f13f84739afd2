#pragma once
/// @file
/// Foothold selection with the leg check (docs/LEG_CHECK.md): the candidates of a selection
/// (rect or line) are taken from best to worst in the selector's own order, and the first whose
/// leg clears the map (CheckLegAgainstMap) over the stance is chosen. The walk's `rect+check`
/// strategy is this search with its own gait-derived poses and a check of the swing.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/planning/leg_check.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Candidates the leg check rejected, by reason.
struct LegCheckRejections {
  int support{0};      ///< Ground under the foot not level or not mapped.
  int unreachable{0};  ///< Out of reach at some pose of the stance.
  int thigh{0};        ///< Thigh too close to the terrain.
  int shank{0};        ///< Shank too close to the terrain.
  int extra{0};        ///< Said no by the caller's further check (the walk's swing).
  int total() const { return support + unreachable + thigh + shank + extra; }
  /// Counts one rejection for `failure` (not kNone).
  void Count(LegCheckFailure failure);
};

/// How the search for a candidate that clears the map ended.
enum class LegCheckOutcome : std::uint8_t {
  kCleared = 0,      ///< A candidate passed: the first one in the selector's order that did.
  kFallback = 1,     ///< None passed. Chosen: of the candidates that failed on clearance alone
                     ///< (support and reach fine, the further check passed), the one with the
                     ///< largest smallest clearance; the better-ranked one on a tie.
  kNoneCleared = 2,  ///< None passed and none failed on clearance alone: nothing chosen.
  kNoCandidate = 3,  ///< The selection had no candidate to check: nothing chosen.
};

/// The names of the LegCheckOutcome values, one per value, in the order messages list them.
inline constexpr EnumNameTable<LegCheckOutcome, 4> kLegCheckOutcomeNames{
    {{LegCheckOutcome::kCleared, "cleared"},
     {LegCheckOutcome::kFallback, "fallback"},
     {LegCheckOutcome::kNoneCleared, "none_cleared"},
     {LegCheckOutcome::kNoCandidate, "no_candidate"}}};

/// "cleared", "fallback", "none_cleared" or "no_candidate".
std::string_view LegCheckOutcomeName(LegCheckOutcome outcome);

/// A candidate the leg check rejected.
struct RejectedCandidate {
  std::size_t cell{0};                              ///< Index into LegSelection::cells.
  LegCheckFailure failure{LegCheckFailure::kNone};  ///< Why.
};

/// The result of the search over one leg's candidates.
struct LegCheckSearch {
  LegCheckOutcome outcome{LegCheckOutcome::kNoCandidate};
  /// Index into LegSelection::cells of the chosen candidate (kCleared, kFallback).
  std::optional<std::size_t> chosen;
  /// Index of the selector's own (unchecked) choice, the first candidate checked.
  std::optional<std::size_t> unchecked;
  int candidates{0};  ///< Candidates of the selection (the search stops at the first that passes).
  LegCheckRejections rejected;  ///< The candidates checked before the choice and rejected.
  /// The rejected candidates in the order they were checked (best first).
  std::vector<RejectedCandidate> rejected_cells;
  /// kFallback: the chosen candidate's smallest clearance [m] (below LegCheckOptions::clearance_m).
  double fallback_clearance_m{std::numeric_limits<double>::quiet_NaN()};
  /// Why the best-ranked rejected candidate was rejected (empty when none was).
  std::string first_reason;

  bool fallback() const { return outcome == LegCheckOutcome::kFallback; }
  /// kNoneCleared: one sentence, "none of the N candidates of LEG passed the leg check (best:
  /// REASON)". Empty for the other outcomes.
  std::string NoneClearedReason(Leg leg) const;
};

/// The foot point of a candidate cell: its centre and mapped elevation (Eq. 10) [m].
/// Precondition: the cell is valid on the map (every kCandidate is).
Eigen::Vector3d CandidateFootPoint(const ElevationMap& map, const RegionCell& cell);

/// The body poses at which the leg with its foot on candidate p_W (z its elevation) must clear
/// the map.
using CheckPosesOf = std::function<std::vector<CheckPose>(const Eigen::Vector3d& p_W)>;
/// A further check of candidate p_W after the leg check passed: nullopt when it passes,
/// otherwise why not.
using ExtraCandidateCheck = std::function<std::optional<std::string>(const Eigen::Vector3d& p_W)>;

/// Walks the candidates of `selection` from best to worst (CandidatesBestFirst) and stops at the
/// first whose leg passes CheckLegAgainstMap at the poses `poses_of` gives (no pose when it is
/// empty) and then `extra` (when not empty). When none passes, falls back as
/// LegCheckOutcome::kFallback says. `selection` must come from `map` (SelectLegFoothold).
/// Throws InputError for bad options.
LegCheckSearch SearchCandidatesWithLegCheck(const RobotModel& model, const ElevationMap& map,
                                            const LegSelection& selection,
                                            const CheckPosesOf& poses_of,
                                            const LegCheckOptions& options,
                                            const ExtraCandidateCheck& extra = {});

/// Parameters of a standalone selection with the leg check.
struct CheckedSelectionOptions {
  LegCheckOptions check;
  /// The stance the leg must clear: the level body at the selection pose and moved by
  /// -stance_travel_m / 2 (touchdown) and +stance_travel_m / 2 (lift-off) along D, at the
  /// selection's body height [m]. 0.20 m is the walk's stride (GaitParams::stride_m,
  /// docs/EXPERIMENT.md), as ExpertOptions::stance_travel_m. 0: the selection pose alone.
  double stance_travel_m{0.20};

  /// Throws InputError naming the bad option (stance_travel_m negative or not finite, or a bad
  /// LegCheckOptions value).
  void Validate() const;
};

/// The body poses of a stance, from touchdown to lift-off, that the leg check and the synthetic
/// expert's rule 3 judge a foothold at: `samples` poses evenly spaced from -travel/2 to
/// +travel/2 along the heading of `pose` (-travel/2, 0, +travel/2 for 3), at height `body_z_W`
/// [m]; only `pose` when stance_travel_m == 0 or samples == 1.
std::vector<CheckPose> StanceCheckPoses(const BodyPose2& pose, double body_z_W,
                                        double stance_travel_m, int samples = 3);

/// One leg's selection with the leg check.
struct CheckedLegSelection {
  /// The selection; `chosen` and `chosen_joints` are the checked choice (check.chosen).
  LegSelection selection;
  LegCheckSearch check;  ///< What the check did; check.unchecked is the plain choice.
  /// One sentence on why nothing was chosen (empty when something was).
  std::string NoChoiceReason() const;
};

/// SelectLegFoothold, then SearchCandidatesWithLegCheck at StanceCheckPoses(pose, body_z_W,
/// checked.stance_travel_m). Throws InputError for bad options.
CheckedLegSelection SelectLegFootholdChecked(const RobotModel& model, const ElevationMap& map,
                                             const CostWeights& weights, const BodyPose2& pose,
                                             double body_z_W, Leg leg,
                                             const SelectionOptions& options,
                                             const CheckedSelectionOptions& checked = {},
                                             const FeatureMap* features = nullptr);

/// The selection for all four legs with the leg check.
struct CheckedSelectionResult {
  /// The selection; each leg's `chosen` and `chosen_joints` are its checked choice.
  SelectionResult selection;
  PerLeg<LegCheckSearch> checks;  ///< The leg check of each leg.
  /// The leg check of `leg`.
  const LegCheckSearch& CheckOf(Leg leg) const { return checks[leg]; }
};

/// SelectFootholds, then SearchCandidatesWithLegCheck for every leg at StanceCheckPoses(pose,
/// body_z_W of the selection, checked.stance_travel_m). Throws InputError when the body is off
/// the map or an option is bad.
CheckedSelectionResult SelectFootholdsChecked(const RobotModel& model, const ElevationMap& map,
                                              const CostWeights& weights, const BodyPose2& pose,
                                              const SelectionOptions& options = {},
                                              const CheckedSelectionOptions& checked = {},
                                              const FeatureMap* features = nullptr);

}  // namespace foothold
