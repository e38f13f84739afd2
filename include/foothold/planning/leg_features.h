#pragma once
/// @file
/// Leg and stance features of a candidate foothold (docs/FEATURES.md, "Leg and stance features
/// (for the extended set)"): what the leg does while it stands on the candidate, which the 11
/// terrain and position features of the paper cannot see. Each feature is one function with its
/// unit; ComputeLegFeatures evaluates all of them for many candidates of one leg and shares the
/// stance poses and the stance inverse kinematics between them. Not from the paper (ours).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/planning/feature_set.h"
#include "foothold/planning/leg_check.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/robot_model.h"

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
  /// Shank points within this distance of the foot sphere's centre are not checked [m]: the leg
  /// ends in the foot that is meant to touch the ground; an obstacle right next to the foot is
  /// what the terrain features (and the expert's rules 4 and 5) judge. 0.10 m: see
  /// docs/EXPERT.md, rule 3 (the same measure).
  double shank_unchecked_m{0.10};
  /// Spacing of the points checked along every thigh and shank capsule [m]: one cell at 1 cm.
  double sample_step_m{0.01};
  /// StanceClearance's cap [m]: a leg this far above everything under it gets exactly this
  /// value, and the value is floored at -max_clearance_m. 0.02 m, the clearance the leg check
  /// asks for (LegCheckOptions::clearance_m): a linear cost should prefer a leg clear of the
  /// terrain to one that comes too close, not a leg 15 cm clear to one 10 cm clear; the feature
  /// is minus the shortfall below that margin, and constant beyond it.
  double max_clearance_m{LegCheckOptions{}.clearance_m};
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
  /// ComputeRegionLegFeatures: the stance features (StanceClearance, ReachMargin) are computed
  /// exactly at the map cells whose indices i and j are both multiples of this stride (the
  /// lattice) and interpolated bilinearly between the four lattice cells around any other
  /// candidate whose elevations lie within lattice_max_dz_m of the candidate's; elsewhere
  /// (near an edge, at the map's border) exactly. 1: exact everywhere. 2: a quarter of the work.
  int lattice_stride{2};
  /// See lattice_stride [m]: 0.01 m, half the leg check's 2 cm support tolerance, so the four
  /// lattice cells stand on the same surface as the candidate.
  double lattice_max_dz_m{0.01};
  /// A candidate is interpolated only when its four lattice cells are all reachable and their
  /// StanceClearance values lie within this spread [m] (and their ReachMargin values within
  /// lattice_max_margin_spread_deg); otherwise it is computed exactly. 0.005 m: an eighth of
  /// the clearance's range, half a 1 cm cell.
  double lattice_max_clearance_spread_m{0.005};
  /// See lattice_max_clearance_spread_m [deg]: 2 deg.
  double lattice_max_margin_spread_deg{5.0};

  /// Throws UsageError naming the bad option: a length negative or not finite, max_clearance_m
  /// or edge_range_m not in (0, kMaxLegFeatureRangeM], sample_step_m not in [0.001, 1] m,
  /// stance_samples not in [1, kMaxStanceSamples], lattice_stride not in [1,
  /// kMaxLatticeStride], unreachable_margin_deg not negative, or a gait sequence that is not a
  /// permutation of the four legs.
  void Validate() const;
};

/// Largest LegFeatureOptions::lattice_stride: 10 cells (10 cm at 1 cm, twice the paper's larger
/// feature radius); coarser lattices cannot follow the leg's geometry.
inline constexpr int kMaxLatticeStride = 10;

/// Largest LegFeatureOptions::max_clearance_m and edge_range_m [m]: 1 m. The work per candidate
/// grows with the square of these ranges (cells searched around the leg); 1 m is more than a
/// leg's length (d + e = 0.67 m for the paper's robot, Table 1) and keeps one candidate below a
/// few milliseconds on a 1 cm map.
inline constexpr double kMaxLegFeatureRangeM = 1.0;
/// Largest LegFeatureOptions::stance_samples: 20 poses, one per centimetre of the 0.20 m stride;
/// the inverse kinematics and clearance work grows linearly with it.
inline constexpr int kMaxStanceSamples = 20;

/// The highest measured elevation within `radius_m` (a CellDisk of cell centres) of every cell
/// of a box of map cells: what a leg capsule of that radius passing over the cell can touch.
/// Built once (per map for the expert, per leg and selection for ComputeLegFeatures).
class LegHeightGrid {
 public:
  /// The grid over the whole map.
  LegHeightGrid(const ElevationMap& map, double radius_m);
  /// The grid over the map cells of the world box lo..hi (clipped to the map).
  LegHeightGrid(const ElevationMap& map, double radius_m, const Eigen::Vector2d& p_W_lo,
                const Eigen::Vector2d& p_W_hi);
  /// The highest measured elevation within the radius of the cell under `p_W` [m]; NaN when no
  /// cell within it is measured, or the cell lies outside the box or the map.
  double at(const Eigen::Vector2d& p_W) const {
    const double u = (p_W.x() - grid_.origin.x()) * inv_resolution_;
    const double v = (p_W.y() - grid_.origin.y()) * inv_resolution_;
    // Outside the box (NaN coordinates included): NaN.
    if (!(u >= i0_ && v >= j0_ && u < i0_ + cols_ && v < j0_ + rows_)) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return height_[static_cast<std::size_t>(static_cast<int>(v) - j0_) * cols_ +
                   static_cast<std::size_t>(static_cast<int>(u) - i0_)];
  }
  double radius_m() const { return radius_m_; }
  /// The highest height of the grid [m]; -inf when nothing is measured.
  double max_height() const { return max_height_; }

 private:
  void Build(const ElevationMap& map, CellIndex lo, CellIndex hi);
  GridGeometry grid_;
  double inv_resolution_{1.0};
  double radius_m_{0.0};
  double max_height_{-std::numeric_limits<double>::infinity()};
  int i0_{0}, j0_{0}, cols_{0}, rows_{0};
  std::vector<double> height_;
};

/// The radius of the LegHeightGrid the leg clearance needs [m]: the largest thigh or shank
/// (body >= 2) capsule radius of the model's legs in their default stance.
double LegClearanceRadius(const RobotModel& model);

/// The clearance of a leg above the terrain under it at one pose or over several.
struct LegClearance {
  /// Smallest p.z - radius - H(p) over the checked points p of the capsules, H the LegHeightGrid
  /// at p, counting only H above the obstacle height [m]; +inf when no point is over an obstacle.
  double clearance_m{std::numeric_limits<double>::infinity()};
  int points{0};   ///< Points checked.
  int unknown{0};  ///< Points over unmeasured ground (NaN in the grid), not judged.
};

/// The one measure of how far a leg passes above the terrain (used by StanceClearance and the
/// synthetic expert's rule 3, docs/EXPERT.md): points every options.sample_step_m along every
/// thigh and shank capsule (body >= 2) of `capsules` (world frame), shank points within
/// options.shank_unchecked_m of the foot sphere centre `p_W_sphere` skipped; an obstacle is a
/// grid height above p_W_foot_z + options.obstacle_above_foot_m. Adds to `out`. Only clearances
/// below `limit_m` matter to the caller: points higher than the grid's highest height plus
/// their radius plus `limit_m` are not looked up (nor counted), so out->clearance_m is exact
/// when below limit_m and otherwise some value >= limit_m.
void MeasureLegClearance(const LegHeightGrid& grid, const std::vector<LegCapsule>& capsules,
                         const Eigen::Vector3d& p_W_sphere, double p_W_foot_z,
                         const LegFeatureOptions& options, double limit_m, LegClearance* out);

/// StanceClearance [m] of the leg with its foot on `p_W_foot` (x, y and the foothold's elevation
/// z, world frame): MeasureLegClearance over the stance poses (options.stance_travel_m around
/// `pose` at height body_z_W; each pose's inverse kinematics started from the previous one's),
/// on a LegHeightGrid of the leg model's largest capsule radius (MaxLegCapsuleRadius): how far
/// the thigh and shank pass above the highest terrain within their radius, the shank's last
/// 10 cm excepted. Clamped to [-max_clearance_m, max_clearance_m]: max_clearance_m when the leg
/// is that high above every obstacle (flat ground included), negative when a capsule dips into
/// the terrain. When some stance pose has no inverse kinematics solution within the limits:
/// -max_clearance_m. Throws UsageError for bad options.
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
/// corridor of the foot's width (cell centres within model.foot_radius_m of the line through the
/// foothold along D) whose elevation differs from p_W_foot.z by more than options.edge_step_m:
/// the nearest edge (a drop) or riser. Measured to the nearest point of the cell's square (its
/// centre's distance along D minus the square's half extent along D), at least 0. Range [0,
/// edge_range_m]; edge_range_m when there is no such cell within it (unmeasured cells are not
/// edges). Throws UsageError for bad options.
double EdgeDistanceAhead(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                         const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options = {});

/// NextSupportTriangle of candidate `p_W_candidate` for `leg`: the triangle that holds the robot
/// while the next leg of options.gait_sequence swings, i.e. the candidate and the feet of the two
/// legs that are neither `leg` nor the next one (the synthetic expert's rule 8, kNextSwing), with
/// `p_W_feet` the four feet in kAllLegs order (the entry of `leg` is not used) [m], and the
/// margin of the body centre `p_W_center` [m] inside it. Throws UsageError for bad options.
SupportTriangleFeature NextSupportTriangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
                                           const PerLeg<Eigen::Vector2d>& p_W_feet,
                                           const Eigen::Vector2d& p_W_center,
                                           const LegFeatureOptions& options = {});

/// All leg and stance features of `leg` for every candidate foot point of `candidates` (x, y and
/// elevation z, world frame, e.g. CandidateFootPoint), one LegFeatures per candidate in order,
/// each equal to the single functions above (the support triangle with the body centre
/// pose.p_W_center and the other feet `p_W_feet`, kAllLegs order). Validates the options once,
/// builds the stance poses once and solves the stance inverse kinematics once per candidate and
/// pose for both StanceClearance and ReachMargin. Throws UsageError for bad options.
std::vector<LegFeatures> ComputeLegFeatures(const RobotModel& model, const ElevationMap& map,
                                            Leg leg, const BodyPose2& pose, double body_z_W,
                                            const PerLeg<Eigen::Vector2d>& p_W_feet,
                                            const std::vector<Eigen::Vector3d>& candidates,
                                            const LegFeatureOptions& options = {});

/// One candidate cell of ComputeRegionLegFeatures.
struct RegionLegCandidate {
  CellIndex cell;            ///< On the map.
  Eigen::Vector3d p_W_foot;  ///< Its centre at its elevation (CandidateFootPoint).
};

/// The leg and stance features of candidate cells of one leg at one body pose, as
/// ComputeLegFeatures gives them but with the stance features (stance_clearance_m,
/// reach_margin_deg, reachable) taken from a lattice (LegFeatureOptions::lattice_stride): exact
/// at lattice cells and at candidates that cannot be interpolated, bilinear between the four
/// lattice cells around a candidate when all four are measured and within lattice_max_dz_m of
/// its elevation (reachable then when all four are). The edge and support features are exact
/// for every candidate. With lattice_stride 1 the result equals ComputeLegFeatures. Throws
/// UsageError for bad options.
std::vector<LegFeatures> ComputeRegionLegFeatures(const RobotModel& model, const ElevationMap& map,
                                                  Leg leg, const BodyPose2& pose, double body_z_W,
                                                  const PerLeg<Eigen::Vector2d>& p_W_feet,
                                                  const std::vector<RegionLegCandidate>& candidates,
                                                  const LegFeatureOptions& options = {});

}  // namespace foothold
