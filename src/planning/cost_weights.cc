#include "foothold/planning/cost_weights.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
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

}  // namespace

CostWeights CostWeights::Zero(const FeatureSet& set) {
  CostWeights w;
  w.features = &set;
  for (WeightVector& v : w.legs) v = WeightVector::Zero(set.size());
  return w;
}

double CostWeights::Cost(Leg leg, const Eigen::VectorXd& xi) const {
  const WeightVector& w = ForLeg(leg);
  FOOTHOLD_CHECK(xi.size() == w.size(),
                 "a cost of " << xi.size() << " features with weights of " << w.size());
  return w.dot(xi);
}

double CostWeights::Cost(Leg leg, const CandidateValues& c) const {
  const WeightVector& w = ForLeg(leg);
  const FeatureSet& set = *features;
  if (set.size() == kFeatureCount && &set == &FeatureSet::Paper()) {
    return w.head<kFeatureCount>().dot(*c.xi);  // Eq. 22
  }
  double cost = 0.0;
  for (int k = 0; k < set.size(); ++k) cost += w(k) * set.at(k).value(c);  // Eq. 22
  return cost;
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
  j["features"] = set.names();
  nlohmann::ordered_json legs = nlohmann::ordered_json::object();
  for (Leg leg : kAllLegs) {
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
  for (Leg leg : kAllLegs) {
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

void SaveWeights(const std::string& path, const CostWeights& weights) {
  nlohmann::ordered_json j;
  try {
    j = WeightsToJson(weights);
  } catch (const InputError& e) {
    throw InputError("cannot write weights file " + Quote(path) + ": " + e.what());
  }
  // nlohmann writes doubles in the shortest form that parses back to the same value.
  const std::string text = j.dump(2) + "\n";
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
