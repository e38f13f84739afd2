#include "foothold/simulation/robot_mjcf.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/option_check.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/urdf_robot.h"
#include "mjcf_util.h"

namespace foothold {

namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "robot simulation parameter";

using internal::Num;

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + ' ' + Num(v.y()) + ' ' + Num(v.z());
}

void ValidateParams(const RobotSimParams& p) {
  RequirePositive(p.trunk_thickness_m, kOwner, "trunk_thickness_m");
  RequirePositive(p.trunk_mass_kg, kOwner, "trunk_mass_kg");
  RequirePositive(p.rod_mass_kg, kOwner, "rod_mass_kg");
  RequirePositive(p.thigh_mass_kg, kOwner, "thigh_mass_kg");
  RequirePositive(p.shank_mass_kg, kOwner, "shank_mass_kg");
  RequirePositive(p.foot_mass_kg, kOwner, "foot_mass_kg");
  RequirePositive(p.kp_Nm_per_rad, kOwner, "kp_Nm_per_rad");
  RequirePositive(p.damping_Nms_per_rad, kOwner, "damping_Nms_per_rad");
  RequirePositive(p.armature_kgm2, kOwner, "armature_kgm2");
  RequirePositive(p.max_torque_Nm, kOwner, "max_torque_Nm");
  RequirePositive(p.friction, kOwner, "friction");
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

// The attributes every robot geom shares: its group, contacts with the terrain only, friction.
std::string RobotGeomAttributes(const RobotSimParams& p) {
  return " group=\"" + std::to_string(kRobotGeomGroup) +
         "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" + Num(p.friction) +
         " 0.005 0.0001\"";
}

// One <position> servo per joint of `leg`, named like the joint, with `ranges` as control range
// and `max_torque_Nm` as torque limits.
std::string LegActuators(Leg leg, const std::array<JointRange, 3>& ranges,
                         const std::array<double, 3>& max_torque_Nm, const RobotSimParams& p) {
  std::ostringstream actuators;
  for (int j = 0; j < 3; ++j) {
    const double limit = max_torque_Nm[static_cast<std::size_t>(j)];
    actuators << "    <position name=\"" << JointName(leg, j) << "\" joint=\"" << JointName(leg, j)
              << "\" kp=\"" << Num(p.kp_Nm_per_rad) << "\" ctrllimited=\"true\" ctrlrange=\""
              << RangeRad(ranges[j]) << "\" forcelimited=\"true\" forcerange=\"" << Num(-limit)
              << ' ' << Num(limit) << "\"/>\n";
  }
  return actuators.str();
}

JointAngles ReachDefaultStance(const RobotModel& model, Leg leg) {
  const IkResult stance = DefaultStanceIk(model, leg);
  if (!stance.ok()) {
    throw InputError("robot model: the " + std::string(LegName(leg)) +
                     " leg cannot reach its default stance: " + stance.failure);
  }
  return *stance.joints;
}

// ---------------------------------------------------------------------------------------------
// A URDF robot.

// Mass properties of several links lumped together, in B.
struct Lumped {
  double mass_kg{0.0};
  Eigen::Vector3d com_B{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d inertia_B{Eigen::Matrix3d::Zero()};  // about com_B
};

// The links of `robot` that move with body `body` of `leg` (body 0: the trunk), each placed by
// `pose` (the body's pose in the reference configuration), lumped by the parallel axis theorem.
Lumped LumpInertias(const UrdfRobot& robot, Leg leg, int body, const Eigen::Isometry3d& pose) {
  Lumped out;
  std::vector<LinkInertia> parts;
  for (const LinkInertia& li : robot.inertias) {
    if (li.body != body || (body > 0 && li.leg != leg)) continue;
    LinkInertia moved = li;
    moved.com_B = pose * li.com_B;
    moved.inertia_B = pose.linear() * li.inertia_B * pose.linear().transpose();
    parts.push_back(moved);
    out.mass_kg += li.mass_kg;
    out.com_B += li.mass_kg * moved.com_B;
  }
  if (!(out.mass_kg > 0.0)) return out;
  out.com_B /= out.mass_kg;
  for (const LinkInertia& li : parts) {
    const Eigen::Vector3d d = li.com_B - out.com_B;
    out.inertia_B += li.inertia_B + li.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                  d * d.transpose());
  }
  return out;
}

// <inertial> of `lumped` in a body whose frame is B's axes at `origin_B`.
std::string Inertial(const Lumped& lumped, const Eigen::Vector3d& origin_B) {
  const Eigen::Matrix3d& I = lumped.inertia_B;
  std::ostringstream out;
  out << "<inertial pos=\"" << Vec(lumped.com_B - origin_B) << "\" mass=\"" << Num(lumped.mass_kg)
      << "\" fullinertia=\"" << Num(I(0, 0)) << ' ' << Num(I(1, 1)) << ' ' << Num(I(2, 2)) << ' '
      << Num(I(0, 1)) << ' ' << Num(I(0, 2)) << ' ' << Num(I(1, 2)) << "\"/>";
  return out.str();
}

// A leg model shape (at zero angles, UrdfLeg::shapes) placed by `pose`, in a body at `origin_B`.
std::string ShapeGeom(const LegCapsule& c, const Eigen::Isometry3d& pose,
                      const Eigen::Vector3d& origin_B, const std::string& name,
                      const std::string& attributes) {
  const Eigen::Vector3d a = pose * c.a_B - origin_B, b = pose * c.b_B - origin_B;
  std::ostringstream out;
  out << "<geom name=\"" << name << '"';
  if (c.is_sphere()) {
    out << " type=\"sphere\" pos=\"" << Vec(a) << '"';
  } else {
    out << " type=\"capsule\" fromto=\"" << Vec(a) << ' ' << Vec(b) << '"';
  }
  out << " size=\"" << Num(c.radius_m) << '"' << attributes << " rgba=\"0.6 0.5 0.3 1\"/>";
  return out.str();
}

RobotMjcf MakeUrdfRobotMjcf(const RobotModel& model, const UrdfRobot& robot,
                            const RobotSimParams& p) {
  RobotMjcf out;
  out.foot_point_below_sphere = true;
  const std::string attributes = RobotGeomAttributes(p);
  std::ostringstream body, actuators;
  body << "    <body name=\"trunk\" pos=\"0 0 " << Num(model.body_height_m) << "\">\n"
       << "      <freejoint name=\"base\"/>\n"
       << "      "
       << Inertial(LumpInertias(robot, Leg::kLF, 0, Eigen::Isometry3d::Identity()),
                   Eigen::Vector3d::Zero())
       << "\n      <geom name=\"trunk\" type=\"box\" pos=\"" << Vec(robot.trunk_center_B)
       << "\" size=\"" << Vec(robot.trunk_half_extents) << '"' << attributes
       << " rgba=\"0.3 0.35 0.4 1\"/>\n";
  static constexpr const char* kBodySuffix[3] = {"_hip", "_thigh", "_shank"};
  for (const Leg leg : kAllLegs) {
    const JointAngles q_ref = ReachDefaultStance(model, leg);
    out.reference_joints[LegIndex(leg)] = q_ref;
    const UrdfLeg& l = robot.leg(leg);
    const std::array<JointRange, 3> ranges = JointRanges(model, leg);
    const std::array<Eigen::Vector3d, 4> points = l.chain.Points(q_ref);
    const std::string name(LegName(leg));
    std::string indent = "      ";
    for (int k = 1; k <= 3; ++k) {
      const LegJoint& joint = l.chain.joints()[k - 1];
      const Eigen::Isometry3d pose = l.chain.BodyPose(q_ref, k);
      const Eigen::Vector3d axis = l.chain.BodyPose(q_ref, k - 1).linear() * joint.axis_B;
      const Eigen::Vector3d& origin = points[k - 1];
      const Eigen::Vector3d parent = k == 1 ? Eigen::Vector3d::Zero() : points[k - 2];
      const Lumped lumped = LumpInertias(robot, leg, k, pose);
      if (!(lumped.mass_kg > 0.0)) {
        throw InputError("URDF '" + robot.urdf_path + "': no link with a mass moves with joint '" +
                         joint.name + "' (the simulated robot needs one)");
      }
      body << indent << "<body name=\"" << name << kBodySuffix[k - 1] << "\" pos=\""
           << Vec(origin - parent) << "\">\n";
      indent += "  ";
      body << indent << "<joint name=\"" << JointName(leg, k - 1)
           << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"" << Vec(axis) << "\" ref=\""
           << Num(RefAngle(q_ref, k - 1)) << '"';
      if (joint.continuous) {
        body << " limited=\"false\"";
      } else {
        body << " limited=\"true\" range=\"" << RangeRad(ranges[k - 1]) << '"';
      }
      body << " damping=\"" << Num(p.damping_Nms_per_rad) << "\" armature=\""
           << Num(p.armature_kgm2) << "\"/>\n"
           << indent << Inertial(lumped, origin) << "\n";
      int index = 0;
      for (const LegCapsule& c : l.shapes) {
        if (c.body != k) continue;
        body << indent
             << ShapeGeom(c, pose, origin,
                          name + kBodySuffix[k - 1] + "_" + std::to_string(index++), attributes)
             << "\n";
      }
      if (k == 3) {
        body << indent << "<geom name=\"" << name << "_foot\" type=\"sphere\" pos=\""
             << Vec(l.chain.Foot(q_ref) - origin) << "\" size=\"" << Num(model.foot_radius_m) << '"'
             << attributes << " rgba=\"0.1 0.1 0.1 1\"/>\n"
             << indent << "<site name=\"" << name << "_foot\" pos=\""
             << Vec(FootInBody(model, leg, q_ref) - origin) << "\" size=\"0.005\"/>\n";
      }
    }
    for (int k = 3; k >= 1; --k) {
      indent.resize(indent.size() - 2);
      body << indent << "</body>\n";
    }
    actuators << LegActuators(leg, ranges, JointTorqueLimits(model, leg, p), p);
  }
  body << "    </body>\n";
  out.body_xml = body.str();
  out.actuator_xml = actuators.str();
  return out;
}

}  // namespace

RobotScale RobotScaleOf(const RobotModel& model) {
  const UrdfRobot* urdf = model.kinematics->Urdf();
  if (urdf == nullptr) return RobotScale{};  // the paper's robot's numbers: the reference
  double mass = 0.0;
  for (const LinkInertia& li : urdf->inertias) mass += li.mass_kg;
  return RobotScale{model.body_height_m / kPaperBodyHeightM, mass / RobotSimParams{}.TotalMassKg()};
}

RobotSimParams EffectiveSimParams(const RobotModel& model, const RobotSimParams& params) {
  const UrdfRobot* urdf = model.kinematics->Urdf();
  if (urdf == nullptr) return params;  // the paper's robot's numbers: the reference
  const RobotScale s = RobotScaleOf(model);
  const UrdfGait& g = urdf->gait;
  RobotSimParams out = params;
  out.kp_Nm_per_rad = g.servo_kp_Nm_per_rad.value_or(params.kp_Nm_per_rad * s.mass * s.length);
  out.max_torque_Nm = g.max_torque_Nm.value_or(params.max_torque_Nm * s.mass * s.length);
  out.damping_Nms_per_rad = g.servo_damping_Nms_per_rad.value_or(params.damping_Nms_per_rad *
                                                                 s.mass * std::pow(s.length, 1.5));
  out.armature_kgm2 = g.armature_kgm2.value_or(params.armature_kgm2 * s.mass * s.length * s.length);
  return out;
}

std::array<double, 3> JointTorqueLimits(const RobotModel& model, Leg leg,
                                        const RobotSimParams& params) {
  std::array<double, 3> limits{params.max_torque_Nm, params.max_torque_Nm, params.max_torque_Nm};
  const UrdfRobot* urdf = model.kinematics->Urdf();
  if (urdf == nullptr || urdf->gait.max_torque_Nm) return limits;
  const std::array<LegJoint, 3>& joints = urdf->leg(leg).chain.joints();
  for (std::size_t j = 0; j < 3; ++j) {
    if (joints[j].effort_Nm > 0.0) limits[j] = joints[j].effort_Nm;
  }
  return limits;
}

std::string JointName(Leg leg, int joint) {
  FOOTHOLD_CHECK(joint >= 0 && joint < 3, "joint index " << joint);
  static constexpr const char* kSuffix[3] = {"_alpha", "_beta", "_gamma"};
  return std::string(LegName(leg)) + kSuffix[joint];
}

RobotMjcf MakeRobotMjcf(const RobotModel& model, const RobotSimParams& params) {
  model.Validate();
  const RobotSimParams p = EffectiveSimParams(model, params);
  ValidateParams(p);
  // A URDF robot is built from its links; the paper's from its numbers (Tables 1-2).
  if (const UrdfRobot* urdf = model.kinematics->Urdf()) return MakeUrdfRobotMjcf(model, *urdf, p);
  if (!(model.shank_radius < model.foot_radius_m)) {
    // The shank capsule ends at the foot sphere's centre; a thicker shank would reach below the
    // sphere and touch the ground before the foot.
    std::ostringstream msg;
    msg << "robot model: foot_radius = " << model.foot_radius_m
        << " m must be larger than the shank's radius shank_radius = " << model.shank_radius
        << " m";
    throw InputError(msg.str());
  }
  RobotMjcf out;
  const std::string robot_geom = RobotGeomAttributes(p);
  const std::array<JointRange, 3> ranges{model.alpha_deg, model.beta_deg, model.gamma_deg};

  std::ostringstream body;
  body << "    <body name=\"trunk\" pos=\"0 0 " << Num(model.body_height_m) << "\">\n"
       << "      <freejoint name=\"base\"/>\n"
       << "      <geom name=\"trunk\" type=\"box\" size=\"" << Num(model.a) << ' ' << Num(model.b)
       << ' ' << Num(0.5 * p.trunk_thickness_m) << "\" mass=\"" << Num(p.trunk_mass_kg) << '"'
       << robot_geom << " rgba=\"0.3 0.35 0.4 1\"/>\n";
  std::ostringstream actuators;
  for (const Leg leg : kAllLegs) {
    const JointAngles q_ref = ReachDefaultStance(model, leg);
    out.reference_joints[LegIndex(leg)] = q_ref;
    const LegSegments seg = LegSegmentsInBody(model, leg, q_ref);
    const std::array<Eigen::Vector3d, 3> axes = JointAxesInBody(leg, q_ref);
    // The foot sphere is fixed on the shank where, in the default stance with the trunk level,
    // its lowest point is the Eq. 1 foot point (RobotModel::foot_radius_m).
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
         << Vec(seg.knee - seg.link_c_end) << "\" size=\"" << Num(model.thigh_radius)
         << "\" mass=\"" << Num(p.thigh_mass_kg) << '"' << robot_geom
         << " rgba=\"0.7 0.3 0.2 1\"/>\n"
         << "          <body name=\"" << name << "_shank\" pos=\"" << Vec(seg.knee - seg.link_c_end)
         << "\">\n"
         << "            " << joint(2) << "\n"
         << "            <geom name=\"" << name << "_shank\" type=\"capsule\" fromto=\"0 0 0 "
         << Vec(sphere_center - seg.knee) << "\" size=\"" << Num(model.shank_radius) << "\" mass=\""
         << Num(p.shank_mass_kg) << '"' << robot_geom << " rgba=\"0.8 0.6 0.2 1\"/>\n"
         << "            <geom name=\"" << name << "_foot\" type=\"sphere\" pos=\""
         << Vec(sphere_center - seg.knee) << "\" size=\"" << Num(model.foot_radius_m)
         << "\" mass=\"" << Num(p.foot_mass_kg) << '"' << robot_geom
         << " rgba=\"0.1 0.1 0.1 1\"/>\n"
         << "            <site name=\"" << name << "_foot\" pos=\"" << Vec(seg.foot - seg.knee)
         << "\" size=\"0.005\"/>\n"
         << "          </body>\n"
         << "        </body>\n"
         << "      </body>\n";
    actuators << LegActuators(leg, ranges, {p.max_torque_Nm, p.max_torque_Nm, p.max_torque_Nm}, p);
  }
  body << "    </body>\n";
  out.body_xml = body.str();
  out.actuator_xml = actuators.str();
  return out;
}

}  // namespace foothold
