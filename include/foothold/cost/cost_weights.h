#pragma once
/// @file
/// The weight vectors W of the foothold cost function, one per leg (Eq. 21), the cost
/// C_foot(xi) = W^T xi of Eq. 22 (lower is better), the paper's Table 4 preset and the weights
/// JSON file of docs/LEARNING.md, "The weights file".

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "foothold/core/leg.h"
#include "foothold/features/feature_vector.h"

namespace foothold {

/// Names of the entries of xi in order (docs/FEATURES.md), as written in the "features" array of
/// a weights file: the feature part's kFeatureNames. Units: curvature is dimensionless,
/// slope/concavity/uphill are degrees, distance/lateral/forward are metres.
inline constexpr const auto& kWeightFeatureNames = kFeatureNames;

/// The units of the raw feature vector, as a weights file's "units" text (docs/FEATURES.md).
inline constexpr std::string_view kRawFeatureUnits =
    "raw feature units: curvature dimensionless, slope/concavity/uphill in degrees, "
    "distance/lateral/forward in metres";

/// One leg's weight vector W (Eq. 21), in the raw feature units of kWeightFeatureNames. The same
/// Eigen type as FeatureVector; a separate name because a weight is not a feature.
using WeightVector = Eigen::Matrix<double, kFeatureCount, 1>;

/// The cost-function weights of all four legs (Section 5.2: one vector per foot) plus the
/// metadata a weights file carries.
struct CostWeights {
  /// W_LF, W_RF, W_LB, W_RB in kAllLegs order (the column order of Table 4).
  std::array<WeightVector, 4> legs{WeightVector::Zero(), WeightVector::Zero(), WeightVector::Zero(),
                                   WeightVector::Zero()};
  /// Where the weights come from, e.g. "paper:Table 4" or "train:labels.jsonl" (file key
  /// "source"; empty = not written).
  std::string source;
  /// Free text on the feature units the weights expect (file key "units"; empty = not written).
  std::string units;
  /// Optional training report (file key "training", a JSON object; null = not written). The
  /// train command stores per-leg C and accuracies here; nothing reads it back for scoring.
  nlohmann::json training;

  /// W of `leg`.
  const WeightVector& ForLeg(Leg leg) const {
    return legs[static_cast<std::size_t>(LegIndex(leg))];
  }
  /// Mutable W of `leg`.
  WeightVector& ForLeg(Leg leg) { return legs[static_cast<std::size_t>(LegIndex(leg))]; }
  /// C_foot(xi) = W_leg^T xi (Eq. 22), in the arbitrary units of the weights; lower is better.
  /// `xi` is in the raw units of kWeightFeatureNames.
  double Cost(Leg leg, const FeatureVector& xi) const { return ForLeg(leg).dot(xi); }
};

/// The weights published in the paper's Table 4, applied as published (docs/LEARNING.md, "The weights file"). The
/// paper does not state the units of its features; this project reads them as the raw units of
/// kWeightFeatureNames (degrees, metres).
CostWeights PaperWeights();

/// The file that LoadWeightsOrPreset("default") reads: the environment variable
/// FOOTHOLD_DEFAULT_WEIGHTS when set and not empty; else the build's shipped weights file (the
/// CMake cache variable FOOTHOLD_DEFAULT_WEIGHTS_FILE, data/weights/default.json) if it exists;
/// else the installed copy (<prefix>/share/foothold/weights/default.json) if it exists; else the
/// build's path. The file need not exist.
std::string DefaultWeightsPath();

/// Serialises `weights` as the weights JSON object of docs/LEARNING.md, "The weights file":
/// {"features":[11 names],"legs":{"LF":[11],"RF":[11],"LB":[11],"RB":[11]}} plus "source",
/// "units" and "training" when set, keys in that order and legs in kAllLegs order. Throws
/// InputError if any weight is not finite.
nlohmann::ordered_json WeightsToJson(const CostWeights& weights);

/// Parses a weights JSON object. `what` names the input in error messages (e.g. a file path).
/// Throws InputError when "features" is missing or differs from kWeightFeatureNames, when a leg
/// is missing or unknown, when a leg's vector does not have 11 entries, or when an entry is not a
/// finite number. Keys other than features, legs, source, units and training are ignored.
CostWeights WeightsFromJson(const nlohmann::json& j, std::string_view what);

/// Largest weights file read [bytes]. A file foothold writes is about 7 kB (44 weights, the
/// feature names and the training report; data/weights/default.json); 1 MiB bounds the memory a
/// wrong file (a point cloud given as
/// --weights) can take while leaving room for long training reports.
inline constexpr std::size_t kMaxWeightsFileBytes = 1024 * 1024;

/// Parses the text of a weights file (ParseJson, then WeightsFromJson). `what` names the input
/// (e.g. its path). InputError naming it when the text is longer than kMaxWeightsFileBytes, nests
/// deeper than kMaxJsonDepth, is not JSON or is invalid; messages quote at most kMaxQuotedChars
/// of a value.
CostWeights ParseWeights(std::string_view text, std::string_view what);

/// Reads a weights file (see ParseWeights); InputError naming `path` if it is missing, larger
/// than kMaxWeightsFileBytes (checked before reading), not JSON or invalid.
CostWeights LoadWeights(const std::string& path);

/// Writes `weights` to `path` atomically (no partial file), numbers in nlohmann's shortest
/// round-trip format so that LoadWeights gives back the same doubles bit for bit. InputError
/// naming `path` if a weight is not finite or the file cannot be written.
void SaveWeights(const std::string& path, const CostWeights& weights);

/// Resolves a --weights value: "paper" gives PaperWeights(); "default" reads
/// DefaultWeightsPath() and throws InputError ("no shipped weights") when that file does not
/// exist; anything else is a weights file path for LoadWeights (a missing one throws InputError
/// "... does not exist; the presets are: paper, default").
CostWeights LoadWeightsOrPreset(std::string_view spec);

}  // namespace foothold
