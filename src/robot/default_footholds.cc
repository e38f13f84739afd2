#include "foothold/robot/default_footholds.h"

#include "foothold/robot/urdf_robot.h"

namespace foothold {

Eigen::Vector2d DefaultFootholdOffset(const RobotModel& m, Leg leg) {
  if (m.is_urdf()) return m.urdf->leg(leg).default_foot_xy;  // the stance file's
  // Eq. 4 as read in docs/ROBOT.md, "The default stance": the left pair is d_l apart, the right
  // pair d_r, both b + delta_b out from the body axis.
  const double half_length = 0.5 * (IsLeft(leg) ? m.d_l : m.d_r);
  const double lateral = m.b + m.delta_b;
  return {IsFront(leg) ? half_length : -half_length, IsLeft(leg) ? lateral : -lateral};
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
