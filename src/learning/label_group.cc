#include "foothold/learning/label_group.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/json_parse.h"

namespace foothold {
namespace {

using Json = nlohmann::json;

[[noreturn]] void Fail(std::string_view where, const std::string& problem) {
  std::string message(where);
  message.append(": ").append(problem);
  throw InputError(message);
}

bool IsPermutation(const std::array<int, kGroupSize>& order) {
  std::array<bool, kGroupSize> seen{};
  for (int k : order) {
    if (k < 0 || k >= kGroupSize || seen[static_cast<std::size_t>(k)]) return false;
    seen[static_cast<std::size_t>(k)] = true;
  }
  return true;
}

std::string OrderText(const std::array<int, kGroupSize>& order) {
  std::ostringstream s;
  s << "[" << order[0] << "," << order[1] << "," << order[2] << "," << order[3] << "]";
  return s.str();
}

double FiniteNumber(const Json& x, std::string_view where, const std::string& key) {
  if (!x.is_number()) Fail(where, "\"" + key + "\" holds " + JsonForMessage(x) + ", not a number");
  const double v = x.get<double>();
  if (!std::isfinite(v)) Fail(where, "\"" + key + "\" holds a non-finite number");
  return v;
}

Eigen::Vector2d Point2(const Json& x, std::string_view where, const std::string& key) {
  if (!x.is_array() || x.size() != 2) {
    Fail(where, "\"" + key + "\" must be [x, y], found " + JsonForMessage(x));
  }
  return {FiniteNumber(x[0], where, key), FiniteNumber(x[1], where, key)};
}

void RequireFinite2(const Eigen::Vector2d& p, const char* key) {
  if (!p.allFinite()) throw InputError(std::string("group field \"") + key + "\" is not finite");
}

// The required "leg" of a group.
Leg ReadLeg(const Json& j, std::string_view where) {
  if (!j.contains("leg")) Fail(where, "missing \"leg\"");
  if (!j["leg"].is_string())
    Fail(where, "\"leg\" must be a string, found " + JsonForMessage(j["leg"]));
  const auto leg = ParseLeg(j["leg"].get<std::string>());
  if (!leg) Fail(where, "unknown leg " + JsonForMessage(j["leg"]) + " (expected LF, RF, LB or RB)");
  return *leg;
}

// The required "order" of a group: a permutation of 0, 1, 2, 3.
std::array<int, kGroupSize> ReadOrder(const Json& j, std::string_view where) {
  std::array<int, kGroupSize> out{};
  if (!j.contains("order")) Fail(where, "missing \"order\"");
  const Json& order = j["order"];
  if (!order.is_array() || order.size() != static_cast<std::size_t>(kGroupSize)) {
    Fail(where, "\"order\" must list 4 candidate indices, found " + JsonForMessage(order));
  }
  for (int k = 0; k < kGroupSize; ++k) {
    const Json& x = order[static_cast<std::size_t>(k)];
    if (!x.is_number_integer()) Fail(where, "\"order\" holds a non-integer " + JsonForMessage(x));
    out[static_cast<std::size_t>(k)] = static_cast<int>(std::clamp<std::int64_t>(
        x.get<std::int64_t>(), -1, kGroupSize));  // out-of-range values fail the check below
  }
  if (!IsPermutation(out)) {
    Fail(where, "\"order\" " + JsonForMessage(order) + " is not a permutation of 0, 1, 2, 3");
  }
  return out;
}

// The feature set a "feature_set" value names.
const FeatureSet* ReadFeatureSet(const Json& name, std::string_view where) {
  if (!name.is_string()) {
    Fail(where, "\"feature_set\" must be paper, extended or rules, found " + JsonForMessage(name));
  }
  const std::string n = name.get<std::string>();
  const FeatureSet* set = nullptr;
  for (const FeatureSet* s : FeatureSet::All()) {
    if (s->name() == n) set = s;
  }
  if (!set) {
    Fail(where, "\"feature_set\" must be paper, extended or rules, found " + JsonForMessage(name));
  }
  return set;
}

// Feature vector xi of candidate c: set.size() finite numbers.
Eigen::VectorXd ReadFeatureVector(const Json& xi, const FeatureSet& set, int c,
                                  std::string_view where) {
  if (!xi.is_array()) {
    Fail(where, "feature vector " + std::to_string(c) + " must be an array of numbers, found " +
                    JsonForMessage(xi));
  }
  if (xi.size() != static_cast<std::size_t>(set.size())) {
    const bool missing = xi.size() < static_cast<std::size_t>(set.size());
    const int k = static_cast<int>(missing ? xi.size() : static_cast<std::size_t>(set.size()));
    Fail(where, "feature vector " + std::to_string(c) + " has " + std::to_string(xi.size()) +
                    " numbers, the " + std::string(set.name()) + " feature set " +
                    std::to_string(set.size()) +
                    (missing ? " (feature '" + std::string(set.at(k).name) + "' and on missing)"
                             : std::string(" (extra numbers after '") +
                                   std::string(set.at(set.size() - 1).name) + "')"));
  }
  Eigen::VectorXd out(set.size());
  for (int k = 0; k < set.size(); ++k) {
    const Json& x = xi[static_cast<std::size_t>(k)];
    if (!x.is_number()) {
      Fail(where, "feature " + std::string(set.at(k).name) + " of candidate " + std::to_string(c) +
                      " is " + JsonForMessage(x) + ", not a number");
    }
    const double v = x.get<double>();
    if (!std::isfinite(v))
      Fail(where, "a feature of candidate " + std::to_string(c) + " is not finite");
    out(k) = v;
  }
  return out;
}

// The required "features" of a group: four vectors of the feature set.
void ReadFeatures(const Json& j, const FeatureSet& set, std::string_view where, LabelGroup& g) {
  if (!j.contains("features")) Fail(where, "missing \"features\"");
  const Json& features = j["features"];
  if (!features.is_array() || features.size() != static_cast<std::size_t>(kGroupSize)) {
    Fail(where, "\"features\" must hold 4 feature vectors, found " +
                    std::to_string(features.is_array() ? features.size() : 0) +
                    (features.is_array() ? "" : " (not an array)"));
  }
  for (int c = 0; c < kGroupSize; ++c) {
    g.features[static_cast<std::size_t>(c)] =
        ReadFeatureVector(features[static_cast<std::size_t>(c)], set, c, where);
  }
}

// The optional context that lets a group's features be recomputed: "map", "center",
// "heading_deg", "default" and "candidates".
void ReadContext(const Json& j, std::string_view where, LabelGroup& g) {
  if (j.contains("map")) {
    if (!j["map"].is_string())
      Fail(where, "\"map\" must be a string, found " + JsonForMessage(j["map"]));
    g.map_path = j["map"].get<std::string>();
  }
  if (j.contains("center")) g.p_W_center = Point2(j["center"], where, "center");
  if (j.contains("heading_deg"))
    g.heading_deg = FiniteNumber(j["heading_deg"], where, "heading_deg");
  if (j.contains("default")) g.p_W_default = Point2(j["default"], where, "default");
  if (j.contains("candidates")) {
    const Json& c = j["candidates"];
    if (!c.is_array() || c.size() != static_cast<std::size_t>(kGroupSize)) {
      Fail(where, "\"candidates\" must hold 4 [x, y] positions, found " + JsonForMessage(c));
    }
    std::array<Eigen::Vector2d, kGroupSize> p;
    for (int k = 0; k < kGroupSize; ++k) {
      p[static_cast<std::size_t>(k)] = Point2(c[static_cast<std::size_t>(k)], where, "candidates");
    }
    g.p_W_candidates = p;
  }
}

// The optional "source" and "seed" of a group.
void ReadProvenance(const Json& j, std::string_view where, LabelGroup& g) {
  if (j.contains("source")) {
    if (!j["source"].is_string()) {
      Fail(where, "\"source\" must be a string, found " + JsonForMessage(j["source"]));
    }
    g.source = j["source"].get<std::string>();
  }
  if (j.contains("seed")) {
    const Json& s = j["seed"];
    if (!s.is_number_unsigned()) {
      Fail(where, "\"seed\" must be a non-negative integer, found " + JsonForMessage(s));
    }
    g.seed = s.get<std::uint64_t>();
  }
}

}  // namespace

nlohmann::ordered_json LabelGroupToJson(const LabelGroup& group) {
  if (!IsPermutation(group.order)) {
    throw InputError("group order " + OrderText(group.order) + " is not a permutation of 0..3");
  }
  nlohmann::ordered_json j;
  j["leg"] = std::string(LegName(group.leg));
  j["order"] = group.order;
  const FeatureSet& set = *group.feature_set;
  if (&set != &FeatureSet::Paper()) j["feature_set"] = std::string(set.name());
  nlohmann::ordered_json features = nlohmann::ordered_json::array();
  for (int c = 0; c < kGroupSize; ++c) {
    nlohmann::ordered_json xi = nlohmann::ordered_json::array();
    const auto& f = group.features[static_cast<std::size_t>(c)];
    if (f.size() != set.size()) {
      throw InputError("group candidate " + std::to_string(c) + " has " + std::to_string(f.size()) +
                       " features, the " + std::string(set.name()) + " set " +
                       std::to_string(set.size()));
    }
    for (int k = 0; k < set.size(); ++k) {
      if (!std::isfinite(f(k))) {
        throw InputError("group feature " + std::string(set.at(k).name) + " of candidate " +
                         std::to_string(c) + " is not finite");
      }
      xi.push_back(f(k));
    }
    features.push_back(std::move(xi));
  }
  j["features"] = std::move(features);
  if (group.map_path) j["map"] = *group.map_path;
  if (group.p_W_center) {
    RequireFinite2(*group.p_W_center, "center");
    j["center"] = {group.p_W_center->x(), group.p_W_center->y()};
  }
  if (group.heading_deg) {
    if (!std::isfinite(*group.heading_deg)) {
      throw InputError("group field \"heading_deg\" is not finite");
    }
    j["heading_deg"] = *group.heading_deg;
  }
  if (group.p_W_default) {
    RequireFinite2(*group.p_W_default, "default");
    j["default"] = {group.p_W_default->x(), group.p_W_default->y()};
  }
  if (group.p_W_candidates) {
    nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
    for (const auto& p : *group.p_W_candidates) {
      RequireFinite2(p, "candidates");
      candidates.push_back({p.x(), p.y()});
    }
    j["candidates"] = std::move(candidates);
  }
  if (group.source) j["source"] = *group.source;
  if (group.seed) j["seed"] = *group.seed;
  return j;
}

LabelGroup LabelGroupFromJson(const Json& j, std::string_view where) {
  if (!j.is_object()) Fail(where, "a group must be a JSON object, found " + JsonForMessage(j));
  LabelGroup g;
  g.leg = ReadLeg(j, where);
  g.order = ReadOrder(j, where);
  if (j.contains("feature_set")) g.feature_set = ReadFeatureSet(j["feature_set"], where);
  ReadFeatures(j, *g.feature_set, where, g);
  ReadContext(j, where, g);
  ReadProvenance(j, where, g);
  return g;
}

std::vector<LabelGroup> ParseLabelGroups(std::string_view text, std::string_view what) {
  std::vector<LabelGroup> groups;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;  // blank line
    std::string where = "label file '";
    where.append(what).append("' line ").append(std::to_string(line_number));
    groups.push_back(LabelGroupFromJson(ParseJson(line, where, kMaxLabelLineBytes), where));
    groups.back().origin = where;
  }
  return groups;
}

std::vector<LabelGroup> ReadLabelGroups(const std::string& path) {
  return ParseLabelGroups(ReadWholeFile(path, "label file"), path);
}

void WriteLabelGroups(const std::string& path, const std::vector<LabelGroup>& groups) {
  std::string text;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    try {
      text += LabelGroupToJson(groups[i]).dump();
    } catch (const InputError& e) {
      throw InputError("cannot write label file '" + path + "': group " + std::to_string(i) + ": " +
                       e.what());
    }
    text += '\n';
  }
  WriteFileAtomically(
      path, [&](std::ostream& out) { out << text; }, /*binary=*/true);
}

std::vector<LabelGroup> ProjectGroups(const std::vector<LabelGroup>& groups, const FeatureSet& to,
                                      std::string_view what) {
  std::vector<LabelGroup> out;
  out.reserve(groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const LabelGroup& g = groups[i];
    const FeatureSet& from = *g.feature_set;
    if (!from.Contains(to)) {
      int missing = 0;
      while (from.IndexOf(to.at(missing).name) >= 0) ++missing;
      const std::string origin =
          g.origin.empty() ? std::string(what) + " group " + std::to_string(i + 1) : g.origin;
      throw InputError(origin + ": the group holds the " + std::string(from.name()) + " set's " +
                       std::to_string(from.size()) + " features, the " + std::string(to.name()) +
                       " set needs '" + std::string(to.at(missing).name) +
                       "' too (label with --features " + std::string(to.name()) + ")");
    }
    LabelGroup p = g;
    for (Eigen::VectorXd& xi : p.features) xi = from.Project(xi, to);
    p.feature_set = &to;
    out.push_back(std::move(p));
  }
  return out;
}

const FeatureSet& CommonFeatureSet(const std::vector<LabelGroup>& groups) {
  if (groups.empty()) return FeatureSet::Paper();
  const FeatureSet* set = groups.front().feature_set;
  for (const LabelGroup& g : groups) {
    if (g.feature_set != set) return FeatureSet::Paper();
  }
  return *set;
}

std::vector<LabelGroup> GroupsOfLeg(const std::vector<LabelGroup>& groups, Leg leg) {
  std::vector<LabelGroup> out;
  for (const auto& g : groups) {
    if (g.leg == leg) out.push_back(g);
  }
  return out;
}

}  // namespace foothold
