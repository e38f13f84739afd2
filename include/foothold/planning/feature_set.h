#pragma once
/// @file
/// The registry of candidate features and the feature sets built from it (docs/FEATURES.md,
/// "Feature sets"). Every feature a cost can weigh is one FeatureDefinition here: its name (as
/// written in weights and label files), unit, group, the paper's symbol where it has one, and how
/// its value is read from the computed values of a candidate (CandidateValues). A FeatureSet is
/// an ordered list of registered features: `paper` (the 11 of Eq. 20) and `extended` (the 11 and
/// the leg and stance features). Weights files name their features; selection, learning,
/// evaluation, the label tools and the Python module follow the set those names give.

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/planning/feature_vector.h"

namespace foothold {

/// The next support triangle of a candidate (NextSupportTriangle in select/leg_features.h).
struct SupportTriangleFeature {
  /// Area of the triangle [m^2], >= 0.
  double area_m2{0.0};
  /// Signed distance of the body centre's ground projection to the triangle's boundary [m]:
  /// positive inside (the distance to the nearest edge), negative outside (minus the distance to
  /// the triangle), 0 on an edge.
  double com_margin_m{0.0};
};

/// The leg and stance features of one candidate (computed by ComputeLegFeatures,
/// select/leg_features.h; docs/FEATURES.md, "Leg and stance features").
struct LegFeatures {
  double stance_clearance_m{0.0};     ///< StanceClearance [m].
  double reach_margin_deg{0.0};       ///< ReachMargin [deg].
  bool reachable{false};              ///< Inverse kinematics within the limits at every pose.
  double edge_distance_ahead_m{0.0};  ///< EdgeDistanceAhead [m].
  SupportTriangleFeature support;     ///< NextSupportTriangle (body centre: the pose's centre).
};

/// Where a feature's value comes from.
enum class FeatureGroup {
  kTerrain,   ///< f1..f4 at one radius (Eq. 12-19), read from the FeatureVector.
  kPosition,  ///< f1p..f3p (Section 4.2), read from the FeatureVector.
  kLeg,       ///< The leg and the stance (ours), read from LegFeatures.
};

/// The computed values of one candidate that every registered feature is read from. `leg` may be
/// null when no feature of the set in use needs it (FeatureSet::needs_leg_features()).
struct CandidateValues {
  const FeatureVector* xi{nullptr};  ///< The 11 features of Eq. 20.
  const LegFeatures* leg{nullptr};   ///< The leg and stance features.
};

/// shank_sweep's reach [m]: a back leg's knee points forward, so over the second half of the
/// stance the shank sweeps forward by about half the walk's 0.20 m stride relative to the foot
/// (docs/EXPERT.md, rule 3; LegFeatureOptions::stance_travel_m). Ours.
inline constexpr double kShankSweepM = 0.10;
/// distance_steps' step [m]: the expert's tolerance on the distance to the default foothold
/// (docs/EXPERT.md, rule 6). Ours.
inline constexpr double kDistanceStepM = 0.02;
/// Index of the distance to the default foothold in the vector of Eq. 20 (lambda_9).
inline constexpr int kDistanceIndex = 8;

/// One registered feature.
struct FeatureDefinition {
  std::string_view name;          ///< Name in weights and label files, e.g. "slope_2cm".
  std::string_view unit;          ///< "1" (dimensionless), "deg", "m" or "m^2".
  FeatureGroup group;             ///< Which computation gives it.
  std::string_view paper_symbol;  ///< "lambda_1".."lambda_11" of Eq. 21; empty when ours.
  std::string_view description;   ///< One line for help texts and the label page.
  /// The feature's value from a candidate's computed values. Precondition: the pointer its group
  /// needs is set.
  double (*value)(const CandidateValues&);
};

/// Every registered feature, in the order of the `extended` set (the 11 of Eq. 20 first).
std::span<const FeatureDefinition> FeatureRegistry();

/// The registered feature named `name`, or null.
const FeatureDefinition* FindFeature(std::string_view name);

/// An ordered list of registered features; only the sets below exist, so a set is referred to by
/// reference or pointer and compared by address.
class FeatureSet {
 public:
  /// The 11 features of Eq. 20 in their order (kFeatureNames): the paper's set.
  static const FeatureSet& Paper();
  /// The 11 of Eq. 20 followed by the leg and stance features (docs/FEATURES.md).
  static const FeatureSet& Extended();
  /// The extended set followed by the features from which the expert's thresholds can be read
  /// linearly (docs/FEATURES.md, "Threshold features (the rules set)").
  static const FeatureSet& Rules();
  /// Every set, `paper` first.
  static std::span<const FeatureSet* const> All();
  /// The set named `name` ("paper", "extended" or "rules"); UsageError naming `option` and the
  /// choices otherwise.
  static const FeatureSet& ByName(std::string_view name, std::string_view option);
  /// The set whose feature names are exactly `names` in order. InputError (prefixed by `where`,
  /// e.g. "weights file 'w.json'", and " line L" when `lines` gives the 1-based line of each
  /// name) naming the first feature that is not registered, or the first position where `names`
  /// leaves every set, with the feature the closest set has there.
  static const FeatureSet& FromNames(const std::vector<std::string>& names, std::string_view where,
                                     std::span<const int> lines = {});

  /// "paper", "extended" or "rules".
  std::string_view name() const { return name_; }
  /// Number of features.
  int size() const { return static_cast<int>(features_.size()); }
  /// Feature k, 0 <= k < size().
  const FeatureDefinition& at(int k) const { return *features_[static_cast<std::size_t>(k)]; }
  /// The names in order.
  std::vector<std::string> names() const;
  /// Position of the feature named `feature`, or -1.
  int IndexOf(std::string_view feature) const;
  /// True when some feature reads LegFeatures.
  bool needs_leg_features() const { return needs_leg_; }
  /// True when every feature of `other` is in this set (a vector of this set can be projected
  /// onto `other`).
  bool Contains(const FeatureSet& other) const;

  /// The set's values of one candidate. Preconditions as FeatureDefinition::value.
  Eigen::VectorXd Values(const CandidateValues& candidate) const;
  /// `values` (of this set) reduced to the features of `to`, by name. Precondition (checked):
  /// Contains(to), values.size() == size().
  Eigen::VectorXd Project(const Eigen::VectorXd& values, const FeatureSet& to) const;

 private:
  FeatureSet(std::string_view name, std::vector<const FeatureDefinition*> features);
  std::string_view name_;
  std::vector<const FeatureDefinition*> features_;
  bool needs_leg_{false};
};

}  // namespace foothold
