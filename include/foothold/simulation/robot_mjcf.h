#pragma once
/// @file
/// The robot as MJCF, generated from a RobotModel (never hand-written numbers): a free-floating
/// trunk box 2a x 2b, and per leg three hinge joints whose anchors and axes come from the library's
/// kinematics (kinematics.h), so that MuJoCo's joint angles mean exactly what FootInBody means.
/// Masses, actuators and contacts are described in docs/SIMULATION.md.
///
/// MuJoCo bodies, per leg L in {LF, RF, LB, RB}:
///   trunk (free joint "base", box geom "trunk")
///    -> L_hip   (hinge L_alpha about the side-sway axis Z1, capsule "L_rod" for the rod c)
///    -> L_thigh (hinge L_beta,  capsule "L_thigh" for the thigh d)
///    -> L_shank (hinge L_gamma, capsule "L_shank" for the shank e, sphere "L_foot",
///                site "L_foot" at the Eq. 1 foot point)
/// Every joint's `ref` is the leg's default stance (DefaultStanceIk), so MuJoCo's qpos of a
/// hinge is the joint angle of Eq. 1 itself (not an offset), and qpos0 is the default stance.
///
/// A robot read from a URDF (LegKinematics::Urdf(), docs/SIMULATION.md "URDF robots") has the
/// same bodies, joints, actuators and sites, built from its SerialLegs instead of Eq. 1: body k of
/// a leg sits at joint k's point with joint k's axis (in the default stance), its geoms are the
/// leg model's shapes of that body (leg_shapes.h; named "<leg>_<body>_<i>", e.g. "LF_thigh_0"),
/// the foot sphere "<leg>_foot" is on the shank, and every body carries the URDF's links lumped
/// into one explicit inertial. The trunk geom is the URDF's trunk box.

#include <array>
#include <string>

#include "foothold/base/leg.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// MuJoCo geom group of every robot geom (the TOF camera ignores it).
inline constexpr int kRobotGeomGroup = 1;

/// Physical parameters the paper does not give (docs/SIMULATION.md explains each choice).
/// Sizes are scaled from the kinematic model of Table 1 (the legs' capsule radii are the robot
/// model's, leg_shapes.h); masses and inertias follow
/// hydraulic quadrupeds of this size (about 110 kg in total).
struct RobotSimParams {
  /// Trunk box height [m]; the box is 2a long and 2b wide (Table 1), centred on the body frame.
  double trunk_thickness_m{0.16};
  double trunk_mass_kg{85.0};  ///< Trunk with hydraulic power unit and electronics [kg].
  double rod_mass_kg{2.0};     ///< Side-sway link c with its cylinder [kg].
  double thigh_mass_kg{4.0};   ///< Thigh d with the hip and knee cylinders [kg].
  double shank_mass_kg{1.5};   ///< Shank e [kg].
  double foot_mass_kg{0.3};    ///< Rubber foot [kg].

  /// Position servo gain of every joint [N m / rad]. Hydraulic joints are stiff position servos;
  /// 20000 N m/rad keeps the stance sag well below 1 cm (docs/SIMULATION.md).
  double kp_Nm_per_rad{20000.0};
  /// Joint viscous damping [N m s / rad] (integrated implicitly by MuJoCo's Euler integrator).
  double damping_Nms_per_rad{300.0};
  /// Reflected rotor/cylinder inertia added to each joint [kg m^2]; keeps the stiff servo
  /// numerically well conditioned on the light shank.
  double armature_kgm2{0.05};
  /// Torque limit of each joint servo [N m].
  double max_torque_Nm{600.0};

  /// Sliding friction of feet and legs against the terrain [-] (rubber on wood, about 0.8-1.0).
  double friction{0.9};

  /// Total mass of trunk and four legs [kg].
  double TotalMassKg() const {
    return trunk_mass_kg + 4.0 * (rod_mass_kg + thigh_mass_kg + shank_mass_kg + foot_mass_kg);
  }
};

/// Body height of the paper's robot [m] (Section 6.2), the length unit a URDF robot's numbers are
/// scaled by.
inline constexpr double kPaperBodyHeightM = 0.62;

/// How a robot compares with the paper's: `length` = body height / kPaperBodyHeightM, `mass` =
/// total mass / RobotSimParams{}.TotalMassKg(). Both 1 for the paper's kinematics.
struct RobotScale {
  double length{1.0};
  double mass{1.0};
};

/// The scale of `model` (a URDF robot's mass: the sum of its links').
RobotScale RobotScaleOf(const RobotModel& model);

/// The simulation parameters MakeRobotMjcf uses for `model`: `params` for the paper's kinematics;
/// for a URDF robot its stance file's servo keys (UrdfGait), and for a key left out the value of
/// `params` scaled so that the robot sags by the same joint angle under its own weight as the
/// paper's robot: kp and max_torque by mass * length (torques of a weight on a lever), damping
/// by mass * length^1.5 (a fixed damping ratio, sqrt(kp * inertia)), armature by mass * length^2.
/// The masses of `params` are unused for a URDF robot (its links' masses are the URDF's).
RobotSimParams EffectiveSimParams(const RobotModel& model, const RobotSimParams& params = {});

/// The torque limit of each joint of `leg` [N m], joint order from the trunk: for a URDF robot
/// the stance file's `max_torque` for every joint when it gives one, otherwise each joint's URDF
/// effort limit, and params.max_torque_Nm (EffectiveSimParams: the paper's 600 N m scaled) for a
/// joint whose URDF gives none; params.max_torque_Nm for every joint of the paper's kinematics.
std::array<double, 3> JointTorqueLimits(const RobotModel& model, Leg leg,
                                        const RobotSimParams& params);

/// The generated robot MJCF.
struct RobotMjcf {
  /// The trunk <body> element (with its free joint and all legs), to go inside <worldbody>.
  std::string body_xml;
  /// The <actuator> children: one <position> servo per joint, named like the joint.
  std::string actuator_xml;
  /// The reference (qpos0) joint angles of each leg in kAllLegs order: the default stance.
  std::array<JointAngles, 4> reference_joints;
  /// Where the foot point (FootInBody) is in this model: false, at the `<LEG>_foot` site (the
  /// paper's Eq. 1 foot point, fixed in the shank); true, foot_radius below the foot sphere's
  /// centre along the trunk's z axis (a URDF robot's rule, docs/ROBOT.md "URDF robots"), the
  /// site marking the point only in the reference stance.
  bool foot_point_below_sphere{false};
};

/// Generates the robot MJCF for `model` (Validate()d first) with EffectiveSimParams(model,
/// params). Throws InputError when the model is invalid, cannot reach its own default stance, a
/// parameter is not positive and finite, or a URDF robot's leg body has no mass.
RobotMjcf MakeRobotMjcf(const RobotModel& model, const RobotSimParams& params = {});

/// Joint (and actuator) name: "LF_alpha", "LF_beta", "LF_gamma"; joint 0, 1, 2 = alpha, beta,
/// gamma.
std::string JointName(Leg leg, int joint);

}  // namespace foothold
