#include "foothold/planning/cost_weights.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/json_parse.h"
#include "foothold/base/shipped_data.h"

#ifndef FOOTHOLD_DEFAULT_WEIGHTS_FILE
#define FOOTHOLD_DEFAULT_WEIGHTS_FILE ""
#endif

namespace foothold {
namespace {

// The shipped weights below share/foothold.
constexpr std::string_view kShippedWeightsItem = "weights/default.json";

// Built with append (not "'" + string) to dodge a GCC 12 -Wrestrict false positive.
std::string Quote(std::string_view what) {
  std::string quoted;
  quoted.reserve(what.size() + 2);
  quoted.append(1, '\'').append(what).append(1, '\'');
  return quoted;
}

// The 1-based line of each entry of the "features" array in `text`, found by searching the
// quoted names in turn after the key; empty when `text` is empty or a name is not found.
std::vector<int> FeatureLines(std::string_view text, const std::vector<std::string>& names) {
  std::vector<int> lines;
  std::size_t pos = text.find("\"features\"");
  if (text.empty() || pos == std::string_view::npos) return lines;
  for (const std::string& name : names) {
    const std::string quoted = "\"" + name + "\"";
    const std::size_t at = text.find(quoted, pos + 1);
    if (at == std::string_view::npos) return {};
    lines.push_back(1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')));
    pos = at + quoted.size() - 1;
  }
  return lines;
}

// Largest feature set a boosted cost is evaluated on without allocation (stack buffer).
constexpr int kMaxStackFeatures = 64;

// "weights 'x' leg LF".
std::string LegWhere(const std::string& where, Leg leg) {
  return where + " leg " + std::string(LegName(leg));
}

// One node as written: [feature, threshold, left, right, missing_left] or [value].
nlohmann::ordered_json NodeToJson(const TreeNode& node) {
  if (node.is_leaf()) return nlohmann::ordered_json::array({static_cast<double>(node.value)});
  return nlohmann::ordered_json::array({node.feature, static_cast<double>(node.threshold),
                                        node.left, node.right, node.missing_left});
}

nlohmann::ordered_json EnsembleToJson(const TreeEnsemble& e) {
  nlohmann::ordered_json trees = nlohmann::ordered_json::array();
  for (const Tree& tree : e.trees) {
    nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
    for (const TreeNode& node : tree.nodes) nodes.push_back(NodeToJson(node));
    trees.push_back({{"nodes", std::move(nodes)}});
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["base_score"] = static_cast<double>(e.base_score);
  j["trees"] = std::move(trees);
  return j;
}

// A finite number of the file as float32 (the ensembles' type); InputError naming `where`.
float FloatOf(const nlohmann::json& x, const std::string& where, std::string_view what) {
  if (!x.is_number() || !std::isfinite(x.get<double>()) ||
      !std::isfinite(static_cast<float>(x.get<double>()))) {
    throw InputError(where + " has a " + std::string(what) + " " + JsonForMessage(x) +
                     " that is not a finite float32 number");
  }
  return static_cast<float>(x.get<double>());
}

// An integer of the file in [-2^31, 2^31); InputError naming `where`.
int IntOf(const nlohmann::json& x, const std::string& where, std::string_view what) {
  if (!x.is_number_integer() || x.get<std::int64_t>() < std::numeric_limits<int>::min() ||
      x.get<std::int64_t>() > std::numeric_limits<int>::max()) {
    throw InputError(where + " has a " + std::string(what) + " " + JsonForMessage(x) +
                     " that is not an integer");
  }
  return static_cast<int>(x.get<std::int64_t>());
}

TreeNode NodeFromJson(const nlohmann::json& j, const std::string& where) {
  TreeNode node;
  if (j.is_array() && j.size() == 1) {
    node.value = FloatOf(j.at(0), where, "leaf value");
    return node;
  }
  if (!j.is_array() || j.size() != 5) {
    throw InputError(where + " is " + JsonForMessage(j) +
                     ", not a leaf [value] or a split [feature, threshold, left, right, "
                     "missing_left]");
  }
  node.feature = IntOf(j.at(0), where, "feature");
  if (node.feature < 0) {
    throw InputError(where + " splits on feature " + std::to_string(node.feature));
  }
  node.threshold = FloatOf(j.at(1), where, "threshold");
  node.left = IntOf(j.at(2), where, "left child");
  node.right = IntOf(j.at(3), where, "right child");
  if (!j.at(4).is_boolean()) {
    throw InputError(where + " has a missing_left " + JsonForMessage(j.at(4)) +
                     " that is not true or false");
  }
  node.missing_left = j.at(4).get<bool>();
  return node;
}

TreeEnsemble EnsembleFromJson(const nlohmann::json& j, const std::string& where,
                              const FeatureSet& set) {
  if (!j.is_object()) {
    throw InputError(where + " is " + JsonForMessage(j) +
                     ", not an object {\"base_score\":b,\"trees\":[...]}");
  }
  TreeEnsemble e;
  e.feature_count = set.size();
  if (!j.contains("base_score")) throw InputError(where + " has no \"base_score\"");
  e.base_score = FloatOf(j.at("base_score"), where, "base_score");
  if (!j.contains("trees") || !j.at("trees").is_array()) {
    throw InputError(where + " has no \"trees\" array");
  }
  const auto& trees = j.at("trees");
  if (trees.size() > kMaxTrees) {
    throw InputError(where + " has " + std::to_string(trees.size()) +
                     " trees, more than the limit of " + std::to_string(kMaxTrees));
  }
  std::size_t total = 0;
  e.trees.resize(trees.size());
  for (std::size_t t = 0; t < trees.size(); ++t) {
    const std::string tree_where = where + " tree " + std::to_string(t);
    const auto& tree = trees.at(t);
    if (!tree.is_object() || !tree.contains("nodes") || !tree.at("nodes").is_array()) {
      throw InputError(tree_where + " is not an object with a \"nodes\" array");
    }
    const auto& nodes = tree.at("nodes");
    total += nodes.size();
    if (nodes.size() > kMaxTreeNodes || total > kMaxEnsembleNodes) {
      throw InputError(tree_where + " has " + std::to_string(nodes.size()) +
                       " nodes, over the limit of " + std::to_string(kMaxTreeNodes) +
                       " per tree or " + std::to_string(kMaxEnsembleNodes) + " in all");
    }
    e.trees[t].nodes.reserve(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      e.trees[t].nodes.push_back(
          NodeFromJson(nodes.at(i), tree_where + " node " + std::to_string(i)));
    }
  }
  e.Validate(where, set.size());
  return e;
}

// The "legs" of a boosted file.
PerLeg<TreeEnsemble> BoostedLegsFromJson(const nlohmann::json& j, const std::string& where,
                                         const FeatureSet& set) {
  if (!j.contains("version")) {
    throw InputError(where + " is a boosted model without a \"version\" (this build reads " +
                     std::to_string(kBoostedFormatVersion) + ")");
  }
  const auto& version = j.at("version");
  if (!version.is_number_integer() || version.get<std::int64_t>() != kBoostedFormatVersion) {
    throw InputError(where + " is a boosted model of version " + JsonForMessage(version) +
                     "; this build reads version " + std::to_string(kBoostedFormatVersion));
  }
  const auto& legs = j.at("legs");
  PerLeg<TreeEnsemble> out;
  for (Leg leg : kAllLegs) {
    const std::string name(LegName(leg));
    if (!legs.contains(name)) throw InputError(where + " has no trees for leg " + name);
    out[leg] = EnsembleFromJson(legs.at(name), LegWhere(where, leg), set);
  }
  return out;
}

// The file text of a weights JSON object: indented by 2 and a newline; in a boosted model each
// tree's "nodes" array on one line (dump(2) alone gives every number a line of its own). Each
// array is swapped for a one-character placeholder string, dumped as "\u0001" (no other string
// before the trees can hold a control character: feature names are the registry's), and the
// placeholders are replaced in order.
std::string TextOf(nlohmann::ordered_json j) {
  if (!j.contains("model")) return j.dump(2) + "\n";
  std::vector<std::string> rows;
  for (auto& [leg, ensemble] : j.at("legs").items()) {
    for (auto& tree : ensemble.at("trees")) {
      rows.push_back(tree.at("nodes").dump());
      tree["nodes"] = std::string(1, '\x01');
    }
  }
  const std::string text = j.dump(2);
  const std::string token = "\"\\u0001\"";
  std::string out;
  out.reserve(text.size() + 64 * rows.size());
  std::size_t pos = 0;
  for (const std::string& row : rows) {
    const std::size_t at = text.find(token, pos);
    FOOTHOLD_CHECK(at != std::string::npos, "a tree placeholder is missing");
    out.append(text, pos, at - pos).append(row);
    pos = at + token.size();
  }
  out.append(text, pos, std::string::npos).append(1, '\n');
  return out;
}

}  // namespace

CostWeights CostWeights::Zero(const FeatureSet& set) {
  CostWeights w;
  w.features = &set;
  for (WeightVector& v : w.legs) v = WeightVector::Zero(set.size());
  return w;
}

CostWeights CostWeights::Boosted(const FeatureSet& set, PerLeg<TreeEnsemble> trees) {
  CostWeights w;
  w.features = &set;
  for (Leg leg : kAllLegs) {
    FOOTHOLD_CHECK(trees[leg].feature_count == set.size(),
                   "leg " << LegName(leg) << " has trees of " << trees[leg].feature_count
                          << " features for a set of " << set.size());
    w.legs[leg] = WeightVector();
  }
  w.boosted = std::move(trees);
  return w;
}

double CostWeights::Cost(Leg leg, const Eigen::VectorXd& xi) const {
  if (boosted) {
    FOOTHOLD_CHECK(
        xi.size() == feature_set().size(),
        "a cost of " << xi.size() << " features with a boosted model of " << feature_set().size());
    return -(*boosted)[leg].Evaluate(xi);  // higher score = better = lower cost
  }
  const WeightVector& w = ForLeg(leg);
  FOOTHOLD_CHECK(xi.size() == w.size(),
                 "a cost of " << xi.size() << " features with weights of " << w.size());
  return w.dot(xi);
}

double CostWeights::Cost(Leg leg, const CandidateValues& c) const {
  const FeatureSet& set = *features;
  if (boosted) {
    const TreeEnsemble& e = (*boosted)[leg];
    if (&set == &FeatureSet::Paper()) return -e.Evaluate(c.xi->data(), kFeatureCount);
    FOOTHOLD_CHECK(set.size() <= kMaxStackFeatures, "a feature set of " << set.size());
    std::array<double, kMaxStackFeatures> values;
    for (int k = 0; k < set.size(); ++k) values[static_cast<std::size_t>(k)] = set.at(k).value(c);
    return -e.Evaluate(values.data(), set.size());  // higher score = better = lower cost
  }
  const WeightVector& w = ForLeg(leg);
  if (set.size() == kFeatureCount && &set == &FeatureSet::Paper()) {
    return w.head<kFeatureCount>().dot(*c.xi);  // Eq. 22
  }
  double cost = 0.0;
  for (int k = 0; k < set.size(); ++k) cost += w(k) * set.at(k).value(c);  // Eq. 22
  return cost;
}

void CostWeights::Costs(Leg leg, std::span<const CandidateValues> candidates, double* costs) const {
  if (!boosted) {
    for (std::size_t k = 0; k < candidates.size(); ++k) costs[k] = Cost(leg, candidates[k]);
    return;
  }
  const FeatureSet& set = *features;
  const std::size_t n = candidates.size();
  std::vector<double> x(static_cast<std::size_t>(set.size()) * n);  // feature-major
  for (int f = 0; f < set.size(); ++f) {
    double* row = x.data() + static_cast<std::size_t>(f) * n;
    for (std::size_t k = 0; k < n; ++k) row[k] = set.at(f).value(candidates[k]);
  }
  FlatTreeEnsemble((*boosted)[leg]).Evaluate(x.data(), n, n, costs);
  for (std::size_t k = 0; k < n; ++k) costs[k] = -costs[k];  // higher score = lower cost
}

CostWeights PaperWeights() {
  CostWeights w;
  // Table 4 of the paper, one row per feature index (Eq. 20), columns W_LF, W_RF, W_LB, W_RB.
  // Each row below is {LF, RF, LB, RB} of that Table 4 row, copied as published.
  constexpr double kTable4[kFeatureCount][4] = {
      {3.78e-5, 1.77e-5, 3.86e-6, 7.87e-6},      // Table 4 row 1: curvature, r = 2 cm
      {3.46e-4, 2.90e-4, 4.60e-4, 4.67e-4},      // Table 4 row 2: slope, r = 2 cm
      {-1.91e-4, -1.95e-4, 4.83e-5, 9.17e-6},    // Table 4 row 3: concave/convex, r = 2 cm
      {1.46e-4, -3.89e-5, -1.65e-4, 1.37e-4},    // Table 4 row 4: uphill/downhill, r = 2 cm
      {1.88e-5, 2.99e-5, 2.63e-5, 2.58e-5},      // Table 4 row 5: curvature, r = 5 cm
      {3.39e-4, 3.88e-4, 3.68e-4, 4.65e-4},      // Table 4 row 6: slope, r = 5 cm
      {-0.98e-4, -2.17e-4, -2.37e-5, -8.65e-6},  // Table 4 row 7: concave/convex, r = 5 cm
      {9.56e-5, 3.25e-5, -1.29e-4, -1.48e-4},    // Table 4 row 8: uphill/downhill, r = 5 cm
      {1.68e-5, 3.76e-6, 1.58e-5, -8.64e-6},     // Table 4 row 9: distance to default foothold
      {1.67e-6, -1.13e-5, -6.89e-6, -1.66e-5},   // Table 4 row 10: lateral (y in O_d)
      {1.70e-6, 4.67e-6, 5.77e-6, 1.33e-5},      // Table 4 row 11: forward (x in O_d)
  };
  for (int row = 0; row < kFeatureCount; ++row) {
    for (const Leg leg : kAllLegs) w.legs[leg](row) = kTable4[row][LegIndex(leg)];
  }
  w.source = "paper:Table 4 (Li et al., Sensors 2019)";
  w.units = "as published; the paper does not state its feature units (read here as " +
            std::string(kRawFeatureUnits) + ")";
  return w;
}

std::string DefaultWeightsPath() {
  if (const char* env = std::getenv("FOOTHOLD_DEFAULT_WEIGHTS"); env != nullptr && *env != '\0') {
    return env;
  }
  const auto found = FindShippedData(kShippedWeightsItem, FOOTHOLD_DEFAULT_WEIGHTS_FILE);
  return found ? found->path : std::string();
}

nlohmann::ordered_json WeightsToJson(const CostWeights& weights) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const FeatureSet& set = weights.feature_set();
  if (weights.is_boosted()) {
    j["model"] = std::string(kBoostedModelName);
    j["version"] = kBoostedFormatVersion;
  }
  j["features"] = set.names();
  nlohmann::ordered_json legs = nlohmann::ordered_json::object();
  for (Leg leg : kAllLegs) {
    if (weights.is_boosted()) {
      const TreeEnsemble& e = (*weights.boosted)[leg];
      e.Validate("the trees of leg " + std::string(LegName(leg)), set.size());
      if (e.feature_count != set.size()) {
        throw InputError("the trees of leg " + std::string(LegName(leg)) + " have " +
                         std::to_string(e.feature_count) + " features, the set " +
                         std::to_string(set.size()));
      }
      legs[std::string(LegName(leg))] = EnsembleToJson(e);
      continue;
    }
    nlohmann::ordered_json v = nlohmann::ordered_json::array();
    const WeightVector& w = weights.ForLeg(leg);
    FOOTHOLD_CHECK(w.size() == set.size(), "leg " << LegName(leg) << " has " << w.size()
                                                  << " weights for " << set.size() << " features");
    for (int k = 0; k < set.size(); ++k) {
      if (!std::isfinite(w(k))) {
        std::ostringstream msg;
        msg << "weight " << set.at(k).name << " of leg " << LegName(leg) << " is not finite ("
            << w(k) << ")";
        throw InputError(msg.str());
      }
      v.push_back(w(k));
    }
    legs[std::string(LegName(leg))] = std::move(v);
  }
  j["legs"] = std::move(legs);
  if (!weights.source.empty()) j["source"] = weights.source;
  if (!weights.units.empty()) j["units"] = weights.units;
  if (!weights.training.is_null()) j["training"] = weights.training;
  return j;
}

CostWeights WeightsFromJson(const nlohmann::json& j, std::string_view what, std::string_view text) {
  const std::string where = "weights " + Quote(what);
  if (!j.is_object()) throw InputError(where + " is not a JSON object");
  bool boosted = false;
  if (j.contains("model")) {
    const auto& model = j.at("model");
    if (model.is_string() && model.get<std::string>() == kBoostedModelName) {
      boosted = true;
    } else if (!model.is_string() || model.get<std::string>() != kLinearModelName) {
      throw InputError(where + " has the model " + JsonForMessage(model) + "; expected \"" +
                       std::string(kLinearModelName) + "\" or \"" + std::string(kBoostedModelName) +
                       "\"");
    }
  }
  // Feature names: the file must say which features its weights multiply, in a set's order.
  if (!j.contains("features")) throw InputError(where + " has no \"features\" array");
  const auto& features = j.at("features");
  if (!features.is_array()) {
    throw InputError(where + " has a \"features\" entry that is not an array of names: " +
                     JsonForMessage(features));
  }
  if (features.size() > FeatureRegistry().size()) {
    throw InputError(where + " lists " + std::to_string(features.size()) +
                     " features, more than the " + std::to_string(FeatureRegistry().size()) +
                     " known ones: " + JsonForMessage(features));
  }
  std::vector<std::string> names;
  for (std::size_t k = 0; k < features.size(); ++k) {
    const auto& name = features.at(k);
    if (!name.is_string()) {
      throw InputError(where + " has feature " + std::to_string(k + 1) + " " +
                       JsonForMessage(name) + ", not a name");
    }
    names.push_back(name.get<std::string>());
  }
  const std::vector<int> lines = FeatureLines(text, names);
  const FeatureSet& set = FeatureSet::FromNames(names, where, lines);
  if (!j.contains("legs") || !j.at("legs").is_object()) {
    throw InputError(where + " has no \"legs\" object");
  }
  const auto& legs = j.at("legs");
  for (const auto& [key, value] : legs.items()) {
    if (!ParseLeg(key) || std::string(LegName(*ParseLeg(key))) != key) {
      throw InputError(where + " has an unknown leg \"" + key + "\" (expected " +
                       JoinEnumNames(kLegNames, ", ") + ")");
    }
  }
  CostWeights w = CostWeights::Zero(set);
  if (boosted) w = CostWeights::Boosted(set, BoostedLegsFromJson(j, where, set));
  for (Leg leg : kAllLegs) {
    if (boosted) break;
    const std::string name(LegName(leg));
    if (!legs.contains(name)) throw InputError(where + " has no weights for leg " + name);
    const auto& v = legs.at(name);
    if (!v.is_array() || v.size() != static_cast<std::size_t>(set.size())) {
      throw InputError(where + " must give " + std::to_string(set.size()) + " numbers for leg " +
                       name + " (one per feature of the " + std::string(set.name()) +
                       " set), found " + JsonForMessage(v));
    }
    for (int k = 0; k < set.size(); ++k) {
      const auto& x = v.at(static_cast<std::size_t>(k));
      if (!x.is_number() || !std::isfinite(x.get<double>())) {
        throw InputError(where + " has a non-finite or non-numeric weight " + JsonForMessage(x) +
                         " for leg " + name + " feature " + std::string(set.at(k).name));
      }
      w.ForLeg(leg)(k) = x.get<double>();
    }
  }
  if (j.contains("source")) {
    if (!j.at("source").is_string()) throw InputError(where + " has a non-string \"source\"");
    w.source = j.at("source").get<std::string>();
  }
  if (j.contains("units")) {
    if (!j.at("units").is_string()) throw InputError(where + " has a non-string \"units\"");
    w.units = j.at("units").get<std::string>();
  }
  if (j.contains("training")) {
    if (!j.at("training").is_object()) {
      throw InputError(where + " has a \"training\" entry that is not an object");
    }
    w.training = j.at("training");
  }
  return w;
}

CostWeights ParseWeights(std::string_view text, std::string_view what) {
  return WeightsFromJson(ParseJson(text, "weights file " + Quote(what), kMaxWeightsFileBytes), what,
                         text);
}

CostWeights LoadWeights(const std::string& path) {
  return ParseWeights(ReadWholeFile(path, "weights file", kMaxWeightsFileBytes), path);
}

std::string WeightsToText(const CostWeights& weights) {
  return TextOf(WeightsToJson(weights));
}

void SaveWeights(const std::string& path, const CostWeights& weights) {
  nlohmann::ordered_json j;
  try {
    j = WeightsToJson(weights);
  } catch (const InputError& e) {
    throw InputError("cannot write weights file " + Quote(path) + ": " + e.what());
  }
  // nlohmann writes doubles in the shortest form that parses back to the same value.
  const std::string text = TextOf(std::move(j));
  WriteFileAtomically(
      path, [&](std::ostream& out) { out << text; }, /*binary=*/false);
}

CostWeights LoadWeightsOrPreset(std::string_view spec) {
  if (spec == "paper") return PaperWeights();
  if (spec == "default") {
    const std::string path = DefaultWeightsPath();
    std::error_code ec;
    if (path.empty()) {
      throw InputError("--weights default: no shipped weights at " +
                       ShippedDataPlacesText(kShippedWeightsItem, FOOTHOLD_DEFAULT_WEIGHTS_FILE) +
                       "; give --weights paper or a weights file, or set " + kShareDirVariable +
                       " to the installed share/foothold folder");
    }
    if (!std::filesystem::exists(path, ec)) {
      throw InputError("--weights default: no shipped weights at " + Quote(path) +
                       "; give --weights paper or a weights file");
    }
    return LoadWeights(path);
  }
  if (spec.empty()) throw InputError("--weights is empty; give paper, default or a file path");
  // A mistyped preset ("papr") is a missing file: the message names the presets.
  std::error_code ec;
  if (!std::filesystem::exists(std::string(spec), ec)) {
    throw InputError("weights file " + Quote(spec) +
                     " does not exist; the presets are: paper, default");
  }
  return LoadWeights(std::string(spec));
}

}  // namespace foothold
