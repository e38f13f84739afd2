#pragma once
/// @file
/// The one leg model (docs/ROBOT.md, "The leg model"): the collision shapes of a leg's links as
/// capsules and spheres, which the leg check, the synthetic expert's rule 3, the label page and
/// the simulated robot all use, and the foot sphere's centre.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// A collision shape of a leg: a capsule around the segment a-b with radius `radius_m` (a sphere
/// when a == b). In a URDF robot's table (UrdfLeg::shapes) given at zero joint angles in the
/// body frame B; from LegCapsulesInBody / InWorld at the joint angles asked for.
struct LegCapsule {
  int body{3};                         ///< The link it moves with: 1 hip, 2 thigh, 3 shank/foot.
  Eigen::Vector3d a_B{0.0, 0.0, 0.0};  ///< One end of the segment [m].
  Eigen::Vector3d b_B{0.0, 0.0, 0.0};  ///< The other end [m].
  double radius_m{0.0};                ///< Radius [m].
  std::string link;                    ///< The URDF link, or "rod", "thigh", "shank" of Eq. 1.

  /// True for a sphere (both ends at one point).
  bool is_sphere() const { return a_B == b_B; }
};

/// The collision shapes of `leg` at joint angles q in the body frame B (a_B, b_B moved), the
/// foot sphere left out (FootSphereCentreInBody, RobotModel::foot_radius_m). The paper's
/// kinematics: the rod c (hip -> hip joint, rod_radius, body 1), the thigh (hip joint -> knee,
/// thigh_radius, body 2) and the shank (knee -> foot sphere centre, shank_radius, body 3). A URDF
/// robot: its leg links' spheres, cylinders (as capsules) and boxes (as bounding capsules).
std::vector<LegCapsule> LegCapsulesInBody(const RobotModel& model, Leg leg, const JointAngles& q);

/// As LegCapsulesInBody, the ends in the world frame W (BodyToWorld).
std::vector<LegCapsule> LegCapsulesInWorld(const RobotModel& model, Leg leg, const BodyPose2& pose,
                                           double body_z_W, const JointAngles& q);

/// The centre of `leg`'s foot sphere in B at q: foot_radius above the foot point (FootInBody)
/// along body z [m].
Eigen::Vector3d FootSphereCentreInBody(const RobotModel& model, Leg leg, const JointAngles& q);

/// The largest capsule radius of any leg of the model [m].
double MaxLegCapsuleRadius(const RobotModel& model);

}  // namespace foothold
