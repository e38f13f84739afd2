#include "foothold/robot/urdf_robot.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string_view>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/base/shipped_data.h"
#include "foothold/robot/robot_model.h"
#include "foothold/robot/stance_proposal.h"

#ifndef FOOTHOLD_ROBOTS_DIR
#define FOOTHOLD_ROBOTS_DIR ""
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
  bool nominal_one_list{false};  // one joint list for all four legs
  std::map<Leg, Eigen::Vector2d> default_feet;
  UrdfGait gait;
};

Leg LegFromName(const std::string& name, const std::string& what) {
  if (const std::optional<Leg> leg = ParseEnum(kLegNames, name)) return *leg;
  throw InputError(what + ": unknown leg '" + name + "' (expected " + JoinEnumNames(kLegNames) +
                   ")");
}

// A per-leg map, or one value for every leg (`all`).
template <typename T, typename Read>
std::map<Leg, T> ReadPerLeg(const YAML::Node& node, const std::string& what, Read read) {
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
        if (!v.IsScalar() || v.as<std::string>().empty()) {
          throw InputError(at + ": expected the URDF's file name, got " +
                           (v.IsNull()     ? std::string("null")
                            : v.IsScalar() ? std::string("an empty name")
                                           : std::string("a list or mapping")));
        }
        s.urdf = v.as<std::string>();
      } else if (key == "body_height") {
        s.body_height_m = PositiveLength(v, at);
      } else if (key == "foot_radius") {
        s.foot_radius_m = PositiveLength(v, at);
      } else if (key == "feet") {
        s.feet = ReadPerLeg<std::string>(
            v, at, [](const YAML::Node& n, const std::string&) { return n.as<std::string>(); });
      } else if (key == "nominal_joints_deg") {
        s.nominal_one_list = v.IsSequence();
        s.nominal = ReadPerLeg<JointAngles>(v, at, [](const YAML::Node& n, const std::string& w) {
          const std::vector<double> d = Numbers(n, 3, w);
          return JointAngles::FromDegrees(d[0], d[1], d[2]);
        });
      } else if (key == "default_feet") {
        s.default_feet =
            ReadPerLeg<Eigen::Vector2d>(v, at, [](const YAML::Node& n, const std::string& w) {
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

// The XML parser's reading of the text (TinyXML 2.6's TiXmlDocument::Parse), without the tree
// and without recursion: ScanXmlNesting.
class NestingScanner {
 public:
  NestingScanner(std::string_view text, int max_depth)
      : s_(text.substr(0, std::min(text.size(), text.find('\0')))), max_depth_(max_depth) {}

  XmlNesting Run() {
    std::size_t p = 0;
    bool encoding_known = false;
    if (Starts(0, "\xef\xbb\xbf")) utf8_ = encoding_known = true;
    p = SkipSpace(p);
    while (p != kStop) {
      if (depth_ == 0) {
        // The document: nodes until the end or text outside every element.
        p = SkipSpace(p);
        if (At(p) != '<') break;
        std::string encoding;
        const bool declaration = StartsNoCase(p, "<?xml");
        p = Node(p, &encoding);
        if (declaration && !encoding_known && p != kStop) {
          encoding_known = true;
          // The parser reads the name as a C string: up to its first NUL.
          const std::string_view name(encoding.c_str());
          utf8_ = name.empty() || StartsNoCase(name, "UTF-8") || StartsNoCase(name, "UTF8");
        }
        if (p != kStop) p = SkipSpace(p);
        continue;
      }
      // An element's content: text, nodes, and its end tag.
      p = SkipSpace(p);
      if (At(p) == 0) break;  // the end tag is missing: the parser stops
      if (At(p) != '<') {
        p = Text(p);
      } else if (Starts(p, "</")) {
        p = EndTag(p);
      } else {
        p = Node(p, nullptr);
      }
    }
    return out_;
  }

 private:
  static constexpr std::size_t kStop = std::string_view::npos;

  unsigned char At(std::size_t i) const { return i < s_.size() ? s_[i] : 0; }
  bool Starts(std::size_t i, std::string_view tag) const {
    return i <= s_.size() && s_.substr(i, tag.size()) == tag;
  }
  static char Lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }
  static bool StartsNoCase(std::string_view s, std::string_view tag) {
    if (s.size() < tag.size()) return false;
    for (std::size_t k = 0; k < tag.size(); ++k) {
      if (Lower(s[k]) != Lower(tag[k])) return false;
    }
    return true;
  }
  bool StartsNoCase(std::size_t i, std::string_view tag) const {
    return i <= s_.size() && StartsNoCase(s_.substr(i), tag);
  }
  static bool Space(unsigned char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }
  // Letters as the parser tells them: ASCII letters and every byte from 127.
  static bool Alpha(unsigned char c) {
    return c >= 127 || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
  }
  static bool NameChar(unsigned char c) {
    return Alpha(c) || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.' || c == ':';
  }
  std::size_t SkipSpace(std::size_t p) const {
    for (;;) {
      if (utf8_ &&
          (Starts(p, "\xef\xbb\xbf") || Starts(p, "\xef\xbf\xbe") || Starts(p, "\xef\xbf\xbf"))) {
        p += 3;
      } else if (Space(At(p))) {
        ++p;
      } else {
        return p;
      }
    }
  }
  int Line(std::size_t at) const {
    return 1 + static_cast<int>(std::count(s_.begin(), s_.begin() + std::min(at, s_.size()), '\n'));
  }
  std::size_t Unterminated(const char* what, std::size_t from) {
    out_.unterminated = what;
    out_.unterminated_line = Line(from);
    return kStop;
  }
  // One character of a value or text as the parser reads it: a whole UTF-8 sequence in UTF-8,
  // an entity (`&#x41;`, `&#65;`, `&amp;` ...; a numeric one runs to the next ';' whatever lies
  // between, as the parser reads it), else one byte. Its bytes are appended to `out` (numeric
  // entities outside UTF-8 as one byte). kStop where the parser fails.
  std::size_t Char(std::size_t p, std::string* out) {
    const unsigned char c = At(p);
    const std::size_t n = !utf8_                     ? 1
                          : (c >= 0xc2 && c <= 0xdf) ? 2
                          : (c >= 0xe0 && c <= 0xef) ? 3
                          : (c >= 0xf0 && c <= 0xf4) ? 4
                                                     : 1;
    if (p + n > s_.size()) return Unterminated("a multi-byte character", p);
    if (n > 1 || c != '&') {
      if (out != nullptr) out->append(s_.substr(p, n));
      return p + n;
    }
    if (At(p + 1) == '#' && At(p + 2) != 0) {
      const bool hex = At(p + 2) == 'x';
      if (hex && At(p + 3) == 0) return kStop;
      const std::size_t semicolon = s_.find(';', p + (hex ? 3 : 2));
      if (semicolon == std::string_view::npos) return kStop;
      unsigned long code = 0, scale = 1;
      for (std::size_t q = semicolon - 1; At(q) != (hex ? 'x' : '#'); --q, scale *= hex ? 16 : 10) {
        const unsigned char d = At(q);
        if (d >= '0' && d <= '9') {
          code += scale * (d - '0');
        } else if (hex && d >= 'a' && d <= 'f') {
          code += scale * (d - 'a' + 10);
        } else if (hex && d >= 'A' && d <= 'F') {
          code += scale * (d - 'A' + 10);
        } else {
          return kStop;
        }
      }
      if (out != nullptr) out->push_back(static_cast<char>(code & 0xff));
      return semicolon + 1;
    }
    static constexpr std::pair<std::string_view, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    for (const auto& [entity, ch] : kEntities) {
      if (Starts(p, entity)) {
        if (out != nullptr) out->push_back(ch);
        return p + entity.size();
      }
    }
    if (out != nullptr) out->push_back('&');
    return p + 1;
  }
  std::size_t Name(std::size_t p) const {
    if (!(Alpha(At(p)) || At(p) == '_')) return kStop;
    while (NameChar(At(p))) ++p;
    return p;
  }
  // name = value, the value quoted or not; `value` gets the quoted value's bytes.
  std::size_t Attribute(std::size_t p, std::string* value) {
    p = SkipSpace(p);
    p = Name(p);
    if (p == kStop) return kStop;
    p = SkipSpace(p);
    if (At(p) != '=') return kStop;
    p = SkipSpace(p + 1);
    const unsigned char quote = At(p);
    if (quote == '"' || quote == '\'') {
      const std::size_t start = p++;
      while (At(p) != 0 && At(p) != quote) {
        p = Char(p, value);
        if (p == kStop) return kStop;
      }
      if (At(p) == 0) return Unterminated("an attribute value", start);
      return p + 1;
    }
    while (At(p) != 0 && !Space(At(p)) && At(p) != '/' && At(p) != '>') {
      if (At(p) == '"' || At(p) == '\'') return kStop;
      ++p;
    }
    return p;
  }
  // The node at p ('<'): an element, a comment, CDATA, the declaration or an unknown `<...>`.
  std::size_t Node(std::size_t p, std::string* encoding) {
    if (StartsNoCase(p, "<?xml")) return Declaration(p, encoding);
    if (Starts(p, "<!--")) return SkipTo(p, 4, "-->", "a comment");
    if (Starts(p, "<![CDATA[")) return SkipTo(p, 9, "]]>", "a CDATA section");
    if (!Starts(p, "<!") && (Alpha(At(p + 1)) || At(p + 1) == '_')) return StartTag(p);
    for (++p; At(p) != 0 && At(p) != '>'; ++p) {
    }
    return At(p) == '>' ? p + 1 : p;
  }
  std::size_t SkipTo(std::size_t p, std::size_t open, std::string_view close, const char* what) {
    const std::size_t end = s_.find(close, p + open);
    if (end == std::string_view::npos) return Unterminated(what, p);
    return end + close.size();
  }
  std::size_t Declaration(std::size_t p, std::string* encoding) {
    const std::size_t start = p;
    p += 5;
    while (At(p) != 0) {
      if (At(p) == '>') return p + 1;
      p = SkipSpace(p);
      if (At(p) == 0) break;
      const bool is_encoding = StartsNoCase(p, "encoding");
      if (StartsNoCase(p, "version") || is_encoding || StartsNoCase(p, "standalone")) {
        std::string value;
        p = Attribute(p, &value);
        if (p == kStop) return kStop;
        if (is_encoding && encoding != nullptr) *encoding = value;
      } else {
        while (At(p) != 0 && At(p) != '>' && !Space(At(p))) ++p;
      }
    }
    return Unterminated("an XML declaration", start);
  }
  std::size_t StartTag(std::size_t p) {
    const int level = depth_ + 1;
    if (level > out_.depth) out_.depth = level;
    if (level > max_depth_ && out_.too_deep_line == 0) out_.too_deep_line = Line(p);
    const std::size_t name_at = SkipSpace(p + 1);
    p = Name(name_at);
    if (p == kStop || At(p) == 0) return kStop;
    const std::string_view name = s_.substr(name_at, p - name_at);
    for (;;) {
      p = SkipSpace(p);
      if (At(p) == 0) return kStop;
      if (At(p) == '/') return At(p + 1) == '>' ? p + 2 : kStop;  // self-closing
      if (At(p) == '>') break;
      p = Attribute(p, nullptr);
      if (p == kStop || At(p) == 0) return kStop;
    }
    depth_ = level;
    if (level <= max_depth_) names_.push_back(name);
    return p + 1;
  }
  std::size_t EndTag(std::size_t p) {
    if (depth_ <= max_depth_) {
      const std::string_view name = names_.back();
      if (!Starts(p + 2, name) || At(p + 2 + name.size()) != '>') return kStop;
      names_.pop_back();
      --depth_;
      return p + 3 + name.size();
    }
    --depth_;  // past max_depth: the name is not checked
    const std::size_t end = s_.find('>', p);
    return end == std::string_view::npos ? kStop : end + 1;
  }
  // Text up to the next '<' (a '<' inside a multi-byte character in UTF-8 is part of it).
  std::size_t Text(std::size_t p) {
    while (At(p) != 0 && At(p) != '<') {
      p = Space(At(p)) ? p + 1 : Char(p, nullptr);
      if (p == kStop) return kStop;
    }
    return p;
  }

  std::string_view s_;
  int max_depth_;
  bool utf8_{false};
  int depth_{0};
  std::vector<std::string_view> names_;  // of the open elements, up to max_depth_ of them
  XmlNesting out_;
};

}  // namespace

XmlNesting ScanXmlNesting(std::string_view text, int max_depth) {
  return NestingScanner(text, max_depth).Run();
}

namespace {

// The joints must make the links a tree: no link is the child of two joints, and following
// parents from any link reaches a link without one. urdfdom links a link to its children by
// owning pointers, so a loop it accepted would never be freed; it is refused here first.
void CheckJointTree(const TiXmlDocument& doc, const std::string& what) {
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;                                          // urdfdom names this one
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
  const XmlNesting nesting = ScanXmlNesting(text, kMaxUrdfDepth);
  if (!nesting.unterminated.empty()) {
    throw InputError(what + ": not XML (the text ends inside " + nesting.unterminated +
                     " begun at line " + std::to_string(nesting.unterminated_line) + ")");
  }
  if (nesting.depth > kMaxUrdfDepth) {
    throw InputError(what + ": not a URDF (elements nested " + std::to_string(nesting.depth) +
                     " levels deep, deeper than the limit of " + std::to_string(kMaxUrdfDepth) +
                     " levels, from line " + std::to_string(nesting.too_deep_line) + ")");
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

// The joint's effort limit [N m]: 0 when there is none or it is 0 (urdfdom's default).
double EffortOf(const urdf::Joint& j, const std::string& what) {
  if (!j.limits) return 0.0;
  const double effort = j.limits->effort;
  if (!std::isfinite(effort) || effort < 0.0 || effort > kMaxGaitValue) {
    throw InputError(what + ": joint '" + j.name + "' has the effort limit " +
                     std::to_string(effort) + " N m; expected a number in [0, " +
                     std::to_string(static_cast<int>(kMaxGaitValue)) + "]");
  }
  return effort;
}

JointRange RangeOf(const urdf::Joint& j, const std::string& what) {
  if (j.type == urdf::Joint::CONTINUOUS || !j.limits) return JointRange{-180.0, 180.0};
  const double lower = j.limits->lower, upper = j.limits->upper;
  const JointRange r{RadToDeg(lower), RadToDeg(upper)};
  constexpr double kAnySpan = std::numeric_limits<double>::infinity();
  if (!IsValidJointRange(r, kMaxUrdfJointAngleDeg, kAnySpan)) {
    throw InputError(what + ": joint '" + j.name + "' has the limits lower " +
                     FormatPrintf("%g", lower) + ", upper " + FormatPrintf("%g", upper) + " rad (" +
                     FormatPrintf("%g", r.min_deg) + ", " + FormatPrintf("%g", r.max_deg) +
                     " deg); a revolute joint needs " +
                     JointRangeRule(kMaxUrdfJointAngleDeg, kAnySpan));
  }
  return r;
}

// A link's mass and inertia: mass finite and >= 0 (0: a massless link, left out of the robot's
// masses); with a mass, the six inertia values finite and the matrix positive semi-definite.
// The triangle inequality of the principal moments (A + B >= C) is not asked of a link: ANYmal
// C's depth_camera_front_camera breaks it (8.67e-6 + 6.69e-4 < 1.37e-3 kg m^2).
template <typename CheckPose>
void CheckInertial(const urdf::Inertial& in, const std::string& of, const std::string& what,
                   const CheckPose& check_pose) {
  check_pose(in.origin, "the inertial of " + of);
  if (!std::isfinite(in.mass) || in.mass < 0.0) {
    throw InputError(what + ": " + of + " has the mass " + FormatPrintf("%g", in.mass) +
                     " kg; a mass is a finite number >= 0");
  }
  if (in.mass == 0.0) return;
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const std::string values = FormatPrintf("ixx %g, iyy %g, izz %g, ixy %g, ixz %g, iyz %g kg m^2",
                                          in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
  if (!inertia.allFinite()) {
    throw InputError(what + ": " + of + " has the inertia " + values +
                     "; every value must be finite");
  }
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  const double tolerance = 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff());
  if (m.minCoeff() < -tolerance) {
    throw InputError(what + ": " + of + " has the inertia " + values + " (principal moments " +
                     FormatPrintf("%g, %g, %g", m(0), m(1), m(2)) +
                     "); an inertia needs principal moments >= 0");
  }
}

// A distance of the robot's geometry: finite and at most kMaxRobotLengthM.
bool WithinRobotSize(const Eigen::Vector3d& v) {
  return v.allFinite() && v.norm() <= kMaxRobotLengthM;
}

std::string Where(const Eigen::Vector3d& v) {
  return FormatPrintf("(%g, %g, %g) m", v.x(), v.y(), v.z());
}

// Every origin (joints, inertials, collisions) finite and within kMaxRobotLengthM of its frame,
// every mass finite and not negative, every inertia of a link with mass a physical one.
void CheckOrigins(const urdf::ModelInterface& model, const std::string& what) {
  const auto check = [&](const urdf::Pose& pose, const std::string& of) {
    const Eigen::Vector3d xyz(pose.position.x, pose.position.y, pose.position.z);
    const urdf::Rotation& q = pose.rotation;
    if (!WithinRobotSize(xyz) || !std::isfinite(q.x + q.y + q.z + q.w)) {
      throw InputError(what + ": the origin of " + of + " lies at " + Where(xyz) +
                       " from its frame; foothold reads robots whose origins are finite and " +
                       "within " + FormatPrintf("%g", kMaxRobotLengthM) + " m");
    }
  };
  for (const auto& [name, joint] : model.joints_) {
    if (joint) check(joint->parent_to_joint_origin_transform, "joint '" + name + "'");
  }
  for (const auto& [name, link] : model.links_) {
    if (!link) continue;
    for (const auto& c : link->collision_array) {
      if (c) check(c->origin, "a collision of link '" + name + "'");
    }
    if (link->inertial) CheckInertial(*link->inertial, "link '" + name + "'", what, check);
  }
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
    leg.joints[k] = LegJoint{j.name,
                             frame.translation(),
                             (frame.linear() * axis).normalized(),
                             RangeOf(j, what),
                             j.type == urdf::Joint::CONTINUOUS,
                             EffortOf(j, what)};
  }
  leg.foot_origin_B = at.pose_B.translation();
  const auto sphere = FootSphere(*at.link);
  leg.sphere_B = sphere ? at.pose_B * sphere->first : leg.foot_origin_B;
  // The leg's lengths: the first joint from B's origin, joint to joint, the last joint to the
  // foot link and to the foot sphere.
  const std::pair<std::string, Eigen::Vector3d> lengths[] = {
      {"joint '" + leg.joints[0].name + "' from the root link's origin", leg.joints[0].point_B},
      {"joint '" + leg.joints[1].name + "' from joint '" + leg.joints[0].name + "'",
       leg.joints[1].point_B - leg.joints[0].point_B},
      {"joint '" + leg.joints[2].name + "' from joint '" + leg.joints[1].name + "'",
       leg.joints[2].point_B - leg.joints[1].point_B},
      {"foot link '" + foot + "' from joint '" + leg.joints[2].name + "'",
       leg.foot_origin_B - leg.joints[2].point_B},
      {"the foot sphere of '" + foot + "' from joint '" + leg.joints[2].name + "'",
       leg.sphere_B - leg.joints[2].point_B}};
  for (const auto& [of, v] : lengths) {
    if (!WithinRobotSize(v)) {
      throw InputError(what + ": " + of + " lies " + FormatPrintf("%g", v.norm()) +
                       " m away; a leg's lengths are at most " +
                       FormatPrintf("%g", kMaxRobotLengthM) + " m");
    }
  }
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

// A warning when the default footholds' centroid lies off the hips' centroid by more than
// kLopsidedStanceShare of the front-hind hip distance (the stance tips the trunk's weight
// towards one end or side).
void WarnIfLopsided(const Stance& s, const std::string& what, UrdfRobot& robot) {
  Eigen::Vector2d feet = Eigen::Vector2d::Zero(), hips = Eigen::Vector2d::Zero();
  for (Leg leg : kAllLegs) {
    feet += robot.leg(leg).default_foot_xy / 4.0;
    hips += robot.leg(leg).chain.joints()[0].point_B.head<2>() / 4.0;
  }
  const auto hip_x = [&](Leg leg) { return robot.leg(leg).chain.joints()[0].point_B.x(); };
  const double length =
      0.5 * (hip_x(Leg::kLF) + hip_x(Leg::kRF) - hip_x(Leg::kLB) - hip_x(Leg::kRB));
  const Eigen::Vector2d off = feet - hips;
  if (off.cwiseAbs().maxCoeff() <= kLopsidedStanceShare * length) return;
  std::string text =
      what + ": the default footholds are lopsided: their centre lies " +
      FormatPrintf("(%.4f, %.4f)", off.x(), off.y()) + " m from the hips' centre (LF " +
      FormatPrintf("x %.4f", robot.leg(Leg::kLF).default_foot_xy.x()) + ", LB " +
      FormatPrintf("x %.4f", robot.leg(Leg::kLB).default_foot_xy.x()) + " m), more than " +
      FormatPrintf("%g", kLopsidedStanceShare * 100.0) + " % of the hips' front-hind distance";
  if (s.nominal_one_list) {
    text +=
        "; nominal_joints_deg gives one joint list to all four legs, and this URDF's front "
        "and hind legs may need their own (LF, RF, LB, RB)";
  }
  robot.warnings.push_back(text);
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
  WarnIfLopsided(s, what, robot);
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
  if (!radius && stance_what.empty()) {
    throw InputError(what + ": foot link '" + feet.front() +
                     "' has no sphere collision (foothold reads the foot's radius from one; a "
                     "mesh is not read), so its radius is unknown: give foot_radius in a stance "
                     "file (docs/ROBOT.md, \"The stance file\")");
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

namespace {

// Links neither fixed to the root link (the trunk) nor moving with a leg's joints alone.
void FindSkippedLinks(const std::map<std::string, LinkAtZero>& links, UrdfRobot& robot) {
  for (const auto& [name, at] : links) {
    if (at.movable.empty()) continue;
    const UrdfLeg* leg = nullptr;
    for (const auto& l : robot.legs) {
      if (l && l->chain.joints()[0].name == at.movable.front()->name) leg = &*l;
    }
    if (leg == nullptr) {
      robot.skipped_links.push_back("link '" + name + "': moves with joint '" +
                                    at.movable.front()->name + "', not a leg's");
      continue;
    }
    for (std::size_t k = 0; k < at.movable.size(); ++k) {
      if (k >= 3 || at.movable[k]->name != leg->chain.joints()[k].name) {
        robot.skipped_links.push_back(
            "link '" + name + "': moves with joint '" + at.movable[k]->name +
            "', beyond the three joints of the leg of '" + leg->foot_link + "'");
        break;
      }
    }
  }
}

// The robot's URDF read with `stance`'s feet and foot radius: legs, trunk, masses, skipped links.
UrdfRobot ReadStructure(const Stance& stance, const std::string& urdf_text,
                        const std::string& urdf_path, const std::string& stance_what) {
  UrdfRobot robot;
  robot.urdf_path = urdf_path;
  const std::string what = "URDF '" + robot.urdf_path + "'";
  const urdf::ModelInterfaceSharedPtr model = ParseUrdfText(urdf_text, what);
  CheckOrigins(*model, what);
  robot.name = model->getName();
  robot.root_link = model->getRoot()->name;
  std::map<std::string, LinkAtZero> links;
  WalkTree(model->getRoot(), LinkAtZero{model->getRoot(), Eigen::Isometry3d::Identity(), {}, {}},
           links);
  ReadLegs(stance, links, what, stance_what, robot);
  ReadTrunk(links, robot);
  ReadInertias(links, robot);
  FindSkippedLinks(links, robot);
  return robot;
}

}  // namespace

UrdfRobot ParseUrdfRobot(const std::string& stance_text, const std::string& urdf_text,
                         const std::string& stance_path, const std::string& urdf_path) {
  if (stance_text.size() > kMaxUrdfFileBytes || urdf_text.size() > kMaxUrdfFileBytes) {
    throw InputError("stance file '" + stance_path + "' or URDF '" + urdf_path + "': larger than " +
                     std::to_string(kMaxUrdfFileBytes) + " bytes");
  }
  const std::string stance_what = "stance file '" + stance_path + "'";
  const Stance stance = ParseStance(stance_text, stance_what);
  UrdfRobot robot = ReadStructure(stance, urdf_text, urdf_path, stance_what);
  robot.stance_path = stance_path;
  ApplyStance(stance, stance_what, robot);
  robot.gait = stance.gait;
  return robot;
}

UrdfRobot ReadUrdfRobotWithoutStance(const std::string& urdf_path) {
  return ParseUrdfRobotWithoutStance(RequireSize(urdf_path, "URDF"), urdf_path);
}

UrdfRobot ParseUrdfRobotWithoutStance(const std::string& urdf_text, const std::string& urdf_path) {
  const std::string what = "URDF '" + urdf_path + "'";
  if (urdf_text.size() > kMaxUrdfFileBytes) {
    throw InputError(what + ": larger than " + std::to_string(kMaxUrdfFileBytes) + " bytes");
  }
  Stance stance;
  stance.urdf = fs::path(urdf_path).filename().string();
  UrdfRobot robot = ReadStructure(stance, urdf_text, urdf_path, /*stance_what=*/"");
  const StanceProposal proposal = ProposeStance(robot, what);
  for (Leg leg : kAllLegs) stance.nominal[leg] = proposal.legs[LegIndex(leg)].q;
  ApplyStance(stance, what, robot);
  robot.stance_proposed = true;
  robot.stance_notes = proposal.notes;
  return robot;
}

std::string ShippedRobotsDir() {
  if (const auto found = FindShippedData("robots", FOOTHOLD_ROBOTS_DIR)) return found->path;
  throw InputError("the shipped robots are not installed: no folder " +
                   ShippedDataPlacesText("robots", FOOTHOLD_ROBOTS_DIR) + "; set " +
                   kShareDirVariable + " to the installed share/foothold folder");
}

std::vector<std::string> ShippedRobotNames() {
  return {"anymal_c", "go1", "paper"};
}

}  // namespace foothold
