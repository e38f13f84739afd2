#pragma once
/// @file
/// Leg and stance features of a candidate foothold (docs/FEATURES.md, "Leg and stance features
/// (for the extended set)"): what the leg does while it stands on the candidate, which the 11
/// terrain and position features of the paper cannot see. Each feature is one function with its
/// unit; ComputeLegFeatures evaluates all of them for many candidates of one leg and shares the
/// stance poses and the stance inverse kinematics between them. Not from the paper (ours).

#include <Eigen/Core>
#include <array>
#include <vector>

#include "foothold/core/geometry.h"
#include "foothold/core/leg.h"
#include "foothold/map/elevation_map.h"
#include "foothold/robot/robot_model.h"
#include "foothold/select/leg_check.h"

namespace foothold {

/// Parameters of the leg and stance features. Not from the paper (ours, docs/FEATURES.md).
struct LegFeatureOptions {
  /// The stance: StanceCheckPoses(pose, body_z_W, stance_travel_m, stance_samples), touchdown
  /// (-travel / 2 along D) to lift-off (+travel / 2) [m]. 0.20 m is the walk's stride
  /// (GaitParams::stride_m), as CheckedSelectionOptions::stance_travel_m.
  double stance_travel_m{0.20};
  /// Poses of the stance (3: touchdown, the selection pose, lift-off, as the leg check).
  int stance_samples{3};
  /// Only cells this much above the foothold count as obstacles for StanceClearance [m]: the
  /// leg check's rule (LegCheckOptions::obstacle_above_foot_m), so the ground the foot stands on
  /// never "touches" the lowest part of the shank.
  double obstacle_above_foot_m{LegCheckOptions{}.obstacle_above_foot_m};
  /// StanceClearance's cap [m]: a leg farther than this from every obstacle cell gets exactly
  /// this value, so "far from anything" is a finite number. 0.20 m is the walk's stride: an
  /// obstacle farther than one stride from the leg cannot meet it during this stance.
  double max_clearance_m{0.20};
  /// EdgeDistanceAhead: a cell whose height differs from the foothold's by more than this is an
  /// edge or a riser [m]. 0.03 m: above the 2 cm support tolerance of the leg check
  /// (LegCheckOptions::support_tolerance_m), so what the leg check accepts as level ground is no
  /// edge.
  double edge_step_m{0.03};
  /// EdgeDistanceAhead's search range ahead of the foothold along D [m], and its value when no
  /// edge is found: 0.30 m is 1.5 strides, beyond the farthest a shank sweeps forward relative to
  /// the foot during a stance (one stride).
  double edge_range_m{0.30};
  /// ReachMargin's value when some stance pose has no exact inverse kinematics solution at all,
  /// and its floor when the nearest solution lies outside the limits [deg]: -30 deg keeps the
  /// feature bounded for learning, below any margin a reachable candidate has (>= 0).
  double unreachable_margin_deg{-30.0};
  /// Swing order of the static gait for NextSupportTriangle: the walk's lateral-sequence crawl RB,
  /// RF, LB, LF (gait.h kCrawlSequence, as ExpertOptions::gait_sequence).
  std::array<Leg, 4> gait_sequence{Leg::kRB, Leg::kRF, Leg::kLB, Leg::kLF};

  /// Throws UsageError naming the bad option: a length negative or not finite, max_clearance_m
  /// or edge_range_m not in (0, kMaxLegFeatureRangeM], stance_samples not in [1,
  /// kMaxStanceSamples], unreachable_margin_deg not negative, or a gait sequence that is not a
  /// permutation of the four legs.
  void Validate() const;
};

/// Largest LegFeatureOptions::max_clearance_m and edge_range_m [m]: 1 m. The work per candidate
/// grows with the square of these ranges (cells searched around the leg); 1 m is more than a
/// leg's length (d + e = 0.67 m for the paper's robot, Table 1) and keeps one candidate below a
/// few milliseconds on a 1 cm map.
inline constexpr double kMaxLegFeatureRangeM = 1.0;
/// Largest LegFeatureOptions::stance_samples: 20 poses, one per centimetre of the 0.20 m stride;
/// the inverse kinematics and clearance work grows linearly with it.
inline constexpr int kMaxStanceSamples = 20;

/// StanceClearance [m] of the leg with its foot on `p_W_foot` (x, y and the foothold's elevation
/// z, world frame): the smallest distance between any thigh or shank capsule of the leg model
/// (LegCapsulesInWorld, bodies 2 and 3) and the obstacle cells of `map` (measured cells higher
/// than p_W_foot.z + options.obstacle_above_foot_m, each the solid column of its square up to its
/// elevation), minus the capsule's radius, over the stance poses (options.stance_travel_m around
/// `pose` at height body_z_W). Exact segment-to-column distances, no sampling. Range
/// [-largest radius, max_clearance_m]: -radius when a capsule's axis touches or enters a
/// column (a deeper penetration is not told apart), max_clearance_m when no obstacle is within
/// it. When some stance pose has no inverse kinematics solution within the limits:
/// -max_clearance_m, lower than any reachable leg gets. Throws UsageError for bad options.
double StanceClearance(const RobotModel& model, const ElevationMap& map, Leg leg,
                       const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_W_foot,
                       const LegFeatureOptions& options = {});

/// ReachMargin [deg] of the leg with its foot on `p_W_foot` over the stance poses: the smallest
/// distance min(q - min, max - q) of any joint angle q of the inverse kinematics solution
/// (LegIkWorld, each pose starting from the previous pose's solution, as the leg check) to its
/// limits (JointRanges). Positive: inside the limits at every pose. When a pose has exact
/// solutions but none within the limits: the largest (negative) margin among them, floored at
/// options.unreachable_margin_deg; when it has none at all (out of reach, too close, singular):
/// options.unreachable_margin_deg. Throws UsageError for bad options.
double ReachMargin(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W,
                   const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options = {});

/// EdgeDistanceAhead [m]: the distance along the walking direction D of `pose` from the foothold
/// `p_W_foot` to the nearest measured cell ahead of it (its centre ahead along D) within the
/// corridor of the foot's width (cell centres within model.foot_radius of the line through the
/// foothold along D) whose elevation differs from p_W_foot.z by more than options.edge_step_m:
/// the nearest edge (a drop) or riser. Measured to the nearest point of the cell's square (its
/// centre's distance along D minus the square's half extent along D), at least 0. Range [0,
/// edge_range_m]; edge_range_m when there is no such cell within it (unmeasured cells are not
/// edges). Throws UsageError for bad options.
double EdgeDistanceAhead(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                         const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options = {});

/// The next support triangle of a candidate (NextSupportTriangle).
struct SupportTriangleFeature {
  /// Area of the triangle [m^2], >= 0.
  double area_m2{0.0};
  /// Signed distance of the body centre's ground projection to the triangle's boundary [m]:
  /// positive inside (the distance to the nearest edge), negative outside (minus the distance to
  /// the triangle), 0 on an edge.
  double com_margin_m{0.0};
};

/// NextSupportTriangle of candidate `p_W_candidate` for `leg`: the triangle that holds the robot
/// while the next leg of options.gait_sequence swings, i.e. the candidate and the feet of the two
/// legs that are neither `leg` nor the next one (the synthetic expert's rule 8, kNextSwing), with
/// `p_W_feet` the four feet in kAllLegs order (the entry of `leg` is not used) [m], and the
/// margin of the body centre `p_W_center` [m] inside it. Throws UsageError for bad options.
SupportTriangleFeature NextSupportTriangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
                                       const std::array<Eigen::Vector2d, 4>& p_W_feet,
                                       const Eigen::Vector2d& p_W_center,
                                       const LegFeatureOptions& options = {});

/// The leg and stance features of one candidate.
struct LegFeatures {
  double stance_clearance_m{0.0};     ///< StanceClearance [m].
  double reach_margin_deg{0.0};       ///< ReachMargin [deg].
  bool reachable{false};              ///< Inverse kinematics within the limits at every pose.
  double edge_distance_ahead_m{0.0};  ///< EdgeDistanceAhead [m].
  SupportTriangleFeature support;     ///< NextSupportTriangle (body centre: pose.p_W_center).
};

/// All leg and stance features of `leg` for every candidate foot point of `candidates` (x, y and
/// elevation z, world frame, e.g. CandidateFootPoint), one LegFeatures per candidate in order,
/// each equal to the single functions above (the support triangle with the body centre
/// pose.p_W_center and the other feet `p_W_feet`, kAllLegs order). Validates the options once,
/// builds the stance poses once and solves the stance inverse kinematics once per candidate and
/// pose for both StanceClearance and ReachMargin. Throws UsageError for bad options.
std::vector<LegFeatures> ComputeLegFeatures(const RobotModel& model, const ElevationMap& map,
                                            Leg leg, const BodyPose2& pose, double body_z_W,
                                            const std::array<Eigen::Vector2d, 4>& p_W_feet,
                                            const std::vector<Eigen::Vector3d>& candidates,
                                            const LegFeatureOptions& options = {});

}  // namespace foothold
