#include "foothold/robot/leg_shapes.h"

#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"

namespace foothold {

Eigen::Vector3d FootSphereCentreInBody(const RobotModel& model, Leg leg, const JointAngles& q) {
  return FootInBody(model, leg, q) + Eigen::Vector3d(0.0, 0.0, model.foot_radius_m);
}

std::vector<LegCapsule> LegCapsulesInBody(const RobotModel& model, Leg leg, const JointAngles& q) {
  return model.kinematics->CapsulesInBody(model, leg, q);
}

std::vector<LegCapsule> LegCapsulesInWorld(const RobotModel& model, Leg leg, const BodyPose2& pose,
                                           double body_z_W, const JointAngles& q) {
  std::vector<LegCapsule> out = LegCapsulesInBody(model, leg, q);
  for (LegCapsule& c : out) {
    c.a_B = BodyToWorld(pose, body_z_W, c.a_B);
    c.b_B = BodyToWorld(pose, body_z_W, c.b_B);
  }
  return out;
}

double MaxLegCapsuleRadius(const RobotModel& model) {
  return model.kinematics->MaxCapsuleRadius(model);
}

}  // namespace foothold
