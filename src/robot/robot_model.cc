#include "foothold/robot/robot_model.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/base/json_parse.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold {

namespace internal {
namespace {

std::string Num(double v) {
  return FormatSignificant(v, 10);
}

// One settable field of RobotModel, named as in the header and the model file.
struct Field {
  const char* name;
  std::variant<double RobotModel::*, JointRange RobotModel::*> member;
};

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields{
      {"a", &RobotModel::a},
      {"b", &RobotModel::b},
      {"c", &RobotModel::c},
      {"d", &RobotModel::d},
      {"e", &RobotModel::e},
      {"alpha_deg", &RobotModel::alpha_deg},
      {"beta_deg", &RobotModel::beta_deg},
      {"gamma_deg", &RobotModel::gamma_deg},
      {"d_l", &RobotModel::d_l},
      {"d_r", &RobotModel::d_r},
      {"delta_b", &RobotModel::delta_b},
      {"body_height", &RobotModel::body_height_m},
      {"foot_radius", &RobotModel::foot_radius_m},
      {"rod_radius", &RobotModel::rod_radius},
      {"thigh_radius", &RobotModel::thigh_radius},
      {"shank_radius", &RobotModel::shank_radius},
  };
  return fields;
}

const Field* FindField(const std::string& key) {
  for (const Field& f : Fields()) {
    if (key == f.name) return &f;
  }
  return nullptr;
}

std::string KnownKeys() {
  std::string s;
  for (const Field& f : Fields()) {
    if (!s.empty()) s += ", ";
    s += f.name;
  }
  return s;
}

[[noreturn]] void ThrowUnknownKey(const std::string& key, const std::string& what) {
  throw InputError(what + ": unknown key '" + QuoteForMessage(key) +
                   "' (known keys: " + KnownKeys() + ")");
}

[[noreturn]] void ThrowBadValue(const std::string& key, const std::string& what,
                                const std::string& expected) {
  throw InputError(what + ": key '" + key + "' must be " + expected);
}

void ApplyJson(const nlohmann::json& j, const std::string& what, RobotModel& model) {
  if (!j.is_object()) throw InputError(what + ": the robot model must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const Field* field = FindField(it.key());
    if (field == nullptr) ThrowUnknownKey(it.key(), what);
    const nlohmann::json& v = it.value();
    if (std::holds_alternative<double RobotModel::*>(field->member)) {
      if (!v.is_number()) ThrowBadValue(it.key(), what, "a number [m]");
      model.*std::get<double RobotModel::*>(field->member) = v.get<double>();
    } else {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
        ThrowBadValue(it.key(), what, "a pair [min, max] of numbers [deg]");
      }
      model.*std::get<JointRange RobotModel::*>(field->member) =
          JointRange{v[0].get<double>(), v[1].get<double>()};
    }
  }
}

double YamlNumber(const YAML::Node& node, const std::string& key, const std::string& what,
                  const std::string& expected) {
  if (!node.IsScalar()) ThrowBadValue(key, what, expected);
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    ThrowBadValue(key, what, expected + ", got '" + QuoteForMessage(node.Scalar()) + "'");
  }
}

void ApplyYaml(const YAML::Node& root, const std::string& what, RobotModel& model) {
  if (root.IsNull()) return;  // An empty document keeps every default.
  if (!root.IsMap()) throw InputError(what + ": the robot model must be a YAML mapping");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const Field* field = FindField(key);
    if (field == nullptr) ThrowUnknownKey(key, what);
    // A copy: yaml-cpp's iterator hands out a temporary pair, so a reference would dangle.
    const YAML::Node v = it->second;
    if (std::holds_alternative<double RobotModel::*>(field->member)) {
      model.*std::get<double RobotModel::*>(field->member) =
          YamlNumber(v, key, what, "a number [m]");
    } else {
      const std::string expected = "a pair [min, max] of numbers [deg]";
      if (!v.IsSequence() || v.size() != 2) ThrowBadValue(key, what, expected);
      model.*std::get<JointRange RobotModel::*>(field->member) =
          JointRange{YamlNumber(v[0], key, what, expected), YamlNumber(v[1], key, what, expected)};
    }
  }
}

}  // namespace
}  // namespace internal

JointAngles JointAngles::FromDegrees(double alpha_deg, double beta_deg, double gamma_deg) {
  return JointAngles{DegToRad(alpha_deg), DegToRad(beta_deg), DegToRad(gamma_deg)};
}

bool IsValidRobotLength(double length_m) {
  return std::isfinite(length_m) && length_m > 0.0 && length_m <= kMaxRobotLengthM;
}

std::string RobotLengthRule() {
  return "a positive length of at most " + internal::Num(kMaxRobotLengthM) + " m";
}

bool IsValidJointRange(const JointRange& r, double max_abs_deg, double max_span_deg) {
  const bool inside =
      std::abs(r.min_deg) <= max_abs_deg && std::abs(r.max_deg) <= max_abs_deg;  // false for NaN
  return inside && r.min_deg < r.max_deg && r.max_deg - r.min_deg < max_span_deg;
}

std::string JointRangeRule(double max_abs_deg, double max_span_deg) {
  using internal::Num;
  return "min < max inside [-" + Num(max_abs_deg) + ", " + Num(max_abs_deg) + "] deg" +
         (std::isinf(max_span_deg) ? "" : " spanning less than " + Num(max_span_deg) + " deg");
}

void RobotModel::Validate() const {
  using internal::Num;
  const std::pair<const char*, double> lengths[] = {{"a", a},
                                                    {"b", b},
                                                    {"c", c},
                                                    {"d", d},
                                                    {"e", e},
                                                    {"d_l", d_l},
                                                    {"d_r", d_r},
                                                    {"delta_b", delta_b},
                                                    {"body_height", body_height_m},
                                                    {"foot_radius", foot_radius_m},
                                                    {"rod_radius", rod_radius},
                                                    {"thigh_radius", thigh_radius},
                                                    {"shank_radius", shank_radius}};
  for (const auto& [name, value] : lengths) {
    if (!IsValidRobotLength(value)) {
      throw InputError(std::string("robot model: ") + name + " must be " + RobotLengthRule() +
                       ", got " + Num(value));
    }
  }
  const std::pair<const char*, JointRange> ranges[] = {
      {"alpha_deg", alpha_deg}, {"beta_deg", beta_deg}, {"gamma_deg", gamma_deg}};
  for (const auto& [name, r] : ranges) {
    if (!IsValidJointRange(r)) {
      throw InputError(std::string("robot model: joint range ") + name + " needs " +
                       JointRangeRule() + ", got [" + Num(r.min_deg) + ", " + Num(r.max_deg) + "]");
    }
  }
  kinematics->ValidateStance(*this);  // Eq. 2-3 for the paper's kinematics
}

std::vector<std::string> RobotModel::ValidationWarnings() const {
  return kinematics->Warnings(*this);
}

RobotModel ParseRobotModel(const std::string& text, bool yaml, const std::string& what) {
  RobotModel model = RobotModel::Paper();
  if (yaml) {
    RequireTextSize(text, what, kMaxRobotModelFileBytes);
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's parser recurses once per level
      throw InputError(what + ": not valid YAML (nested deeper than the YAML parser's limit of " +
                       std::to_string(e.depth()) + " levels at line " +
                       std::to_string(e.mark.line + 1) + ")");
    } catch (const YAML::Exception& e) {
      throw InputError(what + ": not valid YAML (" + e.msg + " at line " +
                       std::to_string(e.mark.line + 1) + ")");
    }
    try {
      internal::ApplyYaml(root, what, model);
    } catch (const YAML::Exception& e) {
      throw InputError(what + ": unexpected YAML structure (" + e.msg + " at line " +
                       std::to_string(e.mark.line + 1) + ")");
    }
  } else {
    internal::ApplyJson(ParseJson(text, what, kMaxRobotModelFileBytes), what, model);
  }
  try {
    model.Validate();
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  return model;
}

namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The model of a URDF robot: the kinematics from the URDF, the Eq. 1 fields that the rest of
// foothold reads filled from it (docs/ROBOT.md, "URDF robots").
RobotModel UrdfModel(UrdfRobot read) {
  auto robot = std::make_shared<UrdfRobot>(std::move(read));
  const std::string what = robot->stance_proposed ? "URDF '" + robot->urdf_path + "'"
                                                  : "stance file '" + robot->stance_path + "'";
  RobotModel model = RobotModel::Paper();
  model.a = robot->trunk_half_extents.x();
  model.b = robot->trunk_half_extents.y();
  model.body_height_m = robot->body_height_m;
  model.foot_radius_m = robot->foot_radius_m;
  const Eigen::Vector2d lf = robot->leg(Leg::kLF).default_foot_xy;
  const Eigen::Vector2d lb = robot->leg(Leg::kLB).default_foot_xy;
  const Eigen::Vector2d rf = robot->leg(Leg::kRF).default_foot_xy;
  const Eigen::Vector2d rb = robot->leg(Leg::kRB).default_foot_xy;
  model.d_l = std::max(lf.x() - lb.x(), 1e-3);
  model.d_r = std::max(rf.x() - rb.x(), 1e-3);
  model.delta_b = std::max(0.25 * (lf.y() + lb.y() - rf.y() - rb.y()) - model.b, 1e-3);
  model.kinematics = UrdfLegKinematics(std::move(robot));
  try {
    model.Validate();
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  return model;
}

RobotModel UrdfModel(const std::string& stance_path) {
  return UrdfModel(ReadUrdfRobot(stance_path));
}

}  // namespace

RobotModel LoadRobotModel(const std::string& path, MissingStance missing) {
  if (path == "paper") return RobotModel::Paper();
  for (const std::string& name : ShippedRobotNames()) {
    if (path == name) {
      return UrdfModel(
          (std::filesystem::path(ShippedRobotsDir()) / (name + ".stance.yaml")).string());
    }
  }
  const std::string ext = LowerExtension(path);
  if (ext == ".urdf") {
    const std::string stance = StanceFileFor(path);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError("URDF '" + path + "': not found");
    if (!std::filesystem::exists(stance, ec)) {
      if (missing == MissingStance::kPropose) return UrdfModel(ReadUrdfRobotWithoutStance(path));
      throw InputError("URDF '" + path + "': no stance file '" + stance +
                       "' beside it (it gives the standing joint angles; write a proposal with "
                       "`foothold robot " +
                       path + " --stance-out " + stance +
                       "` and edit it; docs/ROBOT.md, \"The stance file\")");
    }
    return UrdfModel(stance);
  }
  if (EndsWith(path, ".stance.yaml")) return UrdfModel(path);
  bool yaml = false;
  if (ext == ".yaml" || ext == ".yml") {
    yaml = true;
  } else if (ext != ".json") {
    throw InputError("robot model file '" + path +
                     "': unknown extension (expected .urdf, .stance.yaml, .json, .yaml or .yml, "
                     "or a shipped robot: paper, go1, anymal_c)");
  }
  const std::string text = ReadWholeFile(path, "robot model file", kMaxRobotModelFileBytes);
  return ParseRobotModel(text, yaml, "robot model file '" + path + "'");
}

std::string RobotModelToJsonString(const RobotModel& model) {
  if (const UrdfRobot* urdf = model.kinematics->Urdf()) {
    throw InputError("robot read from the URDF '" + urdf->urdf_path +
                     "': it is described by its URDF and stance file, not by a model file");
  }
  nlohmann::ordered_json j;
  for (const internal::Field& f : internal::Fields()) {
    if (std::holds_alternative<double RobotModel::*>(f.member)) {
      j[f.name] = model.*std::get<double RobotModel::*>(f.member);
    } else {
      const JointRange& r = model.*std::get<JointRange RobotModel::*>(f.member);
      j[f.name] = {r.min_deg, r.max_deg};
    }
  }
  return j.dump(2) + "\n";
}

void SaveRobotModelJson(const RobotModel& model, const std::string& path) {
  const std::string text = RobotModelToJsonString(model);
  WriteFileAtomically(
      path, [&](std::ostream& os) { os << text; }, /*binary=*/false);
}

bool WithinLimits(const RobotModel& model, Leg leg, const JointAngles& q) {
  return model.kinematics->WithinLimits(model, leg, q);
}

std::string DescribeLimitViolations(const RobotModel& model, Leg leg, const JointAngles& q) {
  return model.kinematics->DescribeLimitViolations(model, leg, q);
}

std::array<std::string, 3> JointNames(const RobotModel& model, Leg leg) {
  return model.kinematics->JointNames(leg);
}

std::array<JointRange, 3> JointRanges(const RobotModel& model, Leg leg) {
  return model.kinematics->JointRanges(model, leg);
}

}  // namespace foothold
