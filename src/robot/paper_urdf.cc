#include "foothold/robot/paper_urdf.h"

#include <Eigen/Geometry>
#include <cstdlib>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"

namespace foothold {
namespace {

// The shortest text that reads back as the same double, so the URDF reproduces Eq. 1 exactly.
std::string Num(double v) {
  for (int digits = 15; digits < 17; ++digits) {
    const std::string text = FormatPrintf("%.*g", digits, v);
    if (std::strtod(text.c_str(), nullptr) == v) return text;
  }
  return FormatPrintf("%.17g", v);
}

std::string Xyz(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

// Simulated masses (docs/SIMULATION.md, RobotSimParams' defaults) [kg].
constexpr double kTrunkMassKg = 85.0, kRodMassKg = 2.0, kThighMassKg = 4.0, kShankMassKg = 1.8;
constexpr double kTrunkThicknessM = 0.16;

// A solid cylinder of mass m, radius r, length l along the local axis `axis` (0 x, 1 y, 2 z).
Eigen::Vector3d CylinderInertia(double m, double r, double l, int axis) {
  const double along = 0.5 * m * r * r, across = m * (3.0 * r * r + l * l) / 12.0;
  Eigen::Vector3d i(across, across, across);
  i[axis] = along;
  return i;
}

std::string Inertial(double mass, const Eigen::Vector3d& com, const Eigen::Vector3d& diag) {
  return "    <inertial>\n      <origin xyz=\"" + Xyz(com) +
         "\" rpy=\"0 0 0\"/>\n      <mass value=\"" + Num(mass) + "\"/>\n      <inertia ixx=\"" +
         Num(diag.x()) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + Num(diag.y()) + "\" iyz=\"0\" izz=\"" +
         Num(diag.z()) + "\"/>\n    </inertial>\n";
}

// A cylinder collision from `a` to `b` (link frame; a and b on one axis of it, `axis`).
std::string Cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int axis) {
  const char* rpy =
      axis == 2 ? "0 0 0" : (axis == 0 ? "0 1.5707963267948966 0" : "1.5707963267948966 0 0");
  return "    <collision>\n      <origin xyz=\"" + Xyz(0.5 * (a + b)) + "\" rpy=\"" + rpy +
         "\"/>\n      <geometry><cylinder radius=\"" + Num(r) + "\" length=\"" +
         Num((b - a).norm()) + "\"/></geometry>\n    </collision>\n";
}

std::string Revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis, const JointRange& r) {
  return "  <joint name=\"" + name + "\" type=\"revolute\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"" + Xyz(xyz) +
         "\" rpy=\"0 0 0\"/>\n    <axis xyz=\"" + Xyz(axis) + "\"/>\n    <limit lower=\"" +
         Num(DegToRad(r.min_deg)) + "\" upper=\"" + Num(DegToRad(r.max_deg)) +
         "\" effort=\"600\" velocity=\"10\"/>\n  </joint>\n";
}

// One leg: the joints and links of Eq. 1's chain, all link frames parallel to the body frame at
// zero joint angles (docs/ROBOT.md, "The paper's robot as a URDF").
std::string LegXml(const RobotModel& m, Leg leg) {
  const std::string n(LegName(leg));
  const IkResult stance = DefaultStanceIk(m, leg);
  if (!stance.ok()) {
    throw InputError("robot model: the " + n +
                     " leg cannot reach its default stance: " + stance.failure);
  }
  // Zero angles: the hip joint c below the side-sway axis, the knee d ahead of it along X_H, the
  // foot e behind the knee (Eq. 1 at alpha = beta = gamma = 0), mirrored into B by S.
  const Eigen::Vector3d s = HipMirror(leg);
  const double det = s.x() * s.y() * s.z();
  const Eigen::Vector3d to_hip_joint(0.0, 0.0, -m.c), to_knee(s.x() * m.d, 0.0, 0.0),
      to_foot(-s.x() * m.e, 0.0, 0.0);
  // Axes: +X_H, +Y_H, -Y_H in H (Eq. 1), a rotation about n in H is one about det(S) S n in B.
  const Eigen::Vector3d ax_alpha(det * s.x(), 0.0, 0.0), ax_beta(0.0, det * s.y(), 0.0);
  // The foot sphere, fixed on the shank, foot_radius above the foot point in the default stance.
  const JointAngles& q = *stance.joints;
  const Eigen::Matrix3d shank_rotation =
      (Eigen::AngleAxisd(q.alpha_rad, ax_alpha) * Eigen::AngleAxisd(q.beta_rad, ax_beta) *
       Eigen::AngleAxisd(q.gamma_rad, -ax_beta))
          .toRotationMatrix();
  const Eigen::Vector3d sphere =
      shank_rotation.transpose() * Eigen::Vector3d(0, 0, m.foot_radius_m);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  std::ostringstream x;
  x << Revolute(n + "_alpha", "body", n + "_hip", HipPositionInBody(m, leg), ax_alpha, m.alpha_deg)
    << "  <link name=\"" << n << "_hip\">\n"
    << Inertial(kRodMassKg, 0.5 * to_hip_joint, CylinderInertia(kRodMassKg, m.rod_radius, m.c, 2))
    << Cylinder(zero, to_hip_joint, m.rod_radius, 2) << "  </link>\n"
    << Revolute(n + "_beta", n + "_hip", n + "_thigh", to_hip_joint, ax_beta, m.beta_deg)
    << "  <link name=\"" << n << "_thigh\">\n"
    << Inertial(kThighMassKg, 0.5 * to_knee, CylinderInertia(kThighMassKg, m.thigh_radius, m.d, 0))
    << Cylinder(zero, to_knee, m.thigh_radius, 0) << "  </link>\n"
    << Revolute(n + "_gamma", n + "_thigh", n + "_shank", to_knee, -ax_beta, m.gamma_deg)
    << "  <link name=\"" << n << "_shank\">\n"
    << Inertial(kShankMassKg, 0.5 * to_foot, CylinderInertia(kShankMassKg, m.shank_radius, m.e, 0))
    << Cylinder(zero, to_foot, m.shank_radius, 0) << "  </link>\n"
    << "  <joint name=\"" << n << "_foot_fixed\" type=\"fixed\">\n    <parent link=\"" << n
    << "_shank\"/>\n    <child link=\"" << n << "_foot\"/>\n    <origin xyz=\"" << Xyz(to_foot)
    << "\" rpy=\"0 0 0\"/>\n  </joint>\n"
    << "  <link name=\"" << n << "_foot\">\n    <collision>\n      <origin xyz=\"" << Xyz(sphere)
    << "\" rpy=\"0 0 0\"/>\n      <geometry><sphere radius=\"" << Num(m.foot_radius_m)
    << "\"/></geometry>\n    </collision>\n  </link>\n";
  return x.str();
}

}  // namespace

std::string PaperUrdf(const RobotModel& model) {
  model.Validate();
  if (model.kinematics->Urdf() != nullptr) {
    throw InputError("PaperUrdf: the robot is read from a URDF already");
  }
  const RobotModel& m = model;
  const Eigen::Vector3d box(2.0 * m.a, 2.0 * m.b, kTrunkThicknessM);
  const Eigen::Vector3d trunk_i =
      kTrunkMassKg / 12.0 *
      Eigen::Vector3d(box.y() * box.y() + box.z() * box.z(), box.x() * box.x() + box.z() * box.z(),
                      box.x() * box.x() + box.y() * box.y());
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n"
    << "<!-- The quadruped of Li et al., Sensors 2019 (Tables 1-3, Eq. 1), written by foothold\n"
    << "     (PaperUrdf). At every joint angle the origin of <LEG>_foot is the foot point of Eq. "
       "1\n"
    << "     in the body frame of docs/ROBOT.md. -->\n"
    << "<robot name=\"paper\">\n  <link name=\"body\">\n"
    << Inertial(kTrunkMassKg, Eigen::Vector3d::Zero(), trunk_i)
    << "    <collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><box size=\""
    << Xyz(box) << "\"/></geometry>\n    </collision>\n  </link>\n";
  for (Leg leg : kAllLegs) x << LegXml(m, leg);
  x << "</robot>\n";
  return x.str();
}

std::string PaperStance(const RobotModel& model, const std::string& urdf_file) {
  std::ostringstream x;
  x << "# Stance of the paper's robot (written by foothold, PaperStance; docs/ROBOT.md).\n"
    << "urdf: " << urdf_file << "\n"
    << "body_height: " << Num(model.body_height_m) << "  # m (Section 6.2)\n"
    << "# The default stance's joint angles alpha, beta, gamma [deg] (DefaultStanceIk).\n"
    << "nominal_joints_deg:\n";
  for (Leg leg : kAllLegs) {
    const IkResult ik = DefaultStanceIk(model, leg);
    if (!ik.ok())
      throw InputError("robot model: no default stance for " + std::string(LegName(leg)));
    x << "  " << LegName(leg) << ": [" << Num(RadToDeg(ik.joints->alpha_rad)) << ", "
      << Num(RadToDeg(ik.joints->beta_rad)) << ", " << Num(RadToDeg(ik.joints->gamma_rad)) << "]\n";
  }
  x << "# The default footholds of Eq. 4 (Table 6) in the body frame [m].\ndefault_feet:\n";
  for (Leg leg : kAllLegs) {
    const Eigen::Vector2d f = DefaultFootholdOffset(model, leg);
    x << "  " << LegName(leg) << ": [" << Num(f.x()) << ", " << Num(f.y()) << "]\n";
  }
  return x.str();
}

}  // namespace foothold
