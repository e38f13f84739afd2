#pragma once
/// @file
/// A synthetic expert that orders a group of four candidate footholds the way the paper's human
/// expert does (Section 5.1, rules 1-8, Figs. 8-9), judging from the GEOMETRY only: map heights
/// under and around the foot, the leg placed by inverse kinematics, the body and the other feet.
/// It never looks at the feature vector xi (Eq. 20), so the accuracy a cost W^T xi reaches on
/// its labels measures how well the features capture the geometry. Every threshold and what
/// "similar" means: docs/EXPERT.md.
///
/// Each rule r gives every candidate a score s_r (lower is better, in the unit named below).
/// Two candidates are compared rule by rule in the paper's priority order; they are similar on
/// rule r when |s_r(a) - s_r(b)| < tolerance_r, and then the next rule decides (rules 6-8 say
/// so explicitly, "suppose that the ... principles above are similar"). The group's order is the
/// permutation that reverses the fewest decided pairs (with four candidates, all 24 are tried);
/// "similar" is not transitive, so a decided pair may be reversed when the judgements form a
/// cycle; such pairs are counted as conflicts.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/base/random.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/training_groups.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/planning/leg_features.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// The rules of Section 5.1 in their priority order.
enum class ExpertRule : int {
  kShallowPit = 0,       ///< (1) a candidate in a shallow pit is preferred.
  kSlope = 1,            ///< (2) a candidate on a deep (steep) slope is worse.
  kCollision = 2,        ///< (3) a candidate that makes the leg collide with the terrain is worse.
  kEdge = 3,             ///< (4) a candidate at an edge of the terrain is worse.
  kSlideStick = 4,       ///< (5) sliding is preferred to the danger of the leg sticking.
  kDistance = 5,         ///< (6) closer to the default foothold is better.
  kFront = 6,            ///< (7) in front of the default foothold is better.
  kSupportTriangle = 7,  ///< (8) a larger next support triangle is better.
};

/// Number of rules (Section 5.1 lists eight).
inline constexpr int kExpertRuleCount = 8;

/// The rules in priority order.
inline constexpr std::array<ExpertRule, kExpertRuleCount> kAllExpertRules{
    ExpertRule::kShallowPit, ExpertRule::kSlope,          ExpertRule::kCollision,
    ExpertRule::kEdge,       ExpertRule::kSlideStick,     ExpertRule::kDistance,
    ExpertRule::kFront,      ExpertRule::kSupportTriangle};

/// The names of the ExpertRule values, one per value, in the order messages list them.
inline constexpr EnumNameTable<ExpertRule, 8> kExpertRuleNames{
    {{ExpertRule::kShallowPit, "shallow_pit"},
     {ExpertRule::kSlope, "slope"},
     {ExpertRule::kCollision, "collision"},
     {ExpertRule::kEdge, "edge"},
     {ExpertRule::kSlideStick, "slide_stick"},
     {ExpertRule::kDistance, "distance"},
     {ExpertRule::kFront, "front"},
     {ExpertRule::kSupportTriangle, "support_triangle"}}};

/// "shallow_pit", "slope", "collision", "edge", "slide_stick", "distance", "front",
/// "support_triangle".
std::string_view ExpertRuleName(ExpertRule rule);

/// Which triangle rule 8 measures.
enum class SupportTriangleMode {
  /// The triangle that supports the body while the next leg of the static gait swings: the
  /// candidate and the two legs that are neither this leg nor the next one in
  /// ExpertOptions::gait_sequence (at TrainingGroup::p_W_feet).
  kNextSwing,
  /// The smallest of the three triangles the candidate forms with two of the other three feet
  /// (gait-agnostic: the worst support the new foothold can be part of).
  kSmallestOfThree,
};

/// The names of the SupportTriangleMode values, one per value, in the order messages list them.
inline constexpr EnumNameTable<SupportTriangleMode, 2> kSupportTriangleModeNames{
    {{SupportTriangleMode::kNextSwing, "next_swing"},
     {SupportTriangleMode::kSmallestOfThree, "smallest_of_three"}}};

/// "next_swing" or "smallest_of_three".
std::string_view SupportTriangleModeName(SupportTriangleMode mode);
/// Parses "next_swing" / "smallest_of_three"; InputError naming `what` otherwise.
SupportTriangleMode ParseSupportTriangleMode(std::string_view text, std::string_view what);

/// Thresholds and tolerances of the expert. The paper states the rules in words only; every
/// number here is this project's (docs/EXPERT.md explains each). Lengths scale with the foot
/// radius r_f = RobotModel::foot_radius_m (0.03 m) where said.
struct ExpertOptions {
  // --- the foot's neighbourhood -----------------------------------------------------------
  /// The footprint is the cells whose centres lie within r_f of the candidate's centre (29 cells
  /// at 1 cm); the surround ring the cells with r_f < distance <= surround_factor * r_f (84 at
  /// 1 cm), split into 8 world-fixed sectors of 45 deg.
  double surround_factor{2.0};

  // --- rule 1: shallow pit ------------------------------------------------------------------
  /// Pit depth: the lowest of the mean heights of the surround ring's 8 sectors of 45 deg, minus
  /// the footprint's median height [m]: > 0 only where the ground rises on every side of the
  /// foot (a pit), <= 0 on a plane, on a bump, beside a wall or a step.
  /// Score: -depth for 0 < depth <= shallow_pit_max_m, else 0. The rule speaks of shallow pits
  /// only: a bump scores like level ground (rules 2 and 4 judge a convex surface when it tilts
  /// or breaks the footprint), and so does a pit deeper than this, which rule 5 judges.
  double shallow_pit_max_m{0.02};
  double pit_tolerance_m{0.005};  ///< Rule 1 similarity band [m].

  // --- rules 2 and 4: the surface under the foot --------------------------------------------
  /// The foot stands on the footprint cells within this of the footprint's median height: the
  /// least-squares plane z = a x + b y + c through them is the supporting surface (through all
  /// footprint cells when these few fix no plane) [m].
  double surface_band_m{0.01};
  /// Rule 2 score: the supporting plane's inclination [deg]; similar within this many degrees.
  double slope_tolerance_deg{5.0};

  // --- rule 3: leg-terrain collision --------------------------------------------------------
  /// The leg is placed by IK at the candidate (foot at the cell's elevation, body level at
  /// TrainingGroup::body_z_W, the solution nearest the default stance); points every
  /// leg_sample_step_m along every capsule of the thigh and the shank of the robot's leg model
  /// (LegCapsulesInWorld, bodies 2 and 3: for the paper's robot the thigh from the hip joint to
  /// the knee, radius thigh_radius, and the shank from the knee to the foot sphere's centre,
  /// radius shank_radius) must lie at least the capsule's radius + leg_clearance_m above the
  /// highest mapped cell within the largest of those radii horizontally. Score: the largest
  /// shortfall [m] (0 when clear); an unreachable
  /// candidate scores kUnreachableCollisionM, worse than any reachable one.
  /// Only mapped cells higher than the candidate's elevation by more than
  /// leg_obstacle_above_foot_m are obstacles for the leg: the ground the foot stands on never
  /// "collides" with the shank's lowest part, while a riser or a block next to the foot does.
  double leg_clearance_m{0.02};  ///< Extra vertical margin [m].
  double leg_obstacle_above_foot_m{0.02};
  /// Shank points closer than this to the foot point are not checked: the shank ends in the
  /// foot, which is meant to touch the ground, and obstacles right next to the foot are rules
  /// 4 and 5 [m].
  double shank_unchecked_m{0.10};
  /// The leg is judged over the stance the candidate begins, not at one instant: at
  /// stance_samples body poses (level, at TrainingGroup::body_z_W) evenly spaced along D over
  /// stance_travel_m and centred on the group's pose, whose default foothold (Eq. 4) is the
  /// foot's mid-stance point. 0.20 m is the walk's stride (GaitParams::stride_m,
  /// docs/EXPERIMENT.md): a back leg's shank, its knee pointing forward, sweeps forward as the
  /// trunk passes over the foot (Fig. 9: "the back foot moving up a step is also prone to
  /// colliding"). Poses where the leg cannot reach the candidate are not judged (counted in
  /// CandidateAssessment::leg_poses_unreachable); reachability itself is judged at the group's
  /// pose. stance_samples = 1 judges the group's pose only.
  double stance_travel_m{0.20};
  int stance_samples{3};
  double leg_sample_step_m{0.01};      ///< Spacing of the checked points [m].
  double collision_tolerance_m{0.01};  ///< Rule 3 similarity band [m].

  // --- rule 4: edge -------------------------------------------------------------------------
  /// Score: the range (max - min) of the footprint's heights about the supporting plane [m]: a
  /// height discontinuity under the foot that no slope explains (a step under part of it).
  double edge_tolerance_m{0.01};  ///< Rule 4 similarity band [m].

  // --- rule 5: slide vs stick ---------------------------------------------------------------
  /// A wall next to the foot that is higher than r_f can catch it (a foot wedged against a wall
  /// or in a hole narrower than the surround): the highest cell in the ring
  /// r_f < distance <= r_f + stick_gap_m, above the footprint's median height, minus r_f.
  /// Score: that excess [m], 0 when no such wall (the foot can only slide).
  double stick_gap_m{0.02};
  double stick_tolerance_m{0.01};  ///< Rule 5 similarity band [m].

  // --- rules 6-8: position ------------------------------------------------------------------
  double distance_tolerance_m{0.02};    ///< Rule 6: |p_c - p_d| similarity band [m].
  double forward_tolerance_m{0.02};     ///< Rule 7: x of p_c in O_d similarity band [m].
  double triangle_tolerance_m2{0.001};  ///< Rule 8: area similarity band [m^2].
  SupportTriangleMode triangle{SupportTriangleMode::kNextSwing};  ///< Rule 8's triangle.
  /// Swing order of the static gait for kNextSwing: the lateral-sequence crawl RB, RF, LB, LF
  /// (the walking trials' crawl gait), so LF's next support triangle is LF, RF, LB.
  std::array<Leg, 4> gait_sequence{Leg::kRB, Leg::kRF, Leg::kLB, Leg::kLF};

  /// Throws InputError naming the bad option (non-finite or negative values, a non-positive
  /// step or factor <= 1, a gait sequence that is not a permutation of the legs).
  void Validate() const;
  /// The similarity band of each rule in priority order, in its score's unit.
  std::array<double, kExpertRuleCount> Tolerances() const;
};

/// Collision score of a candidate the leg cannot reach [m]: larger than any real shortfall.
inline constexpr double kUnreachableCollisionM = 1.0;

/// Everything the expert measured about one candidate.
struct CandidateAssessment {
  CellIndex cell;
  Eigen::Vector2d p_W{0.0, 0.0};      ///< Candidate centre [m].
  double foot_z_W{0.0};               ///< Elevation of the cell, the IK target's height [m].
  int footprint_cells{0};             ///< Mapped cells in the footprint.
  double pit_depth_m{0.0};            ///< Rule 1 measure (0 when no diameter has data).
  double slope_deg{0.0};              ///< Rule 2 measure (90 when the footprint has no plane).
  bool reachable{false};              ///< IK within Table 2 at the candidate.
  std::optional<JointAngles> joints;  ///< The IK solution used for rule 3.
  double collision_m{0.0};            ///< Rule 3 measure over the stance (kUnreachableCollisionM
                                      ///< if unreachable at the group's pose).
  int leg_points{0};                  ///< Leg points checked.
  int leg_points_unknown{0};          ///< Of those, points over no mapped cell (not judged).
  int leg_poses_unreachable{0};       ///< Stance poses the leg cannot reach (not judged).
  double edge_m{0.0};                 ///< Rule 4 measure (1 m when the footprint has no plane).
  double stick_m{0.0};                ///< Rule 5 measure.
  double distance_m{0.0};             ///< |p_c - p_d| [m].
  double forward_m{0.0};              ///< x of p_c in O_d (along D) [m].
  double lateral_m{0.0};              ///< y of p_c in O_d (left of D) [m].
  double triangle_area_m2{0.0};       ///< Rule 8 measure.
  /// Per-rule scores in priority order, lower is better (see ExpertOptions).
  std::array<double, kExpertRuleCount> scores{};
};

/// The expert's verdict on one pair of candidates.
struct PairDecision {
  int a{0};  ///< Candidate index (a < b).
  int b{0};  ///< Candidate index.
  /// -1 when a is better, +1 when b is better, 0 when similar on every rule.
  int preference{0};
  /// The first rule on which they are not similar; nullopt when similar on all eight.
  std::optional<ExpertRule> rule;
};

/// The expert's judgement of one group.
struct ExpertJudgement {
  std::array<CandidateAssessment, kGroupSize> candidates;
  /// All C(4,2) pairs (0,1), (0,2), (0,3), (1,2), (1,3), (2,3).
  std::array<PairDecision, 6> pairs;
  /// Candidate indices from best to worst (before any noise).
  std::array<int, kGroupSize> order{0, 1, 2, 3};
  /// Decided pairs that `order` reverses (0 unless the judgements form a cycle).
  int conflicts{0};
};

/// The expert for one map and robot. Holds references to `model` and `map` (both must outlive
/// it) and a workspace built once: the leg-collision height grid (the highest mapped cell within
/// the leg model's largest thigh or shank radius of each cell) and the cell offsets of the foot's
/// neighbourhood.
class SyntheticExpert {
 public:
  /// Throws InputError for bad options or a model whose foot radius is not positive.
  SyntheticExpert(const RobotModel& model, const ElevationMap& map,
                  const ExpertOptions& options = {});

  const ExpertOptions& options() const { return options_; }

  /// Assesses candidate k (0..3) of `group`.
  CandidateAssessment Assess(const TrainingGroup& group, int k) const;

  /// Assesses cell `cell` as a foothold of `group.leg` in `group`'s context (pose, body height,
  /// default foothold, other feet). Precondition: `cell` is on the map and mapped (checked).
  CandidateAssessment AssessCell(const TrainingGroup& group, CellIndex cell) const;

  /// Compares two assessed candidates rule by rule; see PairDecision (a and b set to 0 and 1).
  PairDecision Compare(const CandidateAssessment& a, const CandidateAssessment& b) const;

  /// Assesses all four candidates, decides the six pairs and orders the group.
  ExpertJudgement Judge(const TrainingGroup& group) const;

 private:
  struct RingCell {
    CellOffset offset;
    int sector;  // 0..7, world-fixed 45 deg sectors
  };
  struct Footprint;  // the mapped cells under one candidate (synthetic_expert.cc)

  // The steps of AssessCell that read the map or the robot (rules 2, 4 and 6-8 and the scores
  // need neither: synthetic_expert.cc).

  // The elevation [m] at offset `o` from `cell`; NaN off the map or where unmapped.
  double HeightAt(CellIndex cell, const CellOffset& o) const;
  // The footprint's mapped cells, relative to `cell` and its elevation z_cell_W [m].
  Footprint MeasureFootprint(CellIndex cell, double z_cell_W) const;
  // Rule 1 (shallow pit): the lowest of the 8 sector means of the surround ring above the
  // footprint's median height z_foot_W [m]: > 0 where the ground rises on every side; 0 if no data.
  double ShallowPitDepthM(CellIndex cell, double z_foot_W) const;
  // Rule 3 (collision): sets a's reachability, IK and leg clearance shortfall [m] over the stance.
  void JudgeLegCollision(const TrainingGroup& group, CandidateAssessment* a) const;
  // The leg's clearance over the stance poses with the foot at p_W_foot [m] (IK `ik` at the
  // group's pose); counts the poses it cannot reach in `poses_unreachable`.
  LegClearance ClearanceOverStance(const TrainingGroup& group, const Eigen::Vector3d& p_W_foot,
                                   const IkResult& ik, int* poses_unreachable) const;
  // Rule 5 (slide vs stick): how far the stick ring's highest cell rises above the footprint's
  // median height z_foot_W by more than the foot radius [m]; 0 when nothing can catch the foot.
  double StickM(CellIndex cell, double z_foot_W) const;

  const RobotModel& model_;
  const ElevationMap& map_;
  ExpertOptions options_;
  double foot_radius_m_{0.0};
  std::vector<CellOffset> footprint_;
  std::vector<RingCell> surround_;
  std::vector<CellOffset> stick_ring_;
  std::vector<double> elevation_W_;          // per cell (GridGeometry::Linear); NaN where unmapped
  std::optional<LegHeightGrid> leg_height_;  // rule 3 (MeasureLegClearance)
  PerLeg<std::optional<JointAngles>> default_stance_;
};

namespace internal {

/// The order (best first) of four candidates that reverses the fewest decided `pairs`; among
/// those, the one reversing the fewest pairs of the plain lexicographic order of `scores` (no
/// tolerance); then the first in std::next_permutation order from (0, 1, 2, 3). `conflicts`
/// receives the number of decided pairs reversed.
std::array<int, kGroupSize> OrderFromPairs(
    const std::array<PairDecision, 6>& pairs,
    const std::array<std::array<double, kExpertRuleCount>, kGroupSize>& scores, int* conflicts);

}  // namespace internal

/// Models an inconsistent human (ours): for k = 0, 1, 2 in turn, swaps the candidates at
/// positions k and k + 1 of `order` with probability `p`. Returns the number of swaps. With
/// p = 1 the best candidate ends last: (a, b, c, d) -> (b, c, d, a).
/// Precondition: 0 <= p <= 1 (checked).
int ApplyOrderNoise(std::array<int, kGroupSize>& order, double p, DeterministicRandom& rng);

}  // namespace foothold
