#include <algorithm>
#include <array>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/urdf_robot.h"

// The legs of a robot read from a URDF: its joint chains (serial_leg.h) to the foot spheres'
// centres, the foot point foot_radius below the centre along body z (docs/ROBOT.md, "URDF
// robots"), the stance file's default footholds and the URDF's collision shapes.

namespace foothold {
namespace {

class UrdfLegs final : public LegKinematics {
 public:
  explicit UrdfLegs(std::shared_ptr<const UrdfRobot> robot) : robot_(std::move(robot)) {}

  std::string Source() const override { return "the URDF '" + robot_->urdf_path + "'"; }
  bool HasEq1HipFrames() const override { return false; }
  const UrdfRobot* Urdf() const override { return robot_.get(); }

  // The stance is the stance file's, checked when it was read.
  void ValidateStance(const RobotModel&) const override {}
  std::vector<std::string> Warnings(const RobotModel&) const override { return robot_->warnings; }

  Eigen::Vector3d HipInBody(const RobotModel&, Leg leg) const override {
    return Chain(leg).joints()[0].point_B;
  }

  Eigen::Vector3d FootInBody(const RobotModel& m, Leg leg, const JointAngles& q) const override {
    return Chain(leg).Foot(q) - Eigen::Vector3d(0.0, 0.0, m.foot_radius_m);
  }

  IkResult FootIkBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B_foot,
                      const std::optional<JointAngles>& reference) const override {
    return Chain(leg).SolveIk(SphereCentreAbove(m, p_B_foot), reference);
  }

  LegSegments SegmentsInBody(const RobotModel& m, Leg leg, const JointAngles& q) const override {
    const auto p = Chain(leg).Points(q);
    return LegSegments{p[0], p[1], p[2], FootInBody(m, leg, q)};
  }

  bool FootLinkIsFootPoint() const override { return false; }
  std::string FootLinkName() const override { return "foot link origin"; }
  Eigen::Vector3d FootLinkInBody(const RobotModel&, Leg leg, const JointAngles& q) const override {
    return robot_->leg(leg).link_chain.Foot(q);
  }
  IkResult FootLinkIkBody(const RobotModel&, Leg leg,
                          const Eigen::Vector3d& p_B_link) const override {
    return robot_->leg(leg).link_chain.SolveIk(p_B_link);
  }
  std::string IkChoiceRule() const override { return "nearest the stance's"; }

  std::array<std::string, 3> JointNames(Leg leg) const override {
    const auto& j = Chain(leg).joints();
    return {j[0].name, j[1].name, j[2].name};
  }
  std::array<JointRange, 3> JointRanges(const RobotModel&, Leg leg) const override {
    const auto& j = Chain(leg).joints();
    return {j[0].range_deg, j[1].range_deg, j[2].range_deg};
  }
  std::string LimitsName() const override { return "the URDF's limits"; }
  bool WithinLimits(const RobotModel&, Leg leg, const JointAngles& q) const override {
    return Chain(leg).WithinLimits(q);
  }
  std::string DescribeLimitViolations(const RobotModel&, Leg leg,
                                      const JointAngles& q) const override {
    return Chain(leg).DescribeLimitViolations(q);
  }

  // The URDF's shapes, given at zero joint angles, moved with their links.
  std::vector<LegCapsule> CapsulesInBody(const RobotModel&, Leg leg,
                                         const JointAngles& q) const override {
    const UrdfLeg& l = robot_->leg(leg);
    std::vector<LegCapsule> out = l.shapes;
    const std::array<Eigen::Isometry3d, 4> poses = l.chain.BodyPoses(q);
    for (LegCapsule& c : out) {
      FOOTHOLD_CHECK(c.body >= 0 && c.body <= 3, "body index " << c.body << " outside 0..3");
      const Eigen::Isometry3d& t = poses[static_cast<std::size_t>(c.body)];
      c.a_B = t * c.a_B;
      c.b_B = t * c.b_B;
    }
    return out;
  }
  double MaxCapsuleRadius(const RobotModel&) const override {
    double r = 0.0;
    for (Leg leg : kAllLegs) {
      for (const LegCapsule& c : robot_->leg(leg).shapes) r = std::max(r, c.radius_m);
    }
    return r;
  }

  Eigen::Vector2d DefaultFootXy(const RobotModel&, Leg leg) const override {
    return robot_->leg(leg).default_foot_xy;  // the stance file's
  }

  // The exact verdict of LegIkWorld for every foot, by the leg's allocation-free closed form
  // (SerialLeg::Reachable, the arithmetic of its SolveIk).
  void ClassifyReach(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                     const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& z,
                     signed char* reach) const override {
    const SerialLeg& chain = Chain(leg);
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      const Eigen::Vector3d p_B = WorldToBody(pose, body_z_W, Eigen::Vector3d(x[k], y[k], z[k]));
      reach[k] = chain.Reachable(SphereCentreAbove(m, p_B)) ? 1 : 0;
    }
  }

 private:
  // The leg to the centre of its foot sphere.
  const SerialLeg& Chain(Leg leg) const { return robot_->leg(leg).chain; }

  // A URDF leg places the centre of its foot sphere; the foot point of foothold (Eq. 1's) is
  // the sphere's lowest point with the body level, foot_radius below the centre along body z.
  static Eigen::Vector3d SphereCentreAbove(const RobotModel& m, const Eigen::Vector3d& p_B) {
    return p_B + Eigen::Vector3d(0.0, 0.0, m.foot_radius_m);
  }

  std::shared_ptr<const UrdfRobot> robot_;
};

}  // namespace

std::shared_ptr<const LegKinematics> UrdfLegKinematics(std::shared_ptr<const UrdfRobot> robot) {
  FOOTHOLD_CHECK(robot != nullptr, "UrdfLegKinematics without a robot");
  return std::make_shared<const UrdfLegs>(std::move(robot));
}

}  // namespace foothold
