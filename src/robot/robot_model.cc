#include "foothold/robot/robot_model.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/core/format.h"
#include "foothold/core/geometry.h"
#include "foothold/core/json_parse.h"

namespace foothold {

namespace internal {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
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
      {"body_height", &RobotModel::body_height},
      {"foot_radius", &RobotModel::foot_radius},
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
                                                    {"body_height", body_height},
                                                    {"foot_radius", foot_radius}};
  for (const auto& [name, value] : lengths) {
    if (!std::isfinite(value) || value <= 0.0 || value > kMaxRobotLengthM) {
      throw InputError(std::string("robot model: ") + name +
                       " must be a positive length of at most " + Num(kMaxRobotLengthM) +
                       " m, got " + Num(value));
    }
  }
  const std::pair<const char*, JointRange> ranges[] = {
      {"alpha_deg", alpha_deg}, {"beta_deg", beta_deg}, {"gamma_deg", gamma_deg}};
  for (const auto& [name, r] : ranges) {
    const bool inside = std::abs(r.min_deg) <= kMaxJointAngleDeg &&
                        std::abs(r.max_deg) <= kMaxJointAngleDeg;  // false for NaN
    if (!inside || !(r.min_deg < r.max_deg) || r.max_deg - r.min_deg >= 360.0) {
      throw InputError(std::string("robot model: joint range ") + name +
                       " needs min < max inside [-" + Num(kMaxJointAngleDeg) + ", " +
                       Num(kMaxJointAngleDeg) + "] deg spanning less than 360 deg, got [" +
                       Num(r.min_deg) + ", " + Num(r.max_deg) + "]");
    }
  }
  // Eq. 2, lower part: 0 < d_l <= d_r (positivity checked above).
  if (!(d_l <= d_r)) {
    throw InputError("robot model: Eq. 2 requires 0 < d_l <= d_r, got d_l = " + Num(d_l) +
                     " m > d_r = " + Num(d_r) + " m");
  }
  // Eq. 3: 0 < delta_b <= h tan(alpha_max), alpha_max the largest outward side-sway (42.6426 deg).
  const double alpha_max_deg = -alpha_deg.min_deg;
  if (!(alpha_max_deg > 0.0 && alpha_max_deg < 90.0)) {
    throw InputError(
        "robot model: Eq. 3 needs an outward side-sway limit alpha_max = "
        "-alpha_deg[0] in (0, 90) deg, got alpha_deg[0] = " +
        Num(alpha_deg.min_deg) + " deg");
  }
  const double bound = body_height * std::tan(DegToRad(alpha_max_deg));
  if (!(delta_b <= bound)) {
    throw InputError("robot model: Eq. 3 requires 0 < delta_b <= h tan(alpha_max), got delta_b = " +
                     Num(delta_b) + " m > " + Num(body_height) + " m * tan(" + Num(alpha_max_deg) +
                     " deg) = " + Num(bound) + " m");
  }
}

std::vector<std::string> RobotModel::ValidationWarnings() const {
  using internal::Num;
  std::vector<std::string> warnings;
  // Eq. 2, upper part: d_r <= 2a. The paper's own d_r = 1.02 m exceeds 2a = 1.0014 m.
  if (d_r > 2.0 * a) {
    warnings.push_back("Eq. 2 upper bound d_r <= 2a is broken: d_r = " + Num(d_r) +
                       " m > 2a = " + Num(2.0 * a) + " m (the paper's own values break it too)");
  }
  if (d_l > 2.0 * a) {
    warnings.push_back("Eq. 2 upper bound d_l <= 2a is broken: d_l = " + Num(d_l) +
                       " m > 2a = " + Num(2.0 * a) + " m");
  }
  return warnings;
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

RobotModel LoadRobotModel(const std::string& path) {
  const std::string ext = LowerExtension(path);
  bool yaml = false;
  if (ext == ".yaml" || ext == ".yml") {
    yaml = true;
  } else if (ext != ".json") {
    throw InputError("robot model file '" + path +
                     "': unknown extension (expected .json, .yaml or .yml)");
  }
  const std::string text = ReadWholeFile(path, "robot model file", kMaxRobotModelFileBytes);
  return ParseRobotModel(text, yaml, "robot model file '" + path + "'");
}

std::string RobotModelToJsonString(const RobotModel& model) {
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

bool WithinLimits(const RobotModel& model, const JointAngles& q) {
  constexpr double tol = kJointLimitToleranceDeg;
  return model.alpha_deg.Contains(RadToDeg(q.alpha_rad), tol) &&
         model.beta_deg.Contains(RadToDeg(q.beta_rad), tol) &&
         model.gamma_deg.Contains(RadToDeg(q.gamma_rad), tol);
}

std::string DescribeLimitViolations(const RobotModel& model, const JointAngles& q) {
  const std::tuple<const char*, double, JointRange> joints[] = {
      {"alpha", RadToDeg(q.alpha_rad), model.alpha_deg},
      {"beta", RadToDeg(q.beta_rad), model.beta_deg},
      {"gamma", RadToDeg(q.gamma_rad), model.gamma_deg}};
  std::string out;
  for (const auto& [name, deg, range] : joints) {
    if (range.Contains(deg, kJointLimitToleranceDeg)) continue;
    if (!out.empty()) out += ", ";
    out +=
        FormatPrintf("%s = %.4f deg outside [%.4f, %.4f]", name, deg, range.min_deg, range.max_deg);
  }
  return out;
}

}  // namespace foothold
