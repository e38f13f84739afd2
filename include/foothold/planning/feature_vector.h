#pragma once
/// @file
/// The 11-D feature vector xi of Eq. 20 (docs/FEATURES.md):
/// xi = [f1..f4 at 2 cm, f1..f4 at 5 cm, f1p, f2p, f3p], terrain angles in degrees, positions in
/// metres. Definitions: docs/FEATURES.md.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

#include "foothold/base/geometry.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/terrain_features.h"

namespace foothold {

/// Number of features (Eq. 20: "The feature vector of each foothold is 11-dimensional").
inline constexpr int kFeatureCount = 11;

/// xi of Eq. 20 in the raw units of docs/FEATURES.md.
using FeatureVector = Eigen::Matrix<double, kFeatureCount, 1>;

/// Position of each feature in a FeatureVector.
enum FeatureIndex : int {
  kCurvature2cm = 0,  ///< lambda_1: f1 at radius index 0.
  kSlope2cm = 1,      ///< lambda_2: f2 [deg].
  kConcavity2cm = 2,  ///< lambda_3: f3 [deg].
  kUphill2cm = 3,     ///< lambda_4: f4 [deg].
  kCurvature5cm = 4,  ///< lambda_5: f1 at radius index 1.
  kSlope5cm = 5,      ///< lambda_6 [deg].
  kConcavity5cm = 6,  ///< lambda_7 [deg].
  kUphill5cm = 7,     ///< lambda_8 [deg].
  kDistance = 8,      ///< lambda_9: f1p = |p_c - p_d| [m].
  kLateral = 9,       ///< lambda_10: f2p = y of p_c in O_d (left of D positive) [m].
  kForward = 10,      ///< lambda_11: f3p = x of p_c in O_d (ahead along D positive) [m].
};

/// The names of the 11 features in order, as used in weight files (docs/LEARNING.md):
/// curvature_2cm, slope_2cm, concavity_2cm, uphill_2cm, curvature_5cm, slope_5cm,
/// concavity_5cm, uphill_5cm, distance, lateral, forward.
inline constexpr std::array<std::string_view, kFeatureCount> kFeatureNames{
    "curvature_2cm", "slope_2cm",  "concavity_2cm", "uphill_2cm", "curvature_5cm", "slope_5cm",
    "concavity_5cm", "uphill_5cm", "distance",      "lateral",    "forward"};

/// Position features of docs/FEATURES.md, "Position features" [m], in the frame O_d at the default
/// foothold p_d with x along the walking direction D and y to its left.
struct PositionFeatures {
  double distance_m{0.0};  ///< f1p = |p_c - p_d|.
  double lateral_m{0.0};   ///< f2p = y of p_c in O_d.
  double forward_m{0.0};   ///< f3p = x of p_c in O_d.
};

/// f1p, f2p, f3p for candidate p_c and default foothold p_d (world frame, horizontal [m]) with
/// the walking direction `heading_rad` (from +x, counter-clockwise).
PositionFeatures ComputePositionFeatures(const Eigen::Vector2d& p_W_candidate,
                                         const Eigen::Vector2d& p_W_default, double heading_rad);

/// The feature vector of one candidate with the validity of each entry.
struct FeatureEvaluation {
  CellIndex cell;        ///< The candidate cell; p_c is its centre.
  FeatureVector values;  ///< NaN where !valid[k].
  std::array<bool, kFeatureCount> valid{};
  std::array<TerrainFeatures, kFeatureRadiusCount> terrain;  ///< Per radius index.
  /// True when all 11 entries are valid.
  bool complete() const;
};

/// Evaluates xi for candidate cell `cell` (p_c = its centre) with the PCA results of `features`
/// (computed on `map`'s grid), default foothold `p_W_default` [m] and heading [rad].
/// Preconditions (checked): `cell` on the map, `features` on the same grid as `map`.
FeatureEvaluation EvaluateFeatures(const ElevationMap& map, const FeatureMap& features,
                                   CellIndex cell, const Eigen::Vector2d& p_W_default,
                                   double heading_rad);

/// As above, with the PCA of the cell computed on demand (ComputeCellPcaFast) at `options`'s
/// radii, for callers that need only a few cells.
FeatureEvaluation EvaluateFeaturesOnDemand(const ElevationMap& map, CellIndex cell,
                                           const Eigen::Vector2d& p_W_default, double heading_rad,
                                           const FeatureOptions& options = {});

/// xi for candidate `cell`, or nullopt when any of its 11 features is invalid.
std::optional<FeatureVector> ComputeFeatureVector(const ElevationMap& map,
                                                  const FeatureMap& features, CellIndex cell,
                                                  const Eigen::Vector2d& p_W_default,
                                                  double heading_rad);

/// xi with the PCA computed on demand, or nullopt when any feature is invalid.
std::optional<FeatureVector> ComputeFeatureVector(const ElevationMap& map, CellIndex cell,
                                                  const Eigen::Vector2d& p_W_default,
                                                  double heading_rad,
                                                  const FeatureOptions& options = {});

}  // namespace foothold
