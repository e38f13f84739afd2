#pragma once
/// @file
/// The kinematic check of a foothold against the elevation map (docs/LEG_CHECK.md): the ground
/// under the foot must be level and mapped, and at every body pose of the stance the leg with
/// its foot on the foothold must be reachable within Table 2 and its thigh and shank capsules
/// must keep a clearance from the mapped terrain. Needs only the robot model and the map; the
/// height statistics of map neighbourhoods it is built on are here too.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

// ---------------------------------------------------------------------------------------------
// Height statistics of map neighbourhoods.

/// Heights of the valid cells whose centres lie within a horizontal distance of a point or a
/// segment.
struct MapHeightStats {
  int cells{0};        ///< Cells of the neighbourhood on the grid.
  int valid{0};        ///< Of those, mapped (Eq. 11).
  double min_z{0.0};   ///< Lowest mapped elevation [m] (0 when valid == 0).
  double max_z{0.0};   ///< Highest mapped elevation [m] (0 when valid == 0).
  double mean_z{0.0};  ///< Mean mapped elevation [m] (0 when valid == 0).
  /// Fraction of the neighbourhood that is mapped (0 when it has no cell).
  double valid_fraction() const { return cells > 0 ? static_cast<double>(valid) / cells : 0.0; }
};

/// Stats of the cells whose centres lie within `radius_m` of `p_W` [m] (at least the cell under
/// it, when `p_W` is on the grid). With `spread_sigmas` > 0, min_z and max_z are the least of
/// each cell's height minus and the greatest plus that many standard deviations of its points'
/// heights (LegCheckOptions::support_spread_sigmas); mean_z stays the cells' mean.
MapHeightStats HeightsInDisc(const ElevationMap& map, const Eigen::Vector2d& p_W, double radius_m,
                             double spread_sigmas = 0.0);

/// Stats of the cells whose centres lie within `radius_m` of the segment a_W-b_W [m] (at least
/// the cell under a_W, when it is on the grid).
MapHeightStats HeightsAlongSegment(const ElevationMap& map, const Eigen::Vector2d& a_W,
                                   const Eigen::Vector2d& b_W, double radius_m);

// ---------------------------------------------------------------------------------------------
// The leg check.

/// Parameters of the leg check. Not from the paper (ours, docs/LEG_CHECK.md).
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
  /// ... and at least this fraction of them must be mapped (in [0, 1]).
  double support_min_mapped{0.6};
  /// ... with each cell's height taken as the mean of its points minus (for a drop) and plus
  /// (for a rise) this many standard deviations of their heights (>= 0; 0: the mean, Eq. 10). A
  /// cell of mixed pixels, points smeared between an edge and the ground behind it, has a spread
  /// that a surface the camera measures has not (docs/LEG_CHECK.md, "The spread of a cell").
  double support_spread_sigmas{0.0};
  /// Spacing of the sample points along the thigh and shank axes [m].
  double sample_spacing_m{0.02};

  /// Throws InputError naming the bad option when a length is negative or not finite, the
  /// spacing is not positive, or support_min_mapped lies outside [0, 1].
  void Validate() const;
};

/// The default options for `model`'s foot: the support lengths (support_margin_m and
/// support_tolerance_m) are given for the paper robot's 3 cm foot (RobotModel{}.foot_radius_m) and
/// scale with the foot's radius, so the support disc and the largest rise or drop in it are the
/// same in foot radii for every robot: the contact of a sphere with an edge, and the angle of its
/// normal that makes a foot rest on that edge (FailureThresholds::edge_normal_tilt_deg), are the
/// same at every size. The leg's clearances and the sample spacing stay the defaults. The
/// paper's robot and any robot with a 3 cm foot get LegCheckOptions{} exactly. Throws
/// InputError when the model's foot radius is not a positive number.
LegCheckOptions LegCheckOptionsForFoot(const RobotModel& model);

/// LegCheckOptions::support_spread_sigmas of `walk --support-spread on`: two standard
/// deviations, about 95 % of a normal spread.
inline constexpr double kSupportSpreadSigmasOn = 2.0;

/// A body pose at which a leg must clear the terrain with its foot on the candidate foothold.
struct CheckPose {
  BodyPose2 pose;        ///< Planar pose of the level body in W.
  double body_z_W{0.0};  ///< Height of the body centre [m].
};

/// Why a candidate failed the check.
enum class LegCheckFailure : std::uint8_t {
  kNone = 0,         ///< It passed.
  kSupport = 1,      ///< The ground under the foot is not level or not mapped enough.
  kUnreachable = 2,  ///< No inverse kinematics within Table 2's limits at some pose.
  kThigh = 3,        ///< A capsule above the knee (rod, hip, thigh) comes closer than clearance_m.
  kShank = 4,        ///< A capsule of the shank comes closer than clearance_m to an obstacle.
  kExtra = 5,        ///< Not set by CheckLegAgainstMap: a caller's own further check said no.
};

/// The names of the LegCheckFailure values, one per value, in the order messages list them.
inline constexpr EnumNameTable<LegCheckFailure, 6> kLegCheckFailureNames{
    {{LegCheckFailure::kNone, "none"},
     {LegCheckFailure::kSupport, "support"},
     {LegCheckFailure::kUnreachable, "unreachable"},
     {LegCheckFailure::kThigh, "thigh"},
     {LegCheckFailure::kShank, "shank"},
     {LegCheckFailure::kExtra, "extra"}}};

/// "none", "support", "unreachable", "thigh", "shank" or "extra".
std::string_view LegCheckFailureName(LegCheckFailure failure);

/// The outcome of the leg check of one candidate.
struct LegCheckResult {
  bool ok{false};
  /// Smallest clearance found between a leg segment and an obstacle cell [m] over the poses
  /// checked (+inf when no obstacle cell is near the leg). When the check stopped at a failing
  /// pose, the poses after it were not checked.
  double min_clearance_m{0.0};
  /// Empty when ok; otherwise why the candidate was rejected, e.g. "support: a drop of 0.094 m
  /// under the foot" or "shank clearance -0.013 m at pose 2".
  std::string reason;
  /// True when the support and reach were fine and only the clearance fell short.
  bool clearance_only{false};
  LegCheckFailure failure{LegCheckFailure::kNone};  ///< kNone exactly when ok.
};

/// Checks a foothold for `leg` against the map: the ground under the foot must be level and
/// mapped (support), and at every pose of `poses`, in order, the leg with its foot on `p_W_foot`
/// (z: the foothold's elevation [m]) must be reachable within Table 2 (the inverse kinematics of
/// each pose starts from the previous pose's solution) and every capsule of the leg model
/// (LegCapsulesInWorld: the robot's own radii) must keep options.clearance_m from every obstacle
/// cell; the shank's failures are kShank, every other link's kThigh. Stops at the first failure.
/// Throws InputError for bad options.
LegCheckResult CheckLegAgainstMap(const RobotModel& model, const ElevationMap& map, Leg leg,
                                  const Eigen::Vector3d& p_W_foot,
                                  const std::vector<CheckPose>& poses,
                                  const LegCheckOptions& options);

}  // namespace foothold
