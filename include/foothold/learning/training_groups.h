#pragma once
/// @file
/// Drawing the unordered training groups of Section 5.1: a simulated robot placed at random on
/// the elevation map, and for each leg four candidate footholds drawn at random from the cells
/// of the candidate rectangle around its default foothold (Eq. 4), with their feature vectors
/// xi (Eq. 20). The expert (synthetic_expert.h) orders them afterwards. docs/EXPERT.md.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/base/progress.h"
#include "foothold/learning/label_group.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Which cells of a leg's candidate rectangle a training candidate may be drawn from.
enum class CandidatePool {
  /// Cells the selection could choose (Section 6.1, docs/SELECTION.md): all 11 features valid,
  /// curvature <= SelectionOptions::curvature_limit at both radii (Section 4.1: 0.16) and
  /// reachable within Table 2's limits. The default: the learned cost is only ever compared
  /// between such cells, so the training pairs come from the distribution it is used on.
  kSelectable,
  /// Every cell whose 11 features are valid, as the paper's expert saw raw candidates; includes
  /// too-curved and unreachable cells, which the expert ranks low.
  kAllValid,
};

/// The names of the CandidatePool values, one per value, in the order messages list them.
inline constexpr EnumNameTable<CandidatePool, 2> kCandidatePoolNames{
    {{CandidatePool::kSelectable, "selectable"}, {CandidatePool::kAllValid, "valid"}}};

/// "selectable" or "valid".
std::string_view CandidatePoolName(CandidatePool pool);
/// Parses "selectable" / "valid"; InputError naming `what` otherwise.
CandidatePool ParseCandidatePool(std::string_view text, std::string_view what);

/// How training groups are drawn.
struct TrainingGroupOptions {
  /// Groups per leg (Section 5.2: "n (= 1000) groups of data are recorded for one foot").
  int groups_per_leg{1000};
  /// Seed of the pose and candidate sampler (DeterministicRandom; same seed, same groups).
  std::uint64_t seed{1};
  /// Body headings are uniform in [min, max) [deg]. The paper places the robot "randomly"; the
  /// whole circle lets every walking direction over the blocks be seen (the features f4, f2p and
  /// f3p are measured relative to the heading, so every direction is meaningful).
  double heading_min_deg{-180.0};
  double heading_max_deg{180.0};  ///< See heading_min_deg.
  /// Where candidates come from (see CandidatePool).
  CandidatePool pool{CandidatePool::kSelectable};
  /// The candidate rectangle, curvature limit, PCA radii (docs/SELECTION.md defaults). Its mode
  /// must be rect: Section 5.1 draws "around the default foothold".
  SelectionOptions selection;
  /// A pose is kept only when at least this fraction of the grid cells under the trunk (2a x 2b,
  /// Table 1) is mapped (ours: the robot must stand over mapped ground).
  double min_trunk_mapped_fraction{0.5};
  /// Draws allowed per requested pose before giving up with InputError (ours).
  int max_draws_per_pose{200};
  /// Progress of the draw: stage "drawing poses", one item per pose kept, groups_per_leg items
  /// (RunSyntheticExpert then reports its "ordering groups" stage here too). Empty: no reports.
  ProgressCallback progress;

  /// Throws InputError naming the bad option.
  void Validate() const;
};

/// One unordered group: four candidates of one leg at one body pose, with everything the expert
/// and the label file need.
struct TrainingGroup {
  Leg leg{Leg::kLF};
  BodyPose2 pose;                         ///< Body centre O_c [m] and heading [rad].
  double body_z_W{0.0};                   ///< Level body height (BodyHeightOverMap) [m].
  Eigen::Vector2d p_W_default{0.0, 0.0};  ///< Default foothold of `leg` (Eq. 4) [m].
  /// Footholds of all four legs (kAllLegs order) used by the support-triangle rule; the
  /// generator fills in the default footholds (Eq. 4). Entry `leg` is not used.
  PerLeg<Eigen::Vector2d> p_W_feet;
  std::array<CellIndex, kGroupSize> cells;                 ///< Candidate cells.
  std::array<Eigen::Vector2d, kGroupSize> p_W_candidates;  ///< Their centres [m].
  std::array<FeatureVector, kGroupSize> features;          ///< xi of each candidate (Eq. 20).
  /// The leg and stance features of each candidate (ComputeLegFeatures with the selection's
  /// LegFeatureOptions, the other feet at p_W_feet), so that a label can carry either set.
  std::array<LegFeatures, kGroupSize> leg_features;
};

/// What happened while drawing.
struct TrainingGroupStats {
  int poses_drawn{0};          ///< Random poses tried.
  int poses_kept{0};           ///< Poses that gave a group for every leg.
  int rejected_off_map{0};     ///< Trunk or a candidate rectangle not inside the grid.
  int rejected_unmapped{0};    ///< Too little mapped ground under the trunk.
  int rejected_candidates{0};  ///< Some leg had fewer than 4 drawable cells.
  /// Cells looked at and found not drawable, by reason.
  int cells_invalid{0};  ///< Some feature invalid (docs/FEATURES.md), or hole-filled.
  /// Excluded by the selection's terrain rules: curvature above the limit, slope or height
  /// spread (TerrainVerdict; kSelectable only).
  int cells_curvature{0};
  int cells_unreachable{0};  ///< No IK within Table 2 (kSelectable only).
};

/// The groups and the statistics of one draw.
struct TrainingGroupSet {
  /// groups_per_leg groups for every leg; the four groups of one pose are consecutive
  /// (LF, RF, LB, RB).
  std::vector<TrainingGroup> groups;
  TrainingGroupStats stats;
};

/// Draws options.groups_per_leg poses uniformly over the map's extent (rejection sampling: a
/// pose is kept when the trunk and all four candidate rectangles lie inside the grid, enough of
/// the trunk is mapped, and every rectangle has 4 drawable cells); for each kept pose and leg,
/// 4 distinct cells drawn uniformly from the rectangle's drawable cells (options.pool).
/// `features` may be null (computed once here with ComputeFeatureMapFast); otherwise it must be
/// on `map`'s grid with options.selection.features' radii (checked).
/// @throws InputError for bad options, or when the map cannot host the robot (for example a map
///   smaller than the robot): no pose kept after max_draws_per_pose * groups_per_leg draws.
TrainingGroupSet GenerateTrainingGroups(const RobotModel& model, const ElevationMap& map,
                                        const TrainingGroupOptions& options,
                                        const FeatureMap* features = nullptr);

/// Builds the group of `leg` at `pose` for the given candidate cells (hand-made groups, the
/// label page). The body height is BodyHeightOverMap.
/// @throws InputError when the robot is not over the map (the trunk or a leg's rectangle outside
///   the grid, or no mapped cell under the trunk), or when a candidate cell is off the map or has
///   an invalid feature.
TrainingGroup MakeTrainingGroup(const RobotModel& model, const ElevationMap& map,
                                const FeatureMap& features, const BodyPose2& pose, Leg leg,
                                const std::array<CellIndex, kGroupSize>& cells,
                                const SelectionOptions& selection = {});

/// The label record of `group` with the expert's `order` (best first), the feature vectors of
/// `set` (FeatureSet::Values of each candidate's features and leg features) and every context
/// field of docs/LEARNING.md set: map path, centre, heading [deg], default, candidates, source
/// and seed.
LabelGroup ToLabelGroup(const TrainingGroup& group, const std::array<int, kGroupSize>& order,
                        const std::string& map_path, const std::string& source, std::uint64_t seed,
                        const FeatureSet& set);

namespace internal {

/// True when the trunk (2a x 2b) and the rectangles of all four legs lie inside the grid.
bool RobotInsideGrid(const RobotModel& model, const GridGeometry& grid, const BodyPose2& pose,
                     const SelectionOptions& selection);

/// Fraction of the trunk's grid samples (spaced one cell, as BodyHeightOverMap) that are mapped.
double TrunkMappedFraction(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose);

}  // namespace internal
}  // namespace foothold
