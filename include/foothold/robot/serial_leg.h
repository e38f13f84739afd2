#pragma once
/// @file
/// Kinematics of one leg of three revolute joints, read from a robot description (docs/ROBOT.md,
/// "URDF robots"): forward kinematics of every link, the Jacobian, and inverse kinematics within
/// the joint limits, closed form for the abduction-hip-knee type and numeric otherwise.
///
/// The leg is stored as a product of exponentials in the body frame B (the URDF root link's
/// frame): at zero joint angles joint k passes through point c_k with unit axis a_k, and the
/// foot link's origin is f. At joint angles q, body k (the links that move with joint k) is
/// placed by T_k(q) = E_1(q_1) ... E_k(q_k), where E_k(t) turns by t about the line (c_k, a_k),
/// and the foot link's origin is T_3(q) f. Any chain of revolute joints with fixed joints and
/// rotated origins between them reduces to this form.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "foothold/robot/kinematics.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// One revolute joint of a leg at zero joint angles, in the body frame B.
struct LegJoint {
  std::string name;                        ///< The URDF joint's name.
  Eigen::Vector3d point_B{0.0, 0.0, 0.0};  ///< A point on the axis: the joint frame's origin [m].
  Eigen::Vector3d axis_B{1.0, 0.0, 0.0};   ///< Unit axis, right-hand rule for positive angles.
  JointRange range_deg{-180.0, 180.0};     ///< Limits [deg] (URDF lower, upper in radians).
  bool continuous{false};                  ///< A URDF `continuous` joint: no limits.
  /// The URDF limit's `effort`, the joint's largest torque [N m]; 0 when the URDF gives none.
  double effort_Nm{0.0};
};

/// A leg of three revolute joints from the trunk to the foot (joint order from the trunk:
/// q = (alpha_rad, beta_rad, gamma_rad) of JointAngles).
class SerialLeg {
 public:
  /// Builds the leg. `nominal` is the stance configuration the inverse kinematics keeps its
  /// branch near (the knee direction). Throws InputError, naming `what`, when an axis is not a
  /// unit vector, a joint range (not continuous) breaks IsValidJointRange with
  /// kMaxUrdfJointAngleDeg, two consecutive joints turn about one line or the foot lies on the
  /// last joint's axis (1 mm).
  SerialLeg(std::array<LegJoint, 3> joints, const Eigen::Vector3d& foot_B, const std::string& what);

  /// The joints, from the trunk.
  const std::array<LegJoint, 3>& joints() const { return joints_; }
  /// The foot link's origin at zero joint angles, in B [m].
  const Eigen::Vector3d& foot_at_zero_B() const { return foot_B_; }

  /// True when the closed form applies: joints 2 and 3 parallel (to 1e-9) and joint 1 not
  /// parallel to them (the abduction-hip-knee type of the paper's robot, Go1 and ANYmal C).
  bool closed_form() const { return closed_form_; }

  /// The configuration inverse kinematics prefers without a reference (nearest to it).
  const JointAngles& nominal() const { return nominal_; }
  /// Sets the nominal configuration (from the stance) and with it the branches the closed form
  /// tries first.
  void set_nominal(const JointAngles& q);

  /// Pose of body k in B at q: k = 0 is the trunk (identity), k = 1..3 the links moving with
  /// joint k (T_k(q) of the file comment).
  Eigen::Isometry3d BodyPose(const JointAngles& q, int k) const;
  /// BodyPose(q, k) for k = 0..3, the same values, each product computed once.
  std::array<Eigen::Isometry3d, 4> BodyPoses(const JointAngles& q) const;

  /// The foot link's origin in B at q [m].
  Eigen::Vector3d Foot(const JointAngles& q) const;

  /// Joint points c_1..c_3 and the foot link's origin in B at q [m].
  std::array<Eigen::Vector3d, 4> Points(const JointAngles& q) const;

  /// d Foot / d q at q: column k = a_k(q) x (foot - c_k(q)) [m/rad].
  Eigen::Matrix3d Jacobian(const JointAngles& q) const;

  /// True when every angle lies within its range widened by kJointLimitToleranceDeg.
  bool WithinLimits(const JointAngles& q) const;

  /// Empty when WithinLimits(q); else one phrase naming every violated limit by joint name,
  /// e.g. "FR_calf_joint = -40.0000 deg outside [-161.4599, -50.8786]".
  std::string DescribeLimitViolations(const JointAngles& q) const;

  /// Inverse kinematics for the foot link's origin p_B (in B): every exact solution (closed
  /// form: up to 2 abduction x 2 knee branches; numeric otherwise, from several seeds), each
  /// angle shifted by whole turns into (or nearest to) its range; the chosen one within the
  /// limits is the nearest (largest cosine sum) to `reference`, or to nominal() without one.
  /// Failures name the reach, the singularity or the first violated limit.
  IkResult SolveIk(const Eigen::Vector3d& p_B,
                   const std::optional<JointAngles>& reference = std::nullopt) const;

  /// SolveIk(p_B).ok() without building the answer: no allocation, the same arithmetic (the
  /// selection's reachability test of every candidate cell).
  bool Reachable(const Eigen::Vector3d& p_B) const;

  /// The numeric solver alone (orocos-kdl's Levenberg-Marquardt solver from the nominal, mid
  /// range and reference seeds), used when closed_form() is false; exposed to test it against
  /// the closed form.
  IkResult SolveIkNumeric(const Eigen::Vector3d& p_B,
                          const std::optional<JointAngles>& reference = std::nullopt) const;

 private:
  // What the closed form found for one target: up to 4 distinct solutions, and for a failure
  // the quantities its message names.
  struct ClosedForm {
    std::array<JointAngles, 4> solutions;
    int count{0};
    bool no_abduction{false};  // no q1 brings the target into the plane of joints 2-3
    bool singular{false};      // the target lies on joint 1's axis
    double nearest_rho{0.0};   // distance of the target from joint 2's axis (first q1 branch)
  };
  // Precomputed constants of the closed form (docs/ROBOT.md, "Inverse kinematics of a URDF leg").
  struct Planar {
    Eigen::Vector3d w{0, 0, 0}, w_perp{0, 0, 0}, a1_cross_w{0, 0, 0};
    double s3{1.0}, h_plus{0.0}, w_dot_a1{0.0};  // h + (c2 - c1).w, w.a1
    double A3{0.0}, B3{0.0}, kg2{0.0};           // k.g, k.(w x g), |k|^2 + |g|^2
    double reach{0.0}, inner{0.0};
    int branch1{0}, branch3{0};  // the nominal stance's branches of q1 and q3 (tried first)
  };
  // Every solution (first_within_limits false), or only the first one within the limits.
  void Solve(const Eigen::Vector3d& t, ClosedForm& out, bool first_within_limits) const;
  Eigen::Vector3d Turn(int joint, double angle_rad, const Eigen::Vector3d& p) const;
  Eigen::Vector3d Turn(int joint, double c, double s, const Eigen::Vector3d& p) const;
  IkResult SolveIkClosedForm(const Eigen::Vector3d& p_B) const;
  void ChooseSolution(IkResult& result, const std::optional<JointAngles>& reference) const;
  JointAngles Normalised(const JointAngles& q) const;

  std::array<LegJoint, 3> joints_;
  Eigen::Vector3d foot_B_;
  bool closed_form_{false};
  Planar planar_;
  std::array<double, 3> lo_rad_{}, hi_rad_{}, mid_rad_{};  // limits (widened), middles [rad]
  JointAngles nominal_{};
};

}  // namespace foothold
