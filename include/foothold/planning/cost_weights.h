#pragma once
/// @file
/// The weight vectors W of the foothold cost function, one per leg (Eq. 21), the cost
/// C_foot(xi) = W^T xi of Eq. 22 (lower is better), the paper's Table 4 preset and the weights
/// JSON file of docs/LEARNING.md, "The weights file". A weights file may instead hold a boosted
/// tree ranker per leg (docs/LEARNING.md, "The boosted ranker"); its cost is the negated score of
/// the leg's TreeEnsemble, and every user of CostWeights::Cost takes either kind.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "foothold/base/leg.h"
#include "foothold/base/shipped_data.h"  // finds the shipped weights for DefaultWeightsPath
#include "foothold/planning/feature_set.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/planning/tree_ensemble.h"

namespace foothold {

/// Names of the 11 features of Eq. 20 in order (docs/FEATURES.md): FeatureSet::Paper()'s names.
inline constexpr const auto& kWeightFeatureNames = kFeatureNames;

/// The units of the raw feature vector, as a weights file's "units" text (docs/FEATURES.md).
inline constexpr std::string_view kRawFeatureUnits =
    "raw feature units: curvature dimensionless, slope/concavity/uphill in degrees, "
    "distance/lateral/forward in metres";

/// The units of the extended set's leg features, appended to kRawFeatureUnits in its files.
inline constexpr std::string_view kLegFeatureUnits =
    "stance_clearance/edge_ahead/support_margin in metres, reach_margin in degrees, "
    "support_area in square metres";

/// One leg's weight vector W (Eq. 21), one entry per feature of the weights' FeatureSet, in
/// the raw units of docs/FEATURES.md.
using WeightVector = Eigen::VectorXd;

/// The value of a weights file's "model" key for a boosted ranker (a file without the key, or
/// with "linear", holds weight vectors).
inline constexpr std::string_view kBoostedModelName = "boosted";
/// The value of "model" for weight vectors (never written: a linear file has no "model" key).
inline constexpr std::string_view kLinearModelName = "linear";
/// The format version of a boosted weights file (key "version"); other versions are refused.
inline constexpr int kBoostedFormatVersion = 1;

/// The cost-function weights of all four legs (Section 5.2: one vector per foot) plus the
/// metadata a weights file carries; or, instead of the vectors, one boosted tree ensemble per leg.
struct CostWeights {
  /// The features the weights multiply (file key "features": their names).
  const FeatureSet* features{&FeatureSet::Paper()};
  /// W_LF, W_RF, W_LB, W_RB in kAllLegs order (the column order of Table 4), each of
  /// features->size() entries. Empty vectors when `boosted` is set.
  PerLeg<WeightVector> legs{WeightVector::Zero(kFeatureCount)};
  /// The boosted ranker of each leg (file "model": "boosted"), each over the features of
  /// `features`; unset for the linear cost of Eq. 22. When set, Cost is -score of the leg's
  /// ensemble (its score is higher for a better candidate; the cost is lower).
  std::optional<PerLeg<TreeEnsemble>> boosted;

  /// All-zero weights of `set`.
  static CostWeights Zero(const FeatureSet& set);
  /// A boosted model of `set` with the ensembles `trees` (each of set.size() features; checked).
  static CostWeights Boosted(const FeatureSet& set, PerLeg<TreeEnsemble> trees);
  /// True when the cost is a boosted ranker's (`boosted` set).
  bool is_boosted() const { return boosted.has_value(); }
  /// "boosted" or "linear".
  std::string_view model_name() const {
    return is_boosted() ? kBoostedModelName : kLinearModelName;
  }
  /// The feature set.
  const FeatureSet& feature_set() const { return *features; }
  /// Where the weights come from, e.g. "paper:Table 4" or "train:labels.jsonl" (file key
  /// "source"; empty = not written).
  std::string source;
  /// Free text on the feature units the weights expect (file key "units"; empty = not written).
  std::string units;
  /// Optional training report (file key "training", a JSON object; null = not written). The
  /// train command stores per-leg C and accuracies here; nothing reads it back for scoring.
  nlohmann::json training;

  /// W of `leg` (empty for a boosted model).
  const WeightVector& ForLeg(Leg leg) const { return legs[leg]; }
  /// Mutable W of `leg`.
  WeightVector& ForLeg(Leg leg) { return legs[leg]; }
  /// C_foot(xi) = W_leg^T xi (Eq. 22), in the arbitrary units of the weights; lower is better.
  /// For a boosted model -score of the leg's ensemble (TreeEnsemble::Evaluate), also lower is
  /// better; a NaN entry goes to each split's missing side there instead of giving NaN.
  /// `xi` holds the values of feature_set() (FeatureSet::Values) in raw units. Precondition
  /// (checked): xi.size() == feature_set().size().
  double Cost(Leg leg, const Eigen::VectorXd& xi) const;
  /// The cost of one candidate from its computed values (the leg features needed when
  /// feature_set().needs_leg_features()); for the paper set a plain dot product with *c.xi (or
  /// the ensemble evaluated on *c.xi), no allocation.
  double Cost(Leg leg, const CandidateValues& c) const;
  /// costs[k] = Cost(leg, candidates[k]) for every candidate, the same values bit for bit; a
  /// boosted model scores them all at once (FlatTreeEnsemble).
  void Costs(Leg leg, std::span<const CandidateValues> candidates, double* costs) const;
};

/// The weights published in the paper's Table 4, applied as published (docs/LEARNING.md, "The
/// weights file"). The paper does not state the units of its features; this project reads them as
/// the raw units of kWeightFeatureNames (degrees, metres).
CostWeights PaperWeights();

/// The file that LoadWeightsOrPreset("default") reads: the environment variable
/// FOOTHOLD_DEFAULT_WEIGHTS when set and not empty (the file need not exist); else the first
/// "weights/default.json" of ShippedDataPlaces that exists (shipped_data.h: the build's file, the
/// CMake cache variable FOOTHOLD_DEFAULT_WEIGHTS_FILE, for a program of the build tree, else
/// <prefix>/share/foothold/weights/default.json found at run time); else empty.
std::string DefaultWeightsPath();

/// Serialises `weights` as the weights JSON object of docs/LEARNING.md, "The weights file":
/// {"features":[n names],"legs":{"LF":[n],"RF":[n],"LB":[n],"RB":[n]}} plus "source",
/// "units" and "training" when set, keys in that order and legs in kAllLegs order. Throws
/// InputError if any weight is not finite. A boosted model (docs/LEARNING.md, "The boosted
/// ranker") is {"model":"boosted","version":1,"features":[n names],"legs":{"LF":{"base_score":b,
/// "trees":[{"nodes":[node,...]},...]},...}} plus the same optional keys; a split node is
/// [feature, threshold, left, right, missing_left], a leaf [value]. Throws InputError naming the
/// leg when an ensemble is invalid (TreeEnsemble::Validate).
nlohmann::ordered_json WeightsToJson(const CostWeights& weights);

/// The text SaveWeights writes: WeightsToJson indented by 2 and a newline; in a boosted file each
/// tree's node array on one line.
std::string WeightsToText(const CostWeights& weights);

/// Parses a weights JSON object. `what` names the input in error messages (e.g. a file path);
/// `text`, when given, is the file's text, used to name the line of a bad feature name.
/// Throws InputError when "features" is missing or is not the names of a FeatureSet in its
/// order (FeatureSet::FromNames: an unknown feature or another order is named), when a leg is
/// missing or unknown, when a leg's vector does not have one entry per feature, or when an entry
/// is not a finite number. Keys other than model, version, features, legs, source, units and
/// training are ignored. Files written before feature sets existed list the paper's 11 names and
/// load as the paper set. "model" absent or "linear": weight vectors; "boosted": "version" must
/// be kBoostedFormatVersion and each leg an ensemble as WeightsToJson writes it, valid by
/// TreeEnsemble::Validate (the message names the leg, tree and node); any other "model" throws.
CostWeights WeightsFromJson(const nlohmann::json& j, std::string_view what,
                            std::string_view text = {});

/// Largest weights file read [bytes]. A linear file foothold writes is about 7 kB (44 weights,
/// the feature names and the training report; data/weights/default.json); a boosted file of the
/// default options (4 legs x 1000 trees of depth 2) about 0.9 MB, and one of 4 x 2000 trees of
/// depth 6 would be about 20 MB. 32 MiB bounds the memory a wrong file (a point cloud given as
/// --weights) can take (nlohmann's tree of it is about ten times the text) while leaving room
/// for large boosted models; an ensemble is bounded further by kMaxEnsembleNodes.
inline constexpr std::size_t kMaxWeightsFileBytes = 32 * 1024 * 1024;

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
