#include "foothold/robot/robot_summary.h"

#include <sstream>

#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold {
namespace {

using Json = nlohmann::ordered_json;

Json Vec(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

Json JointsJson(const RobotModel& model, Leg leg) {
  const auto names = JointNames(model, leg);
  const auto ranges = JointRanges(model, leg);
  const UrdfRobot* urdf = model.kinematics->Urdf();
  Json out = Json::array();
  for (int k = 0; k < 3; ++k) {
    Json j;
    j["name"] = names[k];
    j["min_deg"] = ranges[k].min_deg;
    j["max_deg"] = ranges[k].max_deg;
    if (urdf != nullptr) {
      const LegJoint& joint = urdf->leg(leg).chain.joints()[k];
      j["axis_B"] = Vec(joint.axis_B);
      j["point_B"] = Vec(joint.point_B);
      j["continuous"] = joint.continuous;
      j["effort_Nm"] = joint.effort_Nm;
    }
    out.push_back(j);
  }
  return out;
}

Json ShapesJson(const RobotModel& model, Leg leg, const JointAngles& q) {
  Json out = Json::array();
  for (const LegCapsule& c : LegCapsulesInBody(model, leg, q)) {
    Json s;
    s["link"] = c.link;
    s["kind"] = c.is_sphere() ? "sphere" : "capsule";
    s["radius_m"] = c.radius_m;
    s["a_B"] = Vec(c.a_B);
    s["b_B"] = Vec(c.b_B);
    out.push_back(s);
  }
  return out;
}

JointAngles Nominal(const RobotModel& model, Leg leg) {
  if (const UrdfRobot* urdf = model.kinematics->Urdf()) return urdf->leg(leg).chain.nominal();
  return DefaultStanceIk(model, leg).joints.value_or(JointAngles{});
}

Json LegJson(const RobotModel& model, Leg leg) {
  const JointAngles q = Nominal(model, leg);
  Json j;
  if (const UrdfRobot* urdf = model.kinematics->Urdf()) j["foot_link"] = urdf->leg(leg).foot_link;
  j["joints"] = JointsJson(model, leg);
  j["hip_B"] = Vec(model.kinematics->HipInBody(model, leg));
  j["nominal_joints_deg"] = {RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad), RadToDeg(q.gamma_rad)};
  const Eigen::Vector2d d = DefaultFootholdOffset(model, leg);
  j["default_foothold_B"] = {d.x(), d.y()};
  j["shapes"] = ShapesJson(model, leg, q);
  return j;
}

void AddUrdfFacts(const UrdfRobot& urdf, Json& j) {
  j["urdf"] = urdf.urdf_path;
  j["stance_file"] = urdf.stance_proposed ? Json(nullptr) : Json(urdf.stance_path);
  j["stance_proposed"] = urdf.stance_proposed;
  j["stance_notes"] = urdf.stance_notes;
  j["root_link"] = urdf.root_link;
  double mass = 0.0, trunk = 0.0;
  for (const LinkInertia& li : urdf.inertias) {
    mass += li.mass_kg;
    if (li.body == 0) trunk += li.mass_kg;
  }
  j["mass_kg"] = mass;
  j["trunk_mass_kg"] = trunk;
  j["links_with_mass"] = urdf.inertias.size();
}

}  // namespace

Json RobotSummaryJson(const RobotModel& model) {
  const UrdfRobot* urdf = model.kinematics->Urdf();
  Json j;
  j["source"] = model.kinematics->Source();
  j["name"] = urdf != nullptr ? urdf->name : std::string("paper");
  j["kinematics"] = urdf != nullptr ? "urdf" : "eq1";
  if (urdf != nullptr) AddUrdfFacts(*urdf, j);
  j["body_height_m"] = model.body_height_m;
  j["foot_radius_m"] = model.foot_radius_m;
  Json trunk;
  trunk["half_extents_m"] =
      urdf != nullptr ? Vec(urdf->trunk_half_extents) : Vec(Eigen::Vector3d(model.a, model.b, 0.0));
  if (urdf != nullptr) trunk["center_B"] = Vec(urdf->trunk_center_B);
  j["trunk"] = trunk;
  Json legs;
  for (Leg leg : kAllLegs) legs[std::string(LegName(leg))] = LegJson(model, leg);
  j["legs"] = legs;
  j["skipped_links"] = urdf != nullptr ? urdf->skipped_links : std::vector<std::string>{};
  j["warnings"] = model.ValidationWarnings();
  return j;
}

std::string RobotSummaryText(const RobotModel& model) {
  const Json j = RobotSummaryJson(model);
  std::ostringstream out;
  out << "robot " << j["name"].get<std::string>() << ": " << j["source"].get<std::string>() << "\n";
  if (j.contains("urdf")) {
    out << "stance: "
        << (j["stance_proposed"].get<bool>()
                ? std::string("proposed from the URDF (no stance file)")
                : "'" + j["stance_file"].get<std::string>() + "'")
        << "\n";
    for (const auto& n : j["stance_notes"]) out << "  " << n.get<std::string>() << "\n";
    out << "root link '" << j["root_link"].get<std::string>() << "', mass "
        << FormatPrintf("%.3f", j["mass_kg"].get<double>()) << " kg in "
        << j["links_with_mass"].get<std::size_t>() << " links (trunk "
        << FormatPrintf("%.3f", j["trunk_mass_kg"].get<double>()) << " kg)\n";
  }
  const auto& half = j["trunk"]["half_extents_m"];
  out << "trunk "
      << FormatPrintf("%.4f x %.4f", 2 * half[0].get<double>(), 2 * half[1].get<double>())
      << " m, body height " << FormatPrintf("%.4f", j["body_height_m"].get<double>())
      << " m, foot radius " << FormatPrintf("%.4f", j["foot_radius_m"].get<double>()) << " m\n";
  for (const auto& [name, leg] : j["legs"].items()) {
    out << name;
    if (leg.contains("foot_link")) out << " (foot '" << leg["foot_link"].get<std::string>() << "')";
    const auto& d = leg["default_foothold_B"];
    const auto& q = leg["nominal_joints_deg"];
    out << ": default foothold "
        << FormatPrintf("(%.4f, %.4f)", d[0].get<double>(), d[1].get<double>()) << " m, stance "
        << FormatPrintf("%.2f, %.2f, %.2f", q[0].get<double>(), q[1].get<double>(),
                        q[2].get<double>())
        << " deg, " << leg["shapes"].size() << " collision shapes\n";
    for (const auto& joint : leg["joints"]) {
      out << "  " << joint["name"].get<std::string>() << " ["
          << FormatPrintf("%.2f, %.2f", joint["min_deg"].get<double>(),
                          joint["max_deg"].get<double>())
          << "] deg";
      if (joint.contains("axis_B")) {
        const auto& a = joint["axis_B"];
        const auto& p = joint["point_B"];
        out << ", axis "
            << FormatPrintf("(%.3f, %.3f, %.3f)", a[0].get<double>(), a[1].get<double>(),
                            a[2].get<double>())
            << " at "
            << FormatPrintf("(%.4f, %.4f, %.4f)", p[0].get<double>(), p[1].get<double>(),
                            p[2].get<double>())
            << " m";
      }
      if (joint.contains("effort_Nm") && joint["effort_Nm"].get<double>() > 0.0) {
        out << ", effort " << FormatPrintf("%.2f", joint["effort_Nm"].get<double>()) << " N m";
      }
      out << "\n";
    }
  }
  for (const auto& s : j["skipped_links"]) out << "skipped " << s.get<std::string>() << "\n";
  for (const auto& w : j["warnings"]) out << "warning: " << w.get<std::string>() << "\n";
  return out.str();
}

}  // namespace foothold
