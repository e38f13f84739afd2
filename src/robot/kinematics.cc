#include "foothold/robot/kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/leg_kinematics.h"

namespace foothold {

Eigen::Isometry3d DhTransform(const DhRow& row) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(row.theta_rad, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0.0, 0.0, row.d_m));
  t.translate(Eigen::Vector3d(row.a_m, 0.0, 0.0));
  t.rotate(Eigen::AngleAxisd(row.alpha_rad, Eigen::Vector3d::UnitX()));
  return t;
}

std::array<DhRow, 4> PaperDhTable(const RobotModel& m, const JointAngles& q) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  // Table 3, rows 1-4: (a_i, d_i, theta_i, alpha_i).
  return {DhRow{-m.b, 0.0, 0.0, kHalfPi}, DhRow{-m.c, -m.a, kHalfPi + q.alpha_rad, kHalfPi},
          DhRow{-m.d, 0.0, -kHalfPi + q.beta_rad, 0.0},
          DhRow{-m.e, 0.0, std::numbers::pi - q.gamma_rad, 0.0}};
}

std::vector<Eigen::Vector3d> DhFrameOrigins(const std::vector<DhRow>& rows) {
  std::vector<Eigen::Vector3d> origins;
  origins.reserve(rows.size());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const DhRow& row : rows) {
    t = t * DhTransform(row);
    origins.push_back(t.translation());
  }
  return origins;
}

Eigen::Vector3d RightBackFootDh(const RobotModel& model, const JointAngles& q) {
  const auto table = PaperDhTable(model, q);
  return DhFrameOrigins({table.begin(), table.end()}).back();
}

Eigen::Vector3d DhBodyToBody(const Eigen::Vector3d& p_0) {
  return {-p_0.y(), p_0.x(), p_0.z()};
}

Eigen::Vector3d HipPositionInBody(const RobotModel& m, Leg leg) {
  return m.kinematics->HipInBody(m, leg);
}

Eigen::Vector3d FootInBody(const RobotModel& m, Leg leg, const JointAngles& q) {
  return m.kinematics->FootInBody(m, leg, q);
}

IkResult LegIkBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B_foot,
                   const std::optional<JointAngles>& reference) {
  return m.kinematics->FootIkBody(m, leg, p_B_foot, reference);
}

LegSegments LegSegmentsInBody(const RobotModel& m, Leg leg, const JointAngles& q) {
  return m.kinematics->SegmentsInBody(m, leg, q);
}

Eigen::Vector3d FootLinkInBody(const RobotModel& m, Leg leg, const JointAngles& q) {
  return m.kinematics->FootLinkInBody(m, leg, q);
}

IkResult FootLinkIkBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B_link) {
  return m.kinematics->FootLinkIkBody(m, leg, p_B_link);
}

void ClassifyReach(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                   const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& z,
                   signed char* reach) {
  m.kinematics->ClassifyReach(m, leg, pose, body_z_W, x, y, z, reach);
}

Eigen::Vector3d BodyToWorld(const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_B) {
  const Eigen::Vector3d origin(pose.p_W_center.x(), pose.p_W_center.y(), body_z_W);
  if (!pose.level()) return origin + pose.Rotation() * p_B;
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  return {pose.p_W_center.x() + c * p_B.x() - s * p_B.y(),
          pose.p_W_center.y() + s * p_B.x() + c * p_B.y(), body_z_W + p_B.z()};
}

Eigen::Vector3d WorldToBody(const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_W) {
  if (!pose.level()) {
    const Eigen::Vector3d origin(pose.p_W_center.x(), pose.p_W_center.y(), body_z_W);
    return pose.Rotation().transpose() * (p_W - origin);
  }
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const double dx = p_W.x() - pose.p_W_center.x(), dy = p_W.y() - pose.p_W_center.y();
  return {c * dx + s * dy, -s * dx + c * dy, p_W.z() - body_z_W};
}

Eigen::Vector3d HipPositionInWorld(const RobotModel& m, Leg leg, const BodyPose2& pose,
                                   double body_z_W) {
  return BodyToWorld(pose, body_z_W, HipPositionInBody(m, leg));
}

Eigen::Vector3d FootInWorld(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                            const JointAngles& q) {
  return BodyToWorld(pose, body_z_W, FootInBody(m, leg, q));
}

IkResult LegIkWorld(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                    const Eigen::Vector3d& p_W_foot, const std::optional<JointAngles>& reference) {
  return LegIkBody(m, leg, WorldToBody(pose, body_z_W, p_W_foot), reference);
}

LegSegments LegSegmentsInWorld(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                               const JointAngles& q) {
  const LegSegments b = LegSegmentsInBody(m, leg, q);
  return LegSegments{BodyToWorld(pose, body_z_W, b.hip), BodyToWorld(pose, body_z_W, b.link_c_end),
                     BodyToWorld(pose, body_z_W, b.knee), BodyToWorld(pose, body_z_W, b.foot)};
}

Eigen::Vector3d DefaultFootInBody(const RobotModel& m, Leg leg) {
  const Eigen::Vector2d xy = DefaultFootholdOffset(m, leg);
  return {xy.x(), xy.y(), -m.body_height_m};
}

IkResult DefaultStanceIk(const RobotModel& m, Leg leg) {
  return LegIkBody(m, leg, DefaultFootInBody(m, leg));
}

}  // namespace foothold
