#pragma once
/// @file
/// How a robot's legs move: the one interface behind which the paper's closed form (Eq. 1, from
/// a RobotModel's Table 1-2 numbers) and a URDF's joint chains sit. Every RobotModel holds one
/// (RobotModel::kinematics); the free functions of kinematics.h, leg_shapes.h,
/// default_footholds.h and robot_model.h ask it, so nothing in foothold branches on where a robot
/// came from (docs/ARCHITECTURE.md, "One robot model"). A caller never needs this header: it is
/// for a new source of legs (a third kind of robot description), which implements it once.
///
/// Each function takes the model it belongs to: the paper's kinematics read its numbers (a, b,
/// c, d, e, the ranges, d_l, d_r, delta_b, body_height, foot_radius, the capsule radii) at the
/// call, so a RobotModel stays an aggregate whose fields a user may change; a URDF robot's read
/// the model's body_height and foot_radius and keep their chains.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

struct UrdfRobot;

/// The legs of one robot: kinematics, limits, collision shapes and the default stance.
class LegKinematics {
 public:
  virtual ~LegKinematics() = default;

  /// Where the legs come from, for messages: "the paper's kinematics (Eq. 1)" or "the URDF
  /// '<path>'".
  virtual std::string Source() const = 0;

  /// True when the legs are Eq. 1's, so that each has the hip frame H of kinematics.h (the
  /// hip-frame functions FootInHipEq1, SolveLegIkHip, HipToBody, BodyToHip) and all four share
  /// Table 2's ranges.
  virtual bool HasEq1HipFrames() const = 0;

  /// The URDF and stance file the legs were read from (its links, masses and gait keys, for a
  /// simulator that builds the robot from its links); nullptr for legs given by numbers.
  virtual const UrdfRobot* Urdf() const = 0;

  /// Checks the stance the kinematics constrain (the paper's: Eq. 2 lower part and Eq. 3; a
  /// URDF's stance is its stance file's, checked when read). InputError naming the condition.
  virtual void ValidateStance(const RobotModel& m) const = 0;
  /// Conditions that are suspicious but do not stop the model from working
  /// (RobotModel::ValidationWarnings).
  virtual std::vector<std::string> Warnings(const RobotModel& m) const = 0;

  /// Hip of `leg` in B [m] (kinematics.h, HipPositionInBody).
  virtual Eigen::Vector3d HipInBody(const RobotModel& m, Leg leg) const = 0;
  /// Foot point of `leg` in B at q [m] (kinematics.h, FootInBody).
  virtual Eigen::Vector3d FootInBody(const RobotModel& m, Leg leg, const JointAngles& q) const = 0;
  /// Inverse kinematics of a foot point in B (kinematics.h, LegIkBody).
  virtual IkResult FootIkBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B_foot,
                              const std::optional<JointAngles>& reference) const = 0;
  /// The leg's joint points in B at q (kinematics.h, LegSegmentsInBody).
  virtual LegSegments SegmentsInBody(const RobotModel& m, Leg leg, const JointAngles& q) const = 0;

  /// True when the foot link's origin (the point fk reports as `foot_body` and ik takes with
  /// --frame body) is the foot point itself, as in the paper's robot; false for a URDF, whose
  /// foot link's origin is where its author put it.
  virtual bool FootLinkIsFootPoint() const = 0;
  /// What the foot link's origin is called in text: "foot" or "foot link origin".
  virtual std::string FootLinkName() const = 0;
  /// The foot link's origin of `leg` in B at q [m].
  virtual Eigen::Vector3d FootLinkInBody(const RobotModel& m, Leg leg,
                                         const JointAngles& q) const = 0;
  /// Inverse kinematics of the foot link's origin given in B.
  virtual IkResult FootLinkIkBody(const RobotModel& m, Leg leg,
                                  const Eigen::Vector3d& p_B_link) const = 0;
  /// How LegIkBody chooses among solutions without a reference, for text: "first in the order
  /// of kinematics.h" or "nearest the stance's".
  virtual std::string IkChoiceRule() const = 0;

  /// The names of `leg`'s three joints (robot_model.h, JointNames).
  virtual std::array<std::string, 3> JointNames(Leg leg) const = 0;
  /// The ranges of `leg`'s three joints [deg] (robot_model.h, JointRanges).
  virtual std::array<JointRange, 3> JointRanges(const RobotModel& m, Leg leg) const = 0;
  /// The limits' name in text: "the Table 2 limits" or "the URDF's limits".
  virtual std::string LimitsName() const = 0;
  /// True when q is inside `leg`'s limits (robot_model.h, WithinLimits).
  virtual bool WithinLimits(const RobotModel& m, Leg leg, const JointAngles& q) const = 0;
  /// The violated limits of `leg` in one phrase (robot_model.h, DescribeLimitViolations).
  virtual std::string DescribeLimitViolations(const RobotModel& m, Leg leg,
                                              const JointAngles& q) const = 0;

  /// Collision shapes of `leg` at q in B (leg_shapes.h, LegCapsulesInBody).
  virtual std::vector<LegCapsule> CapsulesInBody(const RobotModel& m, Leg leg,
                                                 const JointAngles& q) const = 0;
  /// The largest capsule radius of any leg [m] (leg_shapes.h, MaxLegCapsuleRadius).
  virtual double MaxCapsuleRadius(const RobotModel& m) const = 0;

  /// Default foothold offset of `leg` from O_c [m] (default_footholds.h,
  /// DefaultFootholdOffset).
  virtual Eigen::Vector2d DefaultFootXy(const RobotModel& m, Leg leg) const = 0;

  /// For world-frame feet (x[k], y[k], z[k]) [m] of `leg` with the body at `pose` and height
  /// body_z_W: reach[k] = 1 when LegIkWorld(...).ok() is certainly true, 0 when certainly
  /// false, -1 when only LegIkWorld can tell (kinematics.h, ClassifyReach). One pass over all
  /// the feet: the selection's hot path.
  virtual void ClassifyReach(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                             const Eigen::ArrayXd& x, const Eigen::ArrayXd& y,
                             const Eigen::ArrayXd& z, signed char* reach) const = 0;
};

/// The legs of a robot read from a URDF and its stance file (urdf_robot.h).
std::shared_ptr<const LegKinematics> UrdfLegKinematics(std::shared_ptr<const UrdfRobot> robot);

}  // namespace foothold
