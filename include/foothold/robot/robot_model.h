#pragma once
/// @file
/// The quadruped's constant kinematic model (Section 2 of the paper: Tables 1-2, Eq. 2-3) and
/// its joint angles. Every default is the paper's robot; see docs/ROBOT.md for the frames.

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/base/shipped_data.h"  // finds share/foothold/robots for LoadRobotModel

namespace foothold {

class LegKinematics;

/// The paper's kinematics (leg_kinematics.h): Eq. 1 in mirrored hip frames, Table 2's ranges,
/// the default stance of Eq. 2-5. One shared instance, the default of every RobotModel.
std::shared_ptr<const LegKinematics> Eq1LegKinematics();

/// A closed joint range [min_deg, max_deg] in degrees (Table 2 is given in degrees).
struct JointRange {
  double min_deg{0.0};  ///< Lower limit [deg].
  double max_deg{0.0};  ///< Upper limit [deg].

  /// True when min_deg - tolerance_deg <= angle_deg <= max_deg + tolerance_deg.
  bool Contains(double angle_deg, double tolerance_deg = 0.0) const {
    return angle_deg >= min_deg - tolerance_deg && angle_deg <= max_deg + tolerance_deg;
  }
};

/// The three joint angles of one leg [rad], in the sign convention of Eq. 1 and Table 2
/// (right-hand rule about the joint axes of the right back leg; the other legs use the same
/// numbers in their mirrored hip frames, see kinematics.h).
struct JointAngles {
  double alpha_rad{0.0};  ///< Side-sway joint, about Z1 (the body's long axis) [rad].
  double beta_rad{0.0};   ///< Hip joint [rad].
  double gamma_rad{0.0};  ///< Knee joint [rad].

  /// Builds joint angles from degrees.
  static JointAngles FromDegrees(double alpha_deg, double beta_deg, double gamma_deg);
};

/// Largest length RobotModel::Validate() accepts [m]: 5 m for every length (a, b, c, d, e, d_l,
/// d_r, delta_b, body_height, foot_radius). The paper's longest is d_r = 1.02 m (Section 2.2);
/// 5 m is beyond any legged robot, and it bounds the work of everything that scans the map
/// under or around the robot (the trunk footprint 2a x 2b, the default footholds).
inline constexpr double kMaxRobotLengthM = 5.0;
/// Joint range limits RobotModel::Validate() accepts [deg]: min and max inside [-360, 360], as
/// Table 2's ranges are (all within [-43, 181] deg).
inline constexpr double kMaxJointAngleDeg = 360.0;

/// True for a length RobotModel::Validate() accepts: finite, positive, at most kMaxRobotLengthM.
bool IsValidRobotLength(double length_m);
/// The rule of IsValidRobotLength for messages: "a positive length of at most 5 m".
std::string RobotLengthRule();

/// Joint limits a URDF robot's revolute joints may have [deg]: lower and upper inside
/// [-720, 720] (two turns each way; ANYmal C's HFE and KFE joints turn +-540 deg, 3 pi rad),
/// spanning any width. Wider than kMaxJointAngleDeg because URDF robots turn their joints
/// through whole turns; finite, so a limit such as 1e308 rad is an error, not an infinity.
inline constexpr double kMaxUrdfJointAngleDeg = 720.0;

/// True for a joint range RobotModel::Validate() accepts (the defaults) or, with
/// kMaxUrdfJointAngleDeg and an infinite span, a URDF joint's: min < max, both inside
/// [-max_abs_deg, max_abs_deg], spanning less than max_span_deg; false when either end is NaN.
/// The one check of every joint range foothold reads.
bool IsValidJointRange(const JointRange& r, double max_abs_deg = kMaxJointAngleDeg,
                       double max_span_deg = 360.0);
/// The rule of IsValidJointRange for messages, e.g. "min < max inside [-360, 360] deg spanning
/// less than 360 deg" (no span for an infinite max_span_deg).
std::string JointRangeRule(double max_abs_deg = kMaxJointAngleDeg, double max_span_deg = 360.0);

/// Constant parameters of the robot. Lengths in metres. Defaults are the paper's robot.
/// An aggregate: override single fields with designated initialisers, then call Validate().
struct RobotModel {
  double a{0.5007};  ///< Half body length [m] (Table 1). Hips sit at x = +-a in the body frame.
  double b{0.175};   ///< Half body width [m] (Table 1). Hips sit at y = +-b in the body frame.
  double c{0.0852};  ///< Connecting rod body-thigh, side-sway axis to hip joint [m] (Table 1).
  double d{0.31};    ///< Thigh length [m] (Table 1).
  double e{0.3557};  ///< Shank length [m] (Table 1).

  JointRange alpha_deg{-42.6426, 31.0461};  ///< Side-sway range [deg] (Table 2).
  JointRange beta_deg{14.1359, 120.3034};   ///< Hip range [deg] (Table 2).
  JointRange gamma_deg{81.5307, 180.7252};  ///< Knee range [deg] (Table 2).

  double d_l{0.96};            ///< Distance between the two left default footholds [m] (Sec. 2.2).
  double d_r{1.02};            ///< Distance between the two right default footholds [m] (Sec. 2.2).
  double delta_b{0.125};       ///< Lateral offset of the default footholds outside the body [m]
                               ///< (Delta b, Section 2.2, Eq. 3-4).
  double body_height_m{0.62};  ///< Default height h of the body centre above flat ground [m]
                               ///< (Section 6.2; the h of Eq. 3).
  double foot_radius_m{
      0.03};  ///< Radius of the foot's contact sphere [m]. Not in the paper (ours).
              ///< The Eq. 1 foot point is the sphere's lowest point when the body
              ///< is level, so its centre lies foot_radius above it along body z.
  /// Capsule radii of the leg's links, the one leg model of the leg check, the synthetic
  /// expert's rule 3 and the simulated robot (leg_shapes.h). Not in the paper (ours,
  /// docs/ROBOT.md "The leg model"): a hydraulic leg of this size, the rod c with its side-sway
  /// cylinder thickest, the shank thinner than the foot sphere.
  double rod_radius{0.045};    ///< The rod c, side-sway axis to hip joint [m].
  double thigh_radius{0.035};  ///< The thigh d, hip joint to knee [m].
  double shank_radius{0.025};  ///< The shank e, knee to the foot sphere's centre [m].

  /// How the legs move (leg_kinematics.h): the paper's closed form of Eq. 1 by default, a URDF's
  /// joint chains for a robot read from one (LoadRobotModel; docs/ROBOT.md, "URDF robots"). Every
  /// kinematic question of foothold goes through it, so nothing asks which kind a robot is. With
  /// a URDF's legs, a, b are the trunk box's half length and width and body_height, foot_radius
  /// the stance's; c, d, e, the ranges, the capsule radii and d_l, d_r, delta_b are unused.
  std::shared_ptr<const LegKinematics> kinematics{Eq1LegKinematics()};

  /// The paper's robot (identical to a default-constructed RobotModel).
  static RobotModel Paper() { return RobotModel{}; }

  /// Checks the model; throws InputError naming the first broken condition, its field and its
  /// values: finite, positive lengths of at most kMaxRobotLengthM; min < max for every joint
  /// range, both inside [-kMaxJointAngleDeg, kMaxJointAngleDeg], each narrower than 360 deg;
  /// Eq. 2 lower part 0 < d_l <= d_r; Eq. 3 0 < delta_b <= h tan(alpha_max) with h =
  /// body_height and alpha_max = -alpha_deg.min_deg (the largest outward side-sway, 42.6426 deg
  /// in the paper, which must be > 0). The upper part of Eq. 2 (d_r <= 2a) is a warning only
  /// (see ValidationWarnings()), because the paper's own values break it (1.02 > 1.0014).
  void Validate() const;

  /// Conditions that are suspicious but do not stop the model from working; today only the
  /// Eq. 2 upper bound d_r <= 2a (and d_l <= 2a). Empty when none. The paper's model gives one.
  std::vector<std::string> ValidationWarnings() const;

  /// Maximum distance from the side-sway axis to the foot, c + d + e [m] (0.751 m in the paper).
  double MaxReach() const { return c + d + e; }
};

/// What LoadRobotModel does with a URDF that has no stance file beside it.
enum class MissingStance {
  kRefuse,   ///< InputError naming the stance file looked for and how to write one.
  kPropose,  ///< The stance ProposeStance proposes (stance_proposal.h), as fk and ik need.
};

/// Loads a model named by `path`: a shipped robot's name ("paper", "go1", "anymal_c"), a URDF
/// (.urdf, with its stance file X.stance.yaml beside it), a stance file (.stance.yaml, naming its
/// URDF), or a model file of the paper's kinematics as below.
///
/// A model file of the paper's kinematics is a JSON (.json) or YAML (.yaml, .yml) file. The file
/// holds one object (mapping) whose keys are the RobotModel field names (a, b, c, d, e, d_l, d_r,
/// delta_b, body_height, foot_radius as numbers; alpha_deg, beta_deg, gamma_deg as [min, max]
/// pairs). Missing keys keep the paper's default; an unknown key, a wrong type or an unreadable
/// file throws InputError naming the key and `path`; the result is Validate()d. A URDF path
/// that does not exist is "not found"; one without its stance file is refused or given a
/// proposed stance as `missing` says.
RobotModel LoadRobotModel(const std::string& path, MissingStance missing = MissingStance::kRefuse);

/// Largest robot model file read [bytes]. A model file is about 400 bytes (13 keys); 1 MiB
/// bounds the memory a wrong file can take.
inline constexpr std::size_t kMaxRobotModelFileBytes = 1024 * 1024;

/// Parses a model from JSON or YAML text (`yaml` selects the format; YAML is a superset of
/// JSON, but errors differ). `what` names the source in error messages (e.g. the file path).
/// InputError naming `what` for text longer than kMaxRobotModelFileBytes, JSON nested deeper
/// than kMaxJsonDepth (ParseJson), YAML nested deeper than yaml-cpp's parser allows (500
/// levels), or a bad model; messages quote at most kMaxQuotedChars of a key or value.
RobotModel ParseRobotModel(const std::string& text, bool yaml, const std::string& what);

/// The model as a JSON object with every key LoadRobotModel accepts (pretty-printed text).
/// InputError for a URDF robot (its files describe it).
std::string RobotModelToJsonString(const RobotModel& model);

/// Writes the model as JSON to `path` atomically (WriteFileAtomically); InputError on failure.
void SaveRobotModelJson(const RobotModel& model, const std::string& path);

/// Slack when checking joint limits [deg]: a pose exactly on a limit stays within it after the
/// round-off of an FK/IK round trip (about 1e-14 rad).
inline constexpr double kJointLimitToleranceDeg = 1e-9;

/// True when all three joint angles lie inside the model's Table 2 ranges, widened by
/// kJointLimitToleranceDeg. The ranges of the paper's kinematics, shared by its four legs; a
/// URDF model needs the leg (the overload below; FOOTHOLD_CHECK fails here).
bool WithinLimits(const RobotModel& model, const JointAngles& q);

/// True when q lies inside the limits of `leg`'s joints (Table 2, or the URDF's).
bool WithinLimits(const RobotModel& model, Leg leg, const JointAngles& q);

/// Empty when WithinLimits(); otherwise one phrase naming every violated limit, e.g.
/// "alpha = 35.0000 deg outside [-42.6426, 31.0461]". The paper's kinematics only.
std::string DescribeLimitViolations(const RobotModel& model, const JointAngles& q);

/// As above for `leg`; a URDF model names its joints ("FR_calf_joint = ...").
std::string DescribeLimitViolations(const RobotModel& model, Leg leg, const JointAngles& q);

/// The names of `leg`'s three joints: "alpha", "beta", "gamma" for the paper's kinematics, the
/// URDF's joint names otherwise.
std::array<std::string, 3> JointNames(const RobotModel& model, Leg leg);

/// The ranges of `leg`'s three joints [deg].
std::array<JointRange, 3> JointRanges(const RobotModel& model, Leg leg);

}  // namespace foothold
