#pragma once
/// @file
/// The trunk's height and attitude over the terrain (docs/SELECTION.md, "The body over the
/// terrain"): the height the selection's reachability test assumes (BodyHeightOverMap), and
/// FitBodyPose, which chooses height, pitch and roll from the terrain under and around the
/// default footholds within the robot's reach (`select --fit-body`).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

struct SelectionOptions;

/// Radius around each default foothold whose ground heights give the body height [m]: 5 cm,
/// the larger PCA radius (Section 4.2).
inline constexpr double kBodyHeightFootRadiusM = 0.05;

/// Median ground height (measured or filled) of the cells within `radius_m` of p [m]; nullopt
/// when none has a height.
std::optional<double> MedianGroundHeight(const ElevationMap& map, const Eigen::Vector2d& p,
                                         double radius_m);

/// The body centre height used for reachability [m]: the mean over the legs of the median ground
/// height (measured or filled) of the cells within kBodyHeightFootRadiusM of the leg's default
/// foothold (Eq. 4), plus the body height, as the walk places the trunk over its stance feet. A
/// leg with no height there is left out; when no leg has one, the mean height under the trunk
/// (2a x 2b). Throws InputError when neither exists (the robot is off the map).
double BodyHeightOverMap(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose);

/// A support plane z = z0 + slope.x u + slope.y v in the heading frame of a body pose (u along
/// its heading D, v to the left, both from the body centre) [m].
struct SupportPlane {
  double z0{0.0};                   ///< Height under the body centre [m].
  Eigen::Vector2d slope{0.0, 0.0};  ///< Rise along D and to the left [m/m].
};

/// The plane through ground points `ground_W` (world frame) in the heading frame of `pose` (its
/// pitch and roll ignored): least squares with 4 or more, exact with 3 (unless collinear: then
/// the least-norm slope), level through their mean with 1 or 2. Precondition: a point (checked).
SupportPlane FitSupportPlane(const BodyPose2& pose, const std::vector<Eigen::Vector3d>& ground_W);

/// A trunk attitude: BodyPose2's pitch and roll [rad].
struct TrunkTilt {
  double pitch_rad{0.0};
  double roll_rad{0.0};
  bool clamped{false};  ///< The plane was steeper than the limit.
};

/// The pitch and roll whose body z axis is the normal of `plane` (pitch = -atan(slope.x), roll =
/// asin(slope.y / sqrt(1 + |slope|^2))), each clamped to +-max_tilt_deg. FitBodyPose tilts the
/// trunk so, and so does the walk's trunk (docs/SIMULATION.md, "The trunk's attitude").
TrunkTilt TiltToSupportPlane(const SupportPlane& plane, double max_tilt_deg);

/// Options of FitBodyPose.
struct BodyFitOptions {
  /// Fit pitch and roll to the support plane; false keeps the trunk level (the walk's trunk).
  bool fit_attitude{true};
  /// Largest |pitch| and |roll| the fit gives [deg]; a steeper plane is clamped (reported).
  double max_tilt_deg{30.0};
  /// Half-range of the height search around the plane's height, as a share of the robot's
  /// body height: 0.5 (the paper's robot: +-0.31 m), the legs' vertical workspace.
  double height_range_share{0.5};
  /// Step of the height search, as a share of the body height: 0.01 (6.2 mm for the paper's).
  double height_step_share{0.01};

  /// InputError naming the option when a value is not finite, max_tilt_deg is not in
  /// [0, kMaxTrunkTiltDeg], height_range_share not in [0, 1] or height_step_share not in
  /// (0, 0.5].
  void Validate() const;
};

/// What FitBodyPose chose, and why.
struct BodyFit {
  BodyPose2 pose;               ///< The body pose: the given centre and heading, fitted tilt.
  double body_z_W{0.0};         ///< The fitted body centre height [m].
  double plane_z_W{0.0};        ///< Height of the support plane under the body centre [m].
  double plane_body_z_W{0.0};   ///< The plane's height plus the body height along its normal [m].
  Eigen::Vector2d slope{0, 0};  ///< The plane's rise along the heading and to the left [m/m].
  bool tilt_clamped{false};     ///< The plane was steeper than max_tilt_deg.
  int legs_on_plane{0};         ///< Legs with ground under their default foothold (0..4).
  PerLeg<std::optional<double>> ground_z_W{};  ///< Median ground under each default foothold.
  PerLeg<int> region_cells{};     ///< Cells with a height in each leg's candidate region.
  PerLeg<int> reachable_cells{};  ///< Of those, the cells the leg reaches at the fitted pose.
  /// The least share of a leg's region cells reachable (reachable / region, 1 when empty).
  double least_reachable_share{0.0};
  std::string summary;  ///< One sentence: what was chosen and from what.
};

/// Fits the trunk to the terrain at planar pose `pose` (centre, heading; its pitch and roll are
/// ignored), in four steps:
/// 1. the ground under each default foothold (Eq. 4): MedianGroundHeight within
///    kBodyHeightFootRadiusM;
/// 2. the support plane through those heights (least squares with 4 legs, exact with 3; level
///    through their mean with fewer), its pitch and roll (clamped to max_tilt_deg);
/// 3. the body centre the robot's body height above the plane along its normal;
/// 4. the height, searched around it (height_range_share, height_step_share), at which the leg
///    that reaches the smallest share of its candidate region (SelectionOptions' rectangle or
///    line, cells with a height) reaches the most; of equal heights, the nearest to step 3's.
/// Throws InputError when the robot is off the map (as BodyHeightOverMap) or an option is bad.
BodyFit FitBodyPose(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                    const SelectionOptions& selection, const BodyFitOptions& options = {});

}  // namespace foothold
