#include "foothold/sim/robot_mjcf.h"

#include <cmath>
#include <sstream>

#include "foothold/core/error.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "mjcf_util.h"

namespace foothold {

namespace {

using internal::Num;

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + ' ' + Num(v.y()) + ' ' + Num(v.z());
}

void RequirePositive(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream out;
    out << "robot simulation parameters: " << name << " = " << value
        << " must be positive and finite";
    throw InputError(out.str());
  }
}

void ValidateParams(const RobotSimParams& p) {
  RequirePositive(p.trunk_thickness_m, "trunk_thickness_m");
  RequirePositive(p.trunk_mass_kg, "trunk_mass_kg");
  RequirePositive(p.rod_mass_kg, "rod_mass_kg");
  RequirePositive(p.thigh_mass_kg, "thigh_mass_kg");
  RequirePositive(p.shank_mass_kg, "shank_mass_kg");
  RequirePositive(p.foot_mass_kg, "foot_mass_kg");
  RequirePositive(p.kp_Nm_per_rad, "kp_Nm_per_rad");
  RequirePositive(p.damping_Nms_per_rad, "damping_Nms_per_rad");
  RequirePositive(p.armature_kgm2, "armature_kgm2");
  RequirePositive(p.max_torque_Nm, "max_torque_Nm");
  RequirePositive(p.friction, "friction");
}

// Joint axis directions in the body frame B for the reference configuration q_ref. In the hip
// frame H of Eq. 1 the side-sway axis is +X_H; after the side-sway by alpha the hip axis is
// Rx(alpha) Y_H (the thigh direction (cos beta, 0, -sin beta) is Ry(beta) X_H), and the knee turns
// the shank by -gamma about the same axis (shank direction Ry(180 deg - gamma + beta) X_H). A
// mirror S = diag(s_x, s_y, 1) maps a rotation about n by q to a rotation about det(S) S n by q.
std::array<Eigen::Vector3d, 3> JointAxesInBody(Leg leg, const JointAngles& q_ref) {
  const Eigen::Vector3d s = HipMirror(leg);
  const double det = s.x() * s.y() * s.z();
  const Eigen::Vector3d n_alpha_H(1.0, 0.0, 0.0);
  const Eigen::Vector3d n_beta_H(0.0, std::cos(q_ref.alpha_rad), std::sin(q_ref.alpha_rad));
  const Eigen::Vector3d n_gamma_H = -n_beta_H;
  return {det * s.cwiseProduct(n_alpha_H), det * s.cwiseProduct(n_beta_H),
          det * s.cwiseProduct(n_gamma_H)};
}

std::string RangeRad(const JointRange& r) {
  return Num(DegToRad(r.min_deg)) + ' ' + Num(DegToRad(r.max_deg));
}

double RefAngle(const JointAngles& q, int joint) {
  return joint == 0 ? q.alpha_rad : (joint == 1 ? q.beta_rad : q.gamma_rad);
}

}  // namespace

std::string JointName(Leg leg, int joint) {
  FOOTHOLD_CHECK(joint >= 0 && joint < 3, "joint index " << joint);
  static constexpr const char* kSuffix[3] = {"_alpha", "_beta", "_gamma"};
  return std::string(LegName(leg)) + kSuffix[joint];
}

RobotMjcf MakeRobotMjcf(const RobotModel& model, const RobotSimParams& p) {
  model.Validate();
  ValidateParams(p);
  if (!(model.shank_radius < model.foot_radius)) {
    // The shank capsule ends at the foot sphere's centre; a thicker shank would reach below the
    // sphere and touch the ground before the foot.
    std::ostringstream msg;
    msg << "robot model: foot_radius = " << model.foot_radius
        << " m must be larger than the shank's radius shank_radius = " << model.shank_radius
        << " m";
    throw InputError(msg.str());
  }
  RobotMjcf out;
  const std::string robot_geom = " group=\"" + std::to_string(kRobotGeomGroup) +
                                 "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" +
                                 Num(p.friction) + " 0.005 0.0001\"";
  const std::array<JointRange, 3> ranges{model.alpha_deg, model.beta_deg, model.gamma_deg};

  std::ostringstream body;
  body << "    <body name=\"trunk\" pos=\"0 0 " << Num(model.body_height) << "\">\n"
       << "      <freejoint name=\"base\"/>\n"
       << "      <geom name=\"trunk\" type=\"box\" size=\"" << Num(model.a) << ' ' << Num(model.b)
       << ' ' << Num(0.5 * p.trunk_thickness_m) << "\" mass=\"" << Num(p.trunk_mass_kg) << '"'
       << robot_geom << " rgba=\"0.3 0.35 0.4 1\"/>\n";
  std::ostringstream actuators;
  for (const Leg leg : kAllLegs) {
    const IkResult stance = DefaultStanceIk(model, leg);
    if (!stance.ok()) {
      throw InputError("robot model: the " + std::string(LegName(leg)) +
                       " leg cannot reach its default stance: " + stance.failure);
    }
    const JointAngles q_ref = *stance.joints;
    out.reference_joints[LegIndex(leg)] = q_ref;
    const LegSegments seg = LegSegmentsInBody(model, leg, q_ref);
    const std::array<Eigen::Vector3d, 3> axes = JointAxesInBody(leg, q_ref);
    // The foot sphere is fixed on the shank where, in the default stance with the trunk level,
    // its lowest point is the Eq. 1 foot point (RobotModel::foot_radius).
    const Eigen::Vector3d sphere_center = FootSphereCentreInBody(model, leg, q_ref);
    const std::string name(LegName(leg));
    auto joint = [&](int j) {
      std::ostringstream js;
      js << "<joint name=\"" << JointName(leg, j) << "\" type=\"hinge\" pos=\"0 0 0\" axis=\""
         << Vec(axes[j]) << "\" ref=\"" << Num(RefAngle(q_ref, j)) << "\" limited=\"true\" range=\""
         << RangeRad(ranges[j]) << "\" damping=\"" << Num(p.damping_Nms_per_rad) << "\" armature=\""
         << Num(p.armature_kgm2) << "\"/>";
      return js.str();
    };
    // Bodies keep the trunk's orientation in the reference configuration; positions are relative
    // to the parent body.
    body << "      <body name=\"" << name << "_hip\" pos=\"" << Vec(seg.hip) << "\">\n"
         << "        " << joint(0) << "\n"
         << "        <geom name=\"" << name << "_rod\" type=\"capsule\" fromto=\"0 0 0 "
         << Vec(seg.link_c_end - seg.hip) << "\" size=\"" << Num(model.rod_radius) << "\" mass=\""
         << Num(p.rod_mass_kg) << '"' << robot_geom << " rgba=\"0.5 0.5 0.55 1\"/>\n"
         << "        <body name=\"" << name << "_thigh\" pos=\"" << Vec(seg.link_c_end - seg.hip)
         << "\">\n"
         << "          " << joint(1) << "\n"
         << "          <geom name=\"" << name << "_thigh\" type=\"capsule\" fromto=\"0 0 0 "
         << Vec(seg.knee - seg.link_c_end) << "\" size=\"" << Num(model.thigh_radius) << "\" mass=\""
         << Num(p.thigh_mass_kg) << '"' << robot_geom << " rgba=\"0.7 0.3 0.2 1\"/>\n"
         << "          <body name=\"" << name << "_shank\" pos=\"" << Vec(seg.knee - seg.link_c_end)
         << "\">\n"
         << "            " << joint(2) << "\n"
         << "            <geom name=\"" << name << "_shank\" type=\"capsule\" fromto=\"0 0 0 "
         << Vec(sphere_center - seg.knee) << "\" size=\"" << Num(model.shank_radius) << "\" mass=\""
         << Num(p.shank_mass_kg) << '"' << robot_geom << " rgba=\"0.8 0.6 0.2 1\"/>\n"
         << "            <geom name=\"" << name << "_foot\" type=\"sphere\" pos=\""
         << Vec(sphere_center - seg.knee) << "\" size=\"" << Num(model.foot_radius) << "\" mass=\""
         << Num(p.foot_mass_kg) << '"' << robot_geom << " rgba=\"0.1 0.1 0.1 1\"/>\n"
         << "            <site name=\"" << name << "_foot\" pos=\"" << Vec(seg.foot - seg.knee)
         << "\" size=\"0.005\"/>\n"
         << "          </body>\n"
         << "        </body>\n"
         << "      </body>\n";
    for (int j = 0; j < 3; ++j) {
      actuators << "    <position name=\"" << JointName(leg, j) << "\" joint=\""
                << JointName(leg, j) << "\" kp=\"" << Num(p.kp_Nm_per_rad)
                << "\" ctrllimited=\"true\" ctrlrange=\"" << RangeRad(ranges[j])
                << "\" forcelimited=\"true\" forcerange=\"" << Num(-p.max_torque_Nm) << ' '
                << Num(p.max_torque_Nm) << "\"/>\n";
    }
  }
  body << "    </body>\n";
  out.body_xml = body.str();
  out.actuator_xml = actuators.str();
  return out;
}

}  // namespace foothold
