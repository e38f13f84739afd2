#include "foothold/robot/default_footholds.h"

#include "foothold/robot/leg_kinematics.h"

namespace foothold {

Eigen::Vector2d DefaultFootholdOffset(const RobotModel& m, Leg leg) {
  return m.kinematics->DefaultFootXy(m, leg);
}

Eigen::Vector2d DefaultFoothold(const RobotModel& m, const BodyPose2& pose, Leg leg) {
  return pose.p_W_center + Rotation2d(pose.heading_rad) * DefaultFootholdOffset(m, leg);  // Eq. 5
}

std::array<Eigen::Vector2d, 4> DefaultFootholds(const RobotModel& m, const BodyPose2& pose) {
  std::array<Eigen::Vector2d, 4> out;
  for (Leg leg : kAllLegs) out[LegIndex(leg)] = DefaultFoothold(m, pose, leg);
  return out;
}

}  // namespace foothold
