#include "foothold/robot/leg_shapes.h"

#include <algorithm>

#include "foothold/robot/kinematics.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold {

Eigen::Vector3d FootSphereCentreInBody(const RobotModel& model, Leg leg, const JointAngles& q) {
  return FootInBody(model, leg, q) + Eigen::Vector3d(0.0, 0.0, model.foot_radius);
}

std::vector<LegCapsule> LegCapsulesInBody(const RobotModel& model, Leg leg, const JointAngles& q) {
  if (!model.is_urdf()) {
    const LegSegments seg = LegSegmentsInBody(model, leg, q);
    return {LegCapsule{1, seg.hip, seg.link_c_end, model.rod_radius, "rod"},
            LegCapsule{2, seg.link_c_end, seg.knee, model.thigh_radius, "thigh"},
            LegCapsule{3, seg.knee, FootSphereCentreInBody(model, leg, q), model.shank_radius,
                       "shank"}};
  }
  const UrdfLeg& l = model.urdf->leg(leg);
  std::vector<LegCapsule> out = l.shapes;
  for (LegCapsule& c : out) {
    const Eigen::Isometry3d t = l.chain.BodyPose(q, c.body);
    c.a_B = t * c.a_B;
    c.b_B = t * c.b_B;
  }
  return out;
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
  if (!model.is_urdf()) return std::max({model.rod_radius, model.thigh_radius, model.shank_radius});
  double r = 0.0;
  for (Leg leg : kAllLegs) {
    for (const LegCapsule& c : model.urdf->leg(leg).shapes) r = std::max(r, c.radius_m);
  }
  return r;
}

}  // namespace foothold
