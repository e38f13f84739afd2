#pragma once
/// @file
/// Leg kinematics of the quadruped (Section 2.1 of the paper: Table 3, Eq. 1) and the frames the
/// rest of foothold uses. Full discussion with figures in words: docs/ROBOT.md.
///
/// Frames (all right-handed unless said otherwise, metres):
///  - W: world / map frame, z up (anti-parallel to gravity).
///  - B: body frame. Origin at the body centre O_c, x forward along the walking direction D,
///    y to the left, z up. The body is kept level (Section 6.2), so B is W translated to
///    (O_c, body_z_W) and turned by the heading about z.
///  - 0: the DH body frame Z0 of Table 3, origin at the body centre: x0 = left (+y_B),
///    y0 = backward (-x_B), z0 = up (+z_B); p_B = (-y0, x0, z0).
///  - H_leg: the hip frame of one leg, in which Eq. 1 holds verbatim. Origin at the leg's hip
///    (the point where the side-sway axis Z1 meets the body's corner, at body height):
///    p_B_hip = (s_x (-a), s_y (-b), 0). Axes X_H = s_x x_B, Y_H = s_y y_B, Z_H = z_B, with
///    s_x = +1 for back legs, -1 for front legs, and s_y = +1 for right legs, -1 for left legs.
///    For RB (s_x = s_y = +1) H is B shifted to the hip: X forward, Y left, Z up, exactly the
///    reading X = a - y0, Y = x0 + b, Z = z0 of Table 3 (docs/ROBOT.md, "Frames"). RF and LB are
///    mirrored once (their H is left-handed), LF twice (a half turn about z).
/// Mirroring: every leg is the right back leg reflected through the body's sagittal plane
/// (left legs) and/or its frontal plane (front legs); a leg's foot in B at joint angles q is
/// p_B = p_B_hip + S (Eq1(q)), S = diag(s_x, s_y, 1). So the same q on all four legs gives feet
/// symmetric about both body axes; Table 2's ranges apply unchanged to every leg; negative
/// alpha swings every foot outward; back knees point forward and front knees backward.
/// In the default stance (body 0.62 m up, feet at Eq. 4) every leg needs about
/// alpha = -11.4, beta = 53.5 (RB, RF) / 50.4 (LB, LF), gamma = 110.4 degrees.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

// ---------------------------------------------------------------------------------------------
// Table 3: the generic DH chain of the right back leg.

/// One row of a standard DH table: T = Rz(theta) Tz(d) Tx(a) Rx(alpha).
struct DhRow {
  double a_m{0.0};        ///< Link length a_i [m].
  double d_m{0.0};        ///< Link offset d_i [m].
  double theta_rad{0.0};  ///< Joint angle theta_i [rad].
  double alpha_rad{0.0};  ///< Link twist alpha_i [rad].
};

/// The homogeneous transform Rz(theta) Tz(d) Tx(a) Rx(alpha) of one standard-DH row.
Eigen::Isometry3d DhTransform(const DhRow& row);

/// Table 3 for the right back leg at joint angles q: rows 1-4 with
/// (a, d, theta, alpha) = (-b, 0, 0, 90), (-c, -a, 90 + alpha, 90), (-d, 0, -90 + beta, 0),
/// (-e, 0, 180 - gamma, 0).
std::array<DhRow, 4> PaperDhTable(const RobotModel& model, const JointAngles& q);

/// Chains the rows from frame 0 and returns the origin of every frame 1..N in frame 0 [m].
std::vector<Eigen::Vector3d> DhFrameOrigins(const std::vector<DhRow>& rows);

/// Right back foot p0 = (x0, y0, z0) in the DH body frame Z0 from the generic DH chain of
/// Table 3 (the slow reference for FootInHipEq1).
Eigen::Vector3d RightBackFootDh(const RobotModel& model, const JointAngles& q);

/// Maps a point from the DH body frame 0 to the body frame B: (x0, y0, z0) -> (-y0, x0, z0).
Eigen::Vector3d DhBodyToBody(const Eigen::Vector3d& p_0);

// ---------------------------------------------------------------------------------------------
// Eq. 1: the closed form in the hip frame, and its inverse.

/// Foot in the leg's hip frame H by Eq. 1 [m] (the same for every leg; H is mirrored per leg).
/// q need not be within the limits. The hip-frame functions (FootInHipEq1, SolveLegIkHip,
/// HipToBody, BodyToHip) are the paper's kinematics: InputError for a robot whose legs have no
/// hip frame of Eq. 1 (LegKinematics::HasEq1HipFrames, a URDF robot's), whose legs are used
/// through the body-frame functions below.
Eigen::Vector3d FootInHipEq1(const RobotModel& model, const JointAngles& q);

/// Why an inverse kinematics query has no answer.
enum class IkFailure {
  kNone,         ///< Solved.
  kOutOfReach,   ///< The foot is farther from the hip joint than the straight leg d + e.
  kTooClose,     ///< The foot is closer to the hip joint than |d - e|.
  kSingular,     ///< The foot lies on the side-sway axis Z1: alpha is undetermined.
  kJointLimits,  ///< Eq. 1 has solutions, but none inside the Table 2 ranges.
};

/// The answer of an inverse kinematics query.
struct IkResult {
  /// The chosen solution within Table 2's limits; nullopt when there is none.
  std::optional<JointAngles> joints;
  /// Every exact solution of Eq. 1 (up to 4: two side-sway branches x two knee branches),
  /// each angle represented as close as possible to (inside, if it can be) its Table 2 range.
  std::vector<JointAngles> all_solutions;
  /// Kind of failure; kNone when `joints` holds a value.
  IkFailure failure_kind{IkFailure::kNone};
  /// Empty when solved; otherwise one sentence, e.g. "out of reach: the foot is 0.8120 m from
  /// the hip joint but the straight leg d + e is 0.6657 m (c + d + e = 0.7509 m)" or "joint
  /// limits: the nearest solution has gamma = 75.1000 deg outside [81.5307, 180.7252]".
  std::string failure;

  /// True when a solution within the limits was found.
  bool ok() const { return joints.has_value(); }
};

/// All solutions of Eq. 1 for the foot p_H (hip frame of Eq. 1, metres). Chooses, among those
/// within Table 2's limits, the one nearest to `reference` (largest cosine sum, i.e. smallest
/// angular distance) when given; otherwise the first in this order: side-sway branch with the
/// leg below the Z1 axis (d sin beta + e sin(gamma - beta) + c > 0) before the other, and knee
/// gamma in [0, 180] deg before gamma in (180, 360) deg.
IkResult SolveLegIkHip(const RobotModel& model, const Eigen::Vector3d& p_H,
                       const std::optional<JointAngles>& reference = std::nullopt);

// ---------------------------------------------------------------------------------------------
// Body frame B.

/// Hip of `leg` in the body frame B [m]: (+-a, +-b, 0), + for front / left; a URDF robot's
/// first joint of the leg. The body-frame and world-frame functions below follow the URDF's legs
/// for a URDF robot (docs/ROBOT.md, "URDF robots"): the foot point is the foot sphere's lowest
/// point with the body level, foot_radius below its centre along body z.
Eigen::Vector3d HipPositionInBody(const RobotModel& model, Leg leg);

/// Diagonal of the mirror S = diag(s_x, s_y, 1) between the hip frame of `leg` and B
/// (S is its own inverse): s_x = +1 back / -1 front, s_y = +1 right / -1 left.
Eigen::Vector3d HipMirror(Leg leg);

/// A point of `leg`'s hip frame H expressed in the body frame B: p_B = p_B_hip + S p_H.
Eigen::Vector3d HipToBody(const RobotModel& model, Leg leg, const Eigen::Vector3d& p_H);

/// A body-frame point expressed in `leg`'s hip frame H: p_H = S (p_B - p_B_hip).
Eigen::Vector3d BodyToHip(const RobotModel& model, Leg leg, const Eigen::Vector3d& p_B);

/// Foot of `leg` in the body frame B at joint angles q [m].
Eigen::Vector3d FootInBody(const RobotModel& model, Leg leg, const JointAngles& q);

/// Inverse kinematics for a foot given in the body frame B.
IkResult LegIkBody(const RobotModel& model, Leg leg, const Eigen::Vector3d& p_B_foot,
                   const std::optional<JointAngles>& reference = std::nullopt);

/// Points along one leg, in one frame [m]: the thigh runs link_c_end -> knee, the shank
/// knee -> foot, the rod c hip -> link_c_end.
struct LegSegments {
  Eigen::Vector3d hip;         ///< Side-sway joint (origin of H).
  Eigen::Vector3d link_c_end;  ///< End of the connecting rod c: the hip joint (beta axis).
  Eigen::Vector3d knee;        ///< Knee joint (gamma axis).
  Eigen::Vector3d foot;        ///< Foot point of Eq. 1.
};

/// The leg's joint points in the body frame B at joint angles q.
LegSegments LegSegmentsInBody(const RobotModel& model, Leg leg, const JointAngles& q);

/// The origin of `leg`'s foot link in B at q [m]: the point `foothold fk` reports as
/// `foot_body` and `foothold ik --frame body` takes. The foot point itself for the paper's
/// robot; where the URDF's author put the foot link for a URDF robot (docs/ROBOT.md, "fk and
/// ik").
Eigen::Vector3d FootLinkInBody(const RobotModel& model, Leg leg, const JointAngles& q);

/// Inverse kinematics for the foot link's origin given in B (FootLinkInBody), without a
/// reference.
IkResult FootLinkIkBody(const RobotModel& model, Leg leg, const Eigen::Vector3d& p_B_link);

/// The selection's reachability test over many feet at once: for world-frame feet (x[k], y[k],
/// z[k]) [m] of `leg`, with the body at `pose` and height body_z_W, reach[k] = 1 when
/// LegIkWorld(model, leg, pose, body_z_W, foot).ok() is certainly true, 0 when it is certainly
/// false, -1 when only LegIkWorld can tell. `reach` holds x.size() values. The paper's
/// kinematics answer in one pass of array arithmetic (Eq. 1's inverse with margins, -1 near a
/// limit or a singular configuration); a URDF robot's legs exactly, by their closed form.
void ClassifyReach(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W,
                   const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& z,
                   signed char* reach);

// ---------------------------------------------------------------------------------------------
// World frame W (level body at height body_z_W, planar pose `pose`).

/// Body frame point -> world: p_W = (O_c, body_z_W) + Rz(heading) p_B.
Eigen::Vector3d BodyToWorld(const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_B);

/// World point -> body frame: p_B = Rz(-heading) (p_W - (O_c, body_z_W)).
Eigen::Vector3d WorldToBody(const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_W);

/// Hip of `leg` in the world frame [m].
Eigen::Vector3d HipPositionInWorld(const RobotModel& model, Leg leg, const BodyPose2& pose,
                                   double body_z_W);

/// Foot of `leg` in the world frame at joint angles q [m].
Eigen::Vector3d FootInWorld(const RobotModel& model, Leg leg, const BodyPose2& pose,
                            double body_z_W, const JointAngles& q);

/// Inverse kinematics of `leg` for a world-frame foot target p_W_foot, with the body level at
/// height body_z_W [m] and planar pose `pose` (centre, heading_rad).
IkResult LegIkWorld(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W,
                    const Eigen::Vector3d& p_W_foot,
                    const std::optional<JointAngles>& reference = std::nullopt);

/// The leg's joint points in the world frame.
LegSegments LegSegmentsInWorld(const RobotModel& model, Leg leg, const BodyPose2& pose,
                               double body_z_W, const JointAngles& q);

// ---------------------------------------------------------------------------------------------
// Default stance.

/// Default foot of `leg` in the body frame on flat ground: (x, y) of Eq. 4 with O_c = 0 and
/// heading 0, z = -body_height [m].
Eigen::Vector3d DefaultFootInBody(const RobotModel& model, Leg leg);

/// Inverse kinematics of the default stance of `leg` (DefaultFootInBody).
IkResult DefaultStanceIk(const RobotModel& model, Leg leg);

}  // namespace foothold
