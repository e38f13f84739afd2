#include "foothold/robot/urdf_robot.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/core/format.h"
#include "foothold/core/geometry.h"

#ifndef FOOTHOLD_ROBOTS_DIR
#define FOOTHOLD_ROBOTS_DIR ""
#endif
#ifndef FOOTHOLD_INSTALLED_ROBOTS_DIR
#define FOOTHOLD_INSTALLED_ROBOTS_DIR ""
#endif

namespace foothold {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// The stance file.

struct Stance {
  std::string urdf;
  std::optional<double> body_height_m, foot_radius_m;
  std::map<Leg, std::string> feet;
  std::map<Leg, JointAngles> nominal;
  std::map<Leg, Eigen::Vector2d> default_feet;
  UrdfGait gait;
};

Leg LegFromName(const std::string& name, const std::string& what) {
  for (Leg leg : kAllLegs) {
    if (name == LegName(leg)) return leg;
  }
  throw InputError(what + ": unknown leg '" + name + "' (expected LF, RF, LB or RB)");
}

// A per-leg map, or one value for every leg (`all`).
template <typename T, typename Read>
std::map<Leg, T> PerLeg(const YAML::Node& node, const std::string& what, Read read) {
  std::map<Leg, T> out;
  if (node.IsSequence()) {
    const T value = read(node, what);
    for (Leg leg : kAllLegs) out[leg] = value;
    return out;
  }
  if (!node.IsMap()) throw InputError(what + ": expected a list or a mapping of legs");
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    out[LegFromName(key, what)] = read(item.second, what + "." + key);
  }
  return out;
}

std::vector<double> Numbers(const YAML::Node& node, std::size_t n, const std::string& what) {
  if (!node.IsSequence() || node.size() != n) {
    throw InputError(what + ": expected a list of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (const auto& v : node) {
    const double x = v.as<double>();
    if (!std::isfinite(x)) throw InputError(what + ": not a finite number");
    out.push_back(x);
  }
  return out;
}

double PositiveLength(const YAML::Node& node, const std::string& what) {
  const double v = node.as<double>();
  if (!std::isfinite(v) || v <= 0.0 || v > kMaxRobotLengthM) {
    throw InputError(what + ": expected a length in (0, " + FormatPrintf("%g", kMaxRobotLengthM) +
                     "] m, got " + FormatPrintf("%g", v));
  }
  return v;
}

// The `gait:` keys: name, member, and whether the value is a length (at most kMaxRobotLengthM).
struct GaitKey {
  const char* name;
  std::optional<double> UrdfGait::*member;
  bool length;
};
constexpr GaitKey kGaitKeys[] = {
    {"stride", &UrdfGait::stride_m, true},
    {"swing_height", &UrdfGait::swing_height_m, true},
    {"min_swing_height", &UrdfGait::min_swing_height_m, true},
    {"stability_margin", &UrdfGait::stability_margin_m, true},
    {"max_raise", &UrdfGait::max_raise_m, true},
    {"touchdown_force", &UrdfGait::touchdown_force_N, false},
    {"servo_kp", &UrdfGait::servo_kp_Nm_per_rad, false},
    {"servo_damping", &UrdfGait::servo_damping_Nms_per_rad, false},
    {"armature", &UrdfGait::armature_kgm2, false},
    {"max_torque", &UrdfGait::max_torque_Nm, false},
};

UrdfGait ParseGait(const YAML::Node& node, const std::string& what) {
  if (!node.IsMap()) throw InputError(what + ": expected a mapping of gait keys");
  UrdfGait gait;
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string at = what + "." + key;
    const GaitKey* found = nullptr;
    for (const GaitKey& k : kGaitKeys) {
      if (key == k.name) found = &k;
    }
    if (found == nullptr) {
      std::string names;
      for (const GaitKey& k : kGaitKeys) names += (names.empty() ? "" : ", ") + std::string(k.name);
      throw InputError(what + ": unknown key '" + key + "' (expected " + names + ")");
    }
    if (found->length) {
      gait.*(found->member) = PositiveLength(item.second, at);
      continue;
    }
    const double v = item.second.as<double>();
    if (!std::isfinite(v) || v <= 0.0 || v > kMaxGaitValue) {
      throw InputError(at + ": expected a number in (0, " + FormatPrintf("%g", kMaxGaitValue) +
                       "], got " + FormatPrintf("%g", v));
    }
    gait.*(found->member) = v;
  }
  return gait;
}

Stance ParseStance(const std::string& text, const std::string& what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(what + ": not valid YAML (" + e.msg + " at line " +
                     std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap()) throw InputError(what + ": expected a mapping of stance keys");
  Stance s;
  try {
    for (const auto& item : root) {
      const std::string key = item.first.as<std::string>();
      const YAML::Node& v = item.second;
      const std::string at = what + ": " + key;
      if (key == "urdf") {
        s.urdf = v.as<std::string>();
      } else if (key == "body_height") {
        s.body_height_m = PositiveLength(v, at);
      } else if (key == "foot_radius") {
        s.foot_radius_m = PositiveLength(v, at);
      } else if (key == "feet") {
        s.feet = PerLeg<std::string>(
            v, at, [](const YAML::Node& n, const std::string&) { return n.as<std::string>(); });
      } else if (key == "nominal_joints_deg") {
        s.nominal = PerLeg<JointAngles>(v, at, [](const YAML::Node& n, const std::string& w) {
          const std::vector<double> d = Numbers(n, 3, w);
          return JointAngles::FromDegrees(d[0], d[1], d[2]);
        });
      } else if (key == "default_feet") {
        s.default_feet =
            PerLeg<Eigen::Vector2d>(v, at, [](const YAML::Node& n, const std::string& w) {
              const std::vector<double> d = Numbers(n, 2, w);
              return Eigen::Vector2d(d[0], d[1]);
            });
      } else if (key == "gait") {
        s.gait = ParseGait(v, at);
      } else {
        throw InputError(what + ": unknown key '" + key +
                         "' (expected urdf, body_height, foot_radius, feet, nominal_joints_deg, "
                         "default_feet, gait)");
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(what + ": unexpected YAML structure (" + e.msg + " at line " +
                     std::to_string(e.mark.line + 1) + ")");
  }
  if (s.urdf.empty()) throw InputError(what + ": no 'urdf' key naming the robot's URDF");
  if (s.nominal.size() != 4) {
    throw InputError(what +
                     ": 'nominal_joints_deg' must give the stance's joint angles of all "
                     "four legs (a list of three angles, or LF, RF, LB, RB)");
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// The URDF.

// urdfdom reports through console_bridge; its last error becomes our message.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && last_error.empty()) last_error = text;
  }
  std::string last_error;
};

// Deepest element nesting of XML text (a scan of the tags; comments and declarations skipped):
// the XML parser recurses once per level, so the depth is checked before it runs.
int XmlDepth(const std::string& text) {
  int depth = 0, deepest = 0;
  for (std::size_t k = 0; k + 1 < text.size(); ++k) {
    if (text[k] != '<') continue;
    const char next = text[k + 1];
    if (next == '/') {
      --depth;
    } else if (next != '!' && next != '?') {
      const std::size_t close = text.find('>', k);
      if (close == std::string::npos) break;
      if (text[close - 1] != '/') deepest = std::max(deepest, ++depth);
      k = close;
    }
  }
  return deepest;
}

// The joints must make the links a tree: no link is the child of two joints, and following
// parents from any link reaches a link without one. urdfdom links a link to its children by
// owning pointers, so a loop it accepted would never be freed; it is refused here first.
void CheckJointTree(const TiXmlDocument& doc, const std::string& what) {
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;  // urdfdom names this one
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child: (joint, parent)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* parent_link = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* child_link = child != nullptr ? child->Attribute("link") : nullptr;
    if (name == nullptr || parent_link == nullptr || child_link == nullptr) continue;  // urdfdom
    const auto [at, added] = parent_of.emplace(child_link, std::make_pair(name, parent_link));
    if (!added) {
      throw InputError(what + ": link '" + child_link + "' is the child of two joints ('" +
                       at->second.first + "' and '" + name + "'); a URDF's links form a tree");
    }
  }
  // Each link is followed up once: a walk stops at a link an earlier walk cleared.
  std::set<std::string> cleared;
  for (const auto& start : parent_of) {
    std::set<std::string> path;
    for (auto up = parent_of.find(start.first); up != parent_of.end() && !cleared.count(up->first);
         up = parent_of.find(up->second.second)) {
      if (!path.insert(up->first).second) {
        throw InputError(what + ": the joints form a loop through link '" + up->first +
                         "' (joint '" + up->second.first + "'); a URDF's links form a tree");
      }
    }
    cleared.insert(path.begin(), path.end());
  }
}

urdf::ModelInterfaceSharedPtr ParseUrdfText(const std::string& text, const std::string& what) {
  if (XmlDepth(text) > kMaxUrdfDepth) {
    throw InputError(what + ": not a URDF (elements nested deeper than " +
                     std::to_string(kMaxUrdfDepth) + " levels)");
  }
  std::size_t links = 0;
  for (std::size_t at = text.find("<link"); at != std::string::npos;
       at = text.find("<link", at + 5)) {
    ++links;
  }
  if (links > kMaxUrdfLinks) {
    throw InputError(what + ": " + std::to_string(links) + " link elements, more than " +
                     std::to_string(kMaxUrdfLinks));
  }
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    throw InputError(what + ": not XML (" + std::string(doc.ErrorDesc()) + " at line " +
                     std::to_string(doc.ErrorRow()) + ")");
  }
  CheckJointTree(doc, what);
  static std::mutex mutex;  // console_bridge's handler is global
  const std::lock_guard<std::mutex> lock(mutex);
  CapturedLog log;
  console_bridge::useOutputHandler(&log);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();

  if (!model) {
    throw InputError(
        what + ": not a valid URDF (" +
        (log.last_error.empty() ? std::string("rejected by the URDF parser") : log.last_error) +
        ")");
  }
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool Movable(const urdf::Joint& j) {
  return j.type != urdf::Joint::FIXED;
}

// Every link at zero joint angles: its pose in B and the movable joints from the root to it.
struct LinkAtZero {
  urdf::LinkConstSharedPtr link;
  Eigen::Isometry3d pose_B;
  std::vector<urdf::JointConstSharedPtr> movable;  // from the root
  std::vector<Eigen::Isometry3d> joint_frames_B;   // the frame of each movable joint
};

void WalkTree(const urdf::LinkConstSharedPtr& link, const LinkAtZero& at,
              std::map<std::string, LinkAtZero>& out) {
  out[link->name] = at;
  for (const urdf::JointSharedPtr& joint : link->child_joints) {
    const urdf::LinkConstSharedPtr child = [&] {
      for (const auto& c : link->child_links) {
        if (c->name == joint->child_link_name) return urdf::LinkConstSharedPtr(c);
      }
      return urdf::LinkConstSharedPtr();
    }();
    if (!child) continue;
    LinkAtZero next = at;
    next.link = child;
    next.pose_B = at.pose_B * ToIsometry(joint->parent_to_joint_origin_transform);
    if (Movable(*joint)) {
      next.movable.push_back(joint);
      next.joint_frames_B.push_back(next.pose_B);
    }
    WalkTree(child, next, out);
  }
}

// The foot sphere of a link: its largest sphere collision (centre in the link frame, radius).
std::optional<std::pair<Eigen::Vector3d, double>> FootSphere(const urdf::Link& link) {
  std::optional<std::pair<Eigen::Vector3d, double>> best;
  for (const auto& c : link.collision_array) {
    if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
    const double r = static_cast<const urdf::Sphere&>(*c->geometry).radius;
    if (!best || r > best->second) best.emplace(ToIsometry(c->origin).translation(), r);
  }
  return best;
}

// Leaf links grouped by the first movable joint on their path; the deepest leaf of each group
// (most movable joints; a foot sphere, then the lowest, break ties) is its foot.
std::vector<std::string> FindFeet(const std::map<std::string, LinkAtZero>& links) {
  std::map<std::string, std::string> best;  // first joint -> leaf
  const auto better = [&](const LinkAtZero& a, const LinkAtZero& b) {
    if (a.movable.size() != b.movable.size()) return a.movable.size() > b.movable.size();
    const bool sa = FootSphere(*a.link).has_value(), sb = FootSphere(*b.link).has_value();
    if (sa != sb) return sa;
    return a.pose_B.translation().z() < b.pose_B.translation().z();
  };
  for (const auto& [name, at] : links) {
    if (!at.link->child_links.empty() || at.movable.empty()) continue;
    const std::string first = at.movable.front()->name;
    if (!best.count(first) || better(at, links.at(best[first]))) best[first] = name;
  }
  std::vector<std::string> feet;
  for (const auto& [first, leaf] : best) feet.push_back(leaf);
  return feet;
}

LegCapsule CapsuleOf(const urdf::Collision& c, const Eigen::Isometry3d& link_B, int body,
                     const std::string& link) {
  const Eigen::Isometry3d t = link_B * ToIsometry(c.origin);
  LegCapsule cap;
  cap.body = body;
  cap.link = link;
  const auto along = [&](const Eigen::Vector3d& axis, double half) {
    cap.a_B = t * (-half * axis);
    cap.b_B = t * (half * axis);
  };
  switch (c.geometry->type) {
    case urdf::Geometry::SPHERE:
      cap.radius_m = static_cast<const urdf::Sphere&>(*c.geometry).radius;
      along(Eigen::Vector3d::UnitZ(), 0.0);
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*c.geometry);
      cap.radius_m = cyl.radius;
      along(Eigen::Vector3d::UnitZ(), 0.5 * cyl.length);
      break;
    }
    default: {  // a box: the bounding capsule along its longest side
      const auto& box = static_cast<const urdf::Box&>(*c.geometry);
      const Eigen::Vector3d size(box.dim.x, box.dim.y, box.dim.z);
      Eigen::Index longest = 0;
      size.maxCoeff(&longest);
      Eigen::Vector3d other = size;
      other[longest] = 0.0;
      cap.radius_m = 0.5 * other.norm();
      along(Eigen::Vector3d::Unit(longest), 0.5 * size[longest]);
    }
  }
  return cap;
}

JointRange RangeOf(const urdf::Joint& j) {
  if (j.type == urdf::Joint::CONTINUOUS || !j.limits) return JointRange{-180.0, 180.0};
  return JointRange{RadToDeg(j.limits->lower), RadToDeg(j.limits->upper)};
}

struct ReadLeg {
  std::string foot_link;
  std::array<LegJoint, 3> joints;
  Eigen::Vector3d foot_origin_B, sphere_B;
  std::optional<double> sphere_radius;
  std::vector<LegCapsule> shapes;
};

ReadLeg ReadOneLeg(const std::string& foot, const std::map<std::string, LinkAtZero>& links,
                   const std::string& what, std::vector<std::string>& warnings) {
  const auto it = links.find(foot);
  if (it == links.end()) throw InputError(what + ": no link '" + foot + "' (named as a foot)");
  const LinkAtZero& at = it->second;
  if (!at.link->child_links.empty()) {
    throw InputError(what + ": foot link '" + foot + "' is not a leaf (it has child link '" +
                     at.link->child_links.front()->name + "')");
  }
  if (at.movable.size() != 3) {
    throw InputError(what + ": the leg of foot link '" + foot + "' has " +
                     std::to_string(at.movable.size()) +
                     " movable joints; foothold reads legs of three revolute joints");
  }
  ReadLeg leg;
  leg.foot_link = foot;
  for (int k = 0; k < 3; ++k) {
    const urdf::Joint& j = *at.movable[k];
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
      throw InputError(what + ": joint '" + j.name + "' of the leg of '" + foot +
                       "' is not revolute (foothold reads legs of three revolute joints)");
    }
    const Eigen::Isometry3d& frame = at.joint_frames_B[k];
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 0.0)) throw InputError(what + ": joint '" + j.name + "' has a zero axis");
    leg.joints[k] = LegJoint{j.name, frame.translation(), (frame.linear() * axis).normalized(),
                             RangeOf(j), j.type == urdf::Joint::CONTINUOUS};
  }
  leg.foot_origin_B = at.pose_B.translation();
  const auto sphere = FootSphere(*at.link);
  leg.sphere_B = sphere ? at.pose_B * sphere->first : leg.foot_origin_B;
  if (sphere) leg.sphere_radius = sphere->second;
  // Collision shapes of every link that moves with this leg's joints (and no other joint).
  for (const auto& [name, other] : links) {
    if (other.movable.empty() || other.movable.front() != at.movable.front()) continue;
    const std::size_t n = other.movable.size();
    if (n > 3 || !std::equal(other.movable.begin(), other.movable.end(), at.movable.begin())) {
      continue;
    }
    for (const auto& c : other.link->collision_array) {
      if (!c || !c->geometry) continue;
      if (c->geometry->type == urdf::Geometry::MESH) {
        warnings.push_back("the mesh collision of link '" + name +
                           "' is not used (foothold reads spheres, cylinders and boxes)");
        continue;
      }
      if (name == foot && sphere && c->geometry->type == urdf::Geometry::SPHERE) continue;
      leg.shapes.push_back(CapsuleOf(*c, other.pose_B, static_cast<int>(n), name));
    }
  }
  return leg;
}

// The corner of a leg from its first joint: x > 0 front, y > 0 left.
Leg CornerOf(const Eigen::Vector3d& hip_B) {
  if (hip_B.x() > 0.0) return hip_B.y() > 0.0 ? Leg::kLF : Leg::kRF;
  return hip_B.y() > 0.0 ? Leg::kLB : Leg::kRB;
}

// The trunk box: the largest box among the collisions of the links fixed to the root.
void ReadTrunk(const std::map<std::string, LinkAtZero>& links, UrdfRobot& robot) {
  double best = -1.0;
  for (const auto& [name, at] : links) {
    if (!at.movable.empty()) continue;
    for (const auto& c : at.link->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::BOX) continue;
      const auto& box = static_cast<const urdf::Box&>(*c->geometry);
      const double volume = box.dim.x * box.dim.y * box.dim.z;
      if (volume <= best) continue;
      best = volume;
      const Eigen::Isometry3d t = at.pose_B * ToIsometry(c->origin);
      const Eigen::Vector3d half(0.5 * box.dim.x, 0.5 * box.dim.y, 0.5 * box.dim.z);
      robot.trunk_half_extents = t.linear().cwiseAbs() * half;
      robot.trunk_center_B = t.translation();
    }
  }
  if (best < 0.0) {
    robot.warnings.push_back("no box collision on the trunk: its footprint is the hips' rectangle");
    Eigen::Vector3d half(0.0, 0.0, 0.05);
    for (const auto& leg : robot.legs) {
      half.x() = std::max(half.x(), std::abs(leg->chain.joints()[0].point_B.x()));
      half.y() = std::max(half.y(), std::abs(leg->chain.joints()[0].point_B.y()));
    }
    robot.trunk_half_extents = half;
  }
}

void ReadInertias(const std::map<std::string, LinkAtZero>& links, UrdfRobot& robot) {
  for (const auto& [name, at] : links) {
    if (!at.link->inertial || !(at.link->inertial->mass > 0.0)) continue;
    const urdf::Inertial& in = *at.link->inertial;
    const Eigen::Isometry3d t = at.pose_B * ToIsometry(in.origin);
    Eigen::Matrix3d local;
    local << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    LinkInertia li;
    li.link = name;
    li.body = static_cast<int>(at.movable.size());
    li.mass_kg = in.mass;
    li.com_B = t.translation();
    li.inertia_B = t.linear() * local * t.linear().transpose();
    if (li.body > 0) {
      for (Leg leg : kAllLegs) {
        const auto& l = robot.legs[LegIndex(leg)];
        if (l && l->chain.joints()[0].name == at.movable.front()->name) li.leg = leg;
      }
    }
    robot.inertias.push_back(li);
  }
}

// The stance: nominal joints per leg, foot radius, body height and default feet.
void ApplyStance(const Stance& s, const std::string& what, UrdfRobot& robot) {
  for (Leg leg : kAllLegs) {
    UrdfLeg& l = *robot.legs[LegIndex(leg)];
    const JointAngles q = s.nominal.at(leg);
    if (!l.chain.WithinLimits(q)) {
      throw InputError(what + ": nominal_joints_deg of " + std::string(LegName(leg)) +
                       " lies outside the URDF's limits (" + l.chain.DescribeLimitViolations(q) +
                       ")");
    }
    l.chain.set_nominal(q);
    l.link_chain.set_nominal(q);
  }
  double depth = 0.0;  // mean height of the feet's lowest points below B in the stance
  for (Leg leg : kAllLegs) {
    const UrdfLeg& l = robot.leg(leg);
    depth += -(l.chain.Foot(l.chain.nominal()).z() - robot.foot_radius_m) / 4.0;
  }
  robot.body_height_m = s.body_height_m.value_or(depth);
  if (!(robot.body_height_m > 0.0)) {
    throw InputError(what + ": the nominal stance puts the feet above the body (body height " +
                     FormatPrintf("%.4f", robot.body_height_m) + " m)");
  }
  for (Leg leg : kAllLegs) {
    UrdfLeg& l = *robot.legs[LegIndex(leg)];
    const auto given = s.default_feet.find(leg);
    l.default_foot_xy = given != s.default_feet.end()
                            ? given->second
                            : Eigen::Vector2d(l.chain.Foot(l.chain.nominal()).head<2>());
  }
}

// The four legs: the feet named by the stance or found, each leg read and put at its corner,
// and the foot radius.
void ReadLegs(const Stance& stance, const std::map<std::string, LinkAtZero>& links,
              const std::string& what, const std::string& stance_what, UrdfRobot& robot) {
  std::vector<std::string> feet;
  for (const auto& [leg, link] : stance.feet) feet.push_back(link);
  if (stance.feet.empty()) feet = FindFeet(links);
  if (feet.size() != 4) {
    std::string names;
    for (const std::string& f : feet) names += (names.empty() ? "" : ", ") + f;
    throw InputError(what + ": found " + std::to_string(feet.size()) + " legs (feet: " +
                     (names.empty() ? "none" : names) + "); foothold reads quadrupeds");
  }
  std::optional<double> radius = stance.foot_radius_m;
  for (const std::string& foot : feet) {
    ReadLeg r = ReadOneLeg(foot, links, what, robot.warnings);
    const Leg corner = CornerOf(r.joints[0].point_B);
    if (!stance.feet.empty()) {
      const auto named = std::find_if(stance.feet.begin(), stance.feet.end(),
                                      [&](const auto& kv) { return kv.second == foot; });
      if (named->first != corner) {
        throw InputError(stance_what + ": feet names '" + foot + "' as " +
                         std::string(LegName(named->first)) + " but its hip lies at the " +
                         std::string(LegName(corner)) + " corner");
      }
    }
    if (robot.legs[LegIndex(corner)]) {
      throw InputError(what + ": two legs at the " + std::string(LegName(corner)) +
                       " corner (feet '" + robot.legs[LegIndex(corner)]->foot_link + "' and '" +
                       foot + "')");
    }
    if (!radius && r.sphere_radius) radius = r.sphere_radius;
    robot.legs[LegIndex(corner)].emplace(UrdfLeg{foot, SerialLeg(r.joints, r.sphere_B, what),
                                                 SerialLeg(r.joints, r.foot_origin_B, what),
                                                 std::move(r.shapes), Eigen::Vector2d::Zero()});
  }
  if (!radius) {
    throw InputError(what + ": the foot links have no sphere collision and " + stance_what +
                     " gives no foot_radius");
  }
  robot.foot_radius_m = *radius;
}

std::string RequireSize(const std::string& path, const std::string& what) {
  return ReadWholeFile(path, what, kMaxUrdfFileBytes);
}

}  // namespace

std::string StanceFileFor(const std::string& urdf_path) {
  fs::path p(urdf_path);
  p.replace_extension(".stance.yaml");
  return p.string();
}

UrdfRobot ReadUrdfRobot(const std::string& stance_path) {
  const std::string stance_text = RequireSize(stance_path, "stance file");
  const Stance stance = ParseStance(stance_text, "stance file '" + stance_path + "'");
  const std::string urdf_path = (fs::path(stance_path).parent_path() / stance.urdf).string();
  return ParseUrdfRobot(stance_text, RequireSize(urdf_path, "URDF"), stance_path, urdf_path);
}

UrdfRobot ParseUrdfRobot(const std::string& stance_text, const std::string& urdf_text,
                         const std::string& stance_path, const std::string& urdf_path) {
  if (stance_text.size() > kMaxUrdfFileBytes || urdf_text.size() > kMaxUrdfFileBytes) {
    throw InputError("stance file '" + stance_path + "' or URDF '" + urdf_path + "': larger than " +
                     std::to_string(kMaxUrdfFileBytes) + " bytes");
  }
  const std::string stance_what = "stance file '" + stance_path + "'";
  const Stance stance = ParseStance(stance_text, stance_what);
  UrdfRobot robot;
  robot.stance_path = stance_path;
  robot.urdf_path = urdf_path;
  const std::string what = "URDF '" + robot.urdf_path + "'";
  const urdf::ModelInterfaceSharedPtr model = ParseUrdfText(urdf_text, what);
  robot.name = model->getName();
  robot.root_link = model->getRoot()->name;
  std::map<std::string, LinkAtZero> links;
  WalkTree(model->getRoot(), LinkAtZero{model->getRoot(), Eigen::Isometry3d::Identity(), {}, {}},
           links);

  ReadLegs(stance, links, what, stance_what, robot);
  ReadTrunk(links, robot);
  ReadInertias(links, robot);
  ApplyStance(stance, stance_what, robot);
  robot.gait = stance.gait;
  return robot;
}

std::string ShippedRobotsDir() {
  for (const char* dir : {FOOTHOLD_ROBOTS_DIR, FOOTHOLD_INSTALLED_ROBOTS_DIR}) {
    std::error_code ec;
    if (*dir != '\0' && fs::is_directory(dir, ec)) return dir;
  }
  return FOOTHOLD_ROBOTS_DIR;
}

std::vector<std::string> ShippedRobotNames() {
  return {"anymal_c", "go1", "paper"};
}

}  // namespace foothold
