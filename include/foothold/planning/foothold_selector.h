#pragma once
/// @file
/// Foothold selection of Section 6.1 (docs/SELECTION.md): the candidate region around each default
/// foothold, the per-leg cost W^T xi (Eq. 22), the exclusions (curvature, validity,
/// reachability), min-max normalisation, circle averaging and the choice of the lowest cell.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/body_fit.h"  // BodyHeightOverMap
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/planning/leg_features.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Where candidates come from (Section 6.2's second and third experiment groups).
enum class SelectionMode {
  kRect,  ///< Every cell in the rectangle around the default foothold (the paper's method).
  kLine,  ///< Only the cells on the line through the default foothold along D.
};

/// The names of the SelectionMode values, one per value, in the order messages list them.
inline constexpr EnumNameTable<SelectionMode, 2> kSelectionModeNames{
    {{SelectionMode::kRect, "rect"}, {SelectionMode::kLine, "line"}}};

/// "rect" or "line".
std::string_view SelectionModeName(SelectionMode mode);
/// Parses "rect" / "line"; InputError naming `what` otherwise.
SelectionMode ParseSelectionMode(std::string_view text, std::string_view what);

/// Largest ahead_m, behind_m and side_m of SelectionOptions [m]: 1 m. The paper's rectangle
/// reaches 0.15 m ahead, 0.05 m behind and 0.10 m to the side (Section 6.1); the paper's leg
/// reaches 0.75 m (c + d + e, Table 1), so cells farther than 1 m from the default foothold are
/// never reachable and only cost time and memory.
inline constexpr double kMaxRegionExtentM = 1.0;
/// Largest average_radius_m and PCA radius of SelectionOptions [m]: 1 m, the largest region
/// extent (kMaxRegionExtentM); beyond it every cell of the circle lies outside the region
/// and counts as 1. The paper's values are 2 cm and 2 cm / 5 cm (Section 4.2, 6.1).
inline constexpr double kMaxSelectionRadiusM = 1.0;
/// Largest number of cells of one leg's candidate region (its bounding box at the map's
/// resolution, or the samples of the line), and of the square around a circle of the averaging or
/// the PCA: 1e6 cells, 150 MB of RegionCell per leg. The defaults need 529 cells at 1 cm.
inline constexpr double kMaxRegionCells = 1e6;
/// Largest (region cells) x (circle cells) of one leg's averaging and PCA: 1e9 additions, about a
/// second. The largest options (kMaxRegionExtentM, kMaxSelectionRadiusM) exceed it at 1 cm, the
/// defaults need 529 x 121 = 6.4e4.
inline constexpr double kMaxRegionWork = 1e9;

/// Largest |pitch| and |roll| of a selection pose [deg] (BodyPose2): 45 deg, steeper than any
/// staircase a quadruped climbs (building stairs rise 30-40 deg).
inline constexpr double kMaxTrunkTiltDeg = 45.0;

/// Parameters of the selection. Defaults are docs/SELECTION.md's reading of Section 6.1.
struct SelectionOptions {
  /// Rectangle in the frame O_d (x along D), longer in front than behind (Section 6.1, Fig. 10).
  double ahead_m{0.15};   ///< Extent ahead of the default foothold [m].
  double behind_m{0.05};  ///< Extent behind it [m].
  double side_m{0.10};    ///< Extent to each side [m].
  /// Cells whose curvature exceeds this at either radius are excluded (Section 4.1: "the
  /// foothold with curvature larger than 0.16 must be excluded").
  double curvature_limit{0.16};
  /// Radius of the circle the normalised cost is averaged over [m] (Section 6.1,
  /// docs/SELECTION.md).
  double average_radius_m{0.02};
  SelectionMode mode{SelectionMode::kRect};
  /// Exclude cells the leg cannot reach within Table 2's limits.
  bool check_reachability{true};
  /// Height of the body centre [m] used for the reachability check; default: the ground under
  /// the four default footholds plus RobotModel::body_height_m (BodyHeightOverMap).
  std::optional<double> body_z_W;
  /// Cells whose slope (f2) exceeds this at either radius are excluded [deg]: a foot on a steeper
  /// face slips. 35 deg is the friction cone of a rubber foot on concrete or wood (friction
  /// coefficient about 0.7, atan 0.7 = 35 deg); stair risers and block faces are steeper.
  double max_slope_deg{35.0};
  /// Cells whose measured heights (G, Eq. 10, of the measured cells whose centres lie within
  /// the spread radius) span more than this are excluded [m]: the foot would straddle an edge or a
  /// riser. 3 cm across the 3 cm foot's disk is a 27 deg rise, below the slope limit.
  double max_height_spread_m{0.03};
  /// Radius of the disk under the foot for the height spread [m]; default: the robot's foot
  /// radius (RobotModel::foot_radius_m, 3 cm for the paper's robot), the disk the foot covers.
  std::optional<double> spread_radius_m;
  /// The map's horizontal uncertainty relative to the robot: the 2 x 2 covariance of where a map
  /// point lies relative to where the robot believes it [m^2], world x and y (e.g. from
  /// PoseFilter::RelativePositionCovariance: how far the belief may have drifted since the region
  /// was seen). The height spread is then taken over an ellipse whose semi-axes are the spread
  /// radius plus position_bound_sigmas standard deviations along the covariance's principal
  /// axes: the lower and upper bounds of the heights the foot may meet. A cell whose bounds span
  /// more than max_height_spread_m is excluded (kHeightSpread), as a foot that may straddle an
  /// edge. Zero: the map is exact relative to the robot (the spread disk alone).
  Eigen::Matrix2d position_covariance_m2{Eigen::Matrix2d::Zero()};
  double position_bound_sigmas{2.0};
  /// Filled cells (hole filling, ElevationMap::source) are candidates too; default: excluded,
  /// since nothing was measured there.
  bool allow_filled{false};
  /// PCA radii (Section 4.2).
  FeatureOptions features;
  /// The leg and stance features, computed for the candidates left after the exclusions when
  /// the weights' feature set needs them (ComputeRegionLegFeatures; the other feet at their
  /// default footholds, as in training).
  LegFeatureOptions leg_features;

  /// Throws InputError naming the bad option and its value ("selection option side_m = 1e+06
  /// ...") when a value is not finite, ahead_m, behind_m or side_m is negative or above
  /// kMaxRegionExtentM, average_radius_m or a PCA radius is negative or above
  /// kMaxSelectionRadiusM, or curvature_limit is not positive, max_slope_deg is not in (0, 90],
  /// max_height_spread_m is not positive, spread_radius_m is negative or above
  /// kMaxSelectionRadiusM, position_covariance_m2 is not finite, symmetric and positive
  /// semi-definite, position_bound_sigmas is not in [0, 10], or the ellipse's longer semi-axis is
  /// above kMaxSelectionRadiusM.
  void Validate() const;
};

/// Throws InputError unless the candidate region of `options` and its circles fit on `grid`
/// within kMaxRegionCells and kMaxRegionWork (the region's size in cells grows with the map's
/// resolution); the message names the resolution, the counts and the limit. Checked by the
/// selection before anything is allocated.
void RequireRegionWithinLimits(const GridGeometry& grid, double heading_rad,
                               const SelectionOptions& options);

/// Why a cell of the region is not a candidate.
enum class CellVerdict : std::uint8_t {
  kCandidate = 0,    ///< Kept: has a cost.
  kInvalid = 1,      ///< Some feature is invalid: why in RegionCell::invalid (InvalidReason).
  kCurvature = 2,    ///< Curvature above the limit at some radius (Section 4.1).
  kUnreachable = 3,  ///< No inverse kinematics solution within Table 2's limits.
  kFilled = 4,  ///< The cell was not measured but hole-filled (SelectionOptions::allow_filled).
  kSlope = 5,   ///< Slope above max_slope_deg at some radius.
  kHeightSpread = 6,  ///< Heights under the foot span more than max_height_spread_m.
};

/// The names of the CellVerdict values, one per value, in the order messages list them.
inline constexpr EnumNameTable<CellVerdict, 7> kCellVerdictNames{
    {{CellVerdict::kCandidate, "candidate"},
     {CellVerdict::kInvalid, "invalid"},
     {CellVerdict::kCurvature, "curvature"},
     {CellVerdict::kUnreachable, "unreachable"},
     {CellVerdict::kFilled, "filled"},
     {CellVerdict::kSlope, "slope"},
     {CellVerdict::kHeightSpread, "height_spread"}}};

/// "candidate", "invalid", "curvature", "unreachable", "filled", "slope" or "height_spread".
std::string_view CellVerdictName(CellVerdict verdict);

/// Why an invalid cell (CellVerdict::kInvalid) has no feature vector, the first that applies
/// (docs/FEATURES.md, "Validity").
enum class InvalidReason : std::uint8_t {
  kNone = 0,          ///< Not invalid.
  kOffMap = 1,        ///< The cell lies outside the map.
  kNoHeight = 2,      ///< Neither measured nor filled: no height G (Eq. 10-11).
  kTooFewPoints = 3,  ///< The PCA at some radius has fewer than 3 points (kPcaMinPoints).
  kDegenerate = 4,    ///< The PCA's points at some radius lie on a line or a spot.
  kCircle = 5,        ///< A point of f3's circle has no height or lies off the map.
  kUphill = 6,        ///< f4 is undefined: the normal is horizontal and across D.
};

/// The names of the InvalidReason values, one per value, in the order messages list them.
inline constexpr EnumNameTable<InvalidReason, 7> kInvalidReasonNames{
    {{InvalidReason::kNone, "none"},
     {InvalidReason::kOffMap, "off_map"},
     {InvalidReason::kNoHeight, "no_height"},
     {InvalidReason::kTooFewPoints, "too_few_points"},
     {InvalidReason::kDegenerate, "degenerate"},
     {InvalidReason::kCircle, "circle"},
     {InvalidReason::kUphill, "uphill"}}};

/// "none", "off_map", "no_height", "too_few_points", "degenerate", "circle" or "uphill".
std::string_view InvalidReasonName(InvalidReason reason);

/// One cell of a leg's candidate region.
struct RegionCell {
  CellIndex cell;
  Eigen::Vector2d p_W;  ///< Cell centre [m].
  CellVerdict verdict{CellVerdict::kInvalid};
  InvalidReason invalid{InvalidReason::kNone};  ///< Why, when verdict is kInvalid.
  double cost{0.0};                             ///< W^T xi (Eq. 22); NaN unless a candidate.
  double normalized{1.0};           ///< Min-max normalised cost in [0, 1]; 1 when excluded.
  double averaged{1.0};             ///< Normalised cost averaged over the circle; 1 when excluded.
  std::optional<FeatureVector> xi;  ///< The feature vector when all 11 features are valid.
  /// The leg and stance features, for candidates when the weights' set needs them.
  std::optional<LegFeatures> leg;
};

/// Counts of invalid region cells by InvalidReason (off-map cells included).
struct InvalidCounts {
  int off_map{0}, no_height{0}, too_few_points{0}, degenerate{0}, circle{0}, uphill{0};
  int total() const { return off_map + no_height + too_few_points + degenerate + circle + uphill; }
  /// Adds one cell with `reason` (not kNone).
  void Add(InvalidReason reason);
  /// Adds the counts of `o` (summing over legs or poses).
  InvalidCounts& operator+=(const InvalidCounts& o);
};

/// Counts of excluded region cells by reason.
struct ExclusionCounts {
  int invalid{0};  ///< CellVerdict::kInvalid, and the cells off the map; why: `why_invalid`.
  int curvature{0};
  int unreachable{0};
  int filled{0};
  int slope{0};
  int height_spread{0};
  InvalidCounts why_invalid;
  int total() const { return invalid + curvature + unreachable + filled + slope + height_spread; }
  /// Adds the counts of `o` (summing over legs or poses).
  ExclusionCounts& operator+=(const ExclusionCounts& o);
};

/// The selection for one leg.
struct LegSelection {
  Leg leg{Leg::kLF};
  Eigen::Vector2d p_W_default{0.0, 0.0};            ///< Default foothold (Eq. 4) [m].
  std::array<Eigen::Vector2d, 4> region_corners_W;  ///< The rectangle's corners [m].
  std::vector<RegionCell> cells;                    ///< Every cell of the region (rect or line).
  int off_map{0};                                   ///< Region cells that fall outside the map.
  int candidates{0};                                ///< Cells kept after the exclusions.
  ExclusionCounts excluded;
  /// Index into `cells` of the chosen cell; nullopt when no candidate is left.
  std::optional<std::size_t> chosen;
  std::optional<JointAngles> chosen_joints;  ///< Leg joints at the chosen foothold.
  /// The weights' feature set the costs were computed in (null before a selection).
  const FeatureSet* feature_set{nullptr};
  FeatureOptions features;   ///< The PCA radii the region's features were computed at.
  double resolution_m{0.0};  ///< The map's cell side [m].

  /// The chosen cell's centre [m], if any.
  std::optional<Eigen::Vector2d> p_W_chosen() const;
  /// One sentence on why nothing was chosen (empty when something was). When every cell on the
  /// map is invalid for too few points it says so, naming the smallest radius and the cell and
  /// suggesting --radii (RadiiForCells) when that radius is too small for the cells.
  std::string NoChoiceReason() const;
};

/// The selection for all four legs at one body pose.
struct SelectionResult {
  BodyPose2 pose;
  double body_z_W{0.0};       ///< Body centre height used for reachability [m].
  PerLeg<LegSelection> legs;  ///< The selection of each leg.
  /// The selection of `leg`.
  const LegSelection& ForLeg(Leg leg) const { return legs[leg]; }
};

/// Corners of the candidate rectangle of default foothold `p_W_default` for heading
/// `heading_rad`: back-right, front-right, front-left, back-left [m].
std::array<Eigen::Vector2d, 4> CandidateRectangle(const Eigen::Vector2d& p_W_default,
                                                  double heading_rad,
                                                  const SelectionOptions& options);

/// Cells of the candidate region (rect: centres inside the rectangle; line: cells the segment
/// from behind to ahead through p_d along D passes through), in row-major order. Cells off the
/// grid are returned too; the caller checks. Throws InputError when the region exceeds
/// kMaxRegionCells (RequireRegionWithinLimits).
std::vector<CellIndex> CandidateRegionCells(const GridGeometry& grid,
                                            const Eigen::Vector2d& p_W_default, double heading_rad,
                                            const SelectionOptions& options);

/// The selection's terrain exclusions for `model` of cell `c` on the map whose feature vector is
/// `xi`
/// (nullopt: invalid), in the order the selection applies them: kFilled (a hole-filled cell,
/// unless options.allow_filled), kInvalid, kCurvature (either radius, Section 4.1), kSlope
/// (either radius), kHeightSpread; kCandidate when none applies. Reachability is separate.
/// Precondition: map.geometry().Contains(c) (checked).
CellVerdict TerrainVerdict(const RobotModel& model, const ElevationMap& map, CellIndex c,
                           const std::optional<FeatureVector>& xi, const SelectionOptions& options);

/// Why cell `c` on the map has no feature vector, from its PCA results at the two radii `pca`
/// (radius index order) and the radii of `features`: the first of no height, too few points,
/// degenerate, f3's circle incomplete; kUphill when all of those pass (only f4 can then be
/// invalid). Precondition: map.geometry().Contains(c).
InvalidReason WhyInvalid(const ElevationMap& map, CellIndex c,
                         const std::array<const PcaResult*, kFeatureRadiusCount>& pca,
                         const FeatureOptions& features);

/// The radius of the height-spread disk of `options` for `model` [m]: spread_radius_m, or the
/// model's foot radius (position_covariance_m2 widens it into an ellipse).
double SpreadRadius(const RobotModel& model, const SelectionOptions& options);

/// The selector's order of candidates: true when candidate `a` ranks before `b`, that is its
/// averaged cost is lower, or equal with a lower raw cost (Eq. 22). Candidates equal in both keep
/// their row-major order (CandidatesBestFirst).
bool CandidateRanksBefore(const RegionCell& a, const RegionCell& b);

/// Indices into selection.cells of its candidates (CellVerdict::kCandidate) from best to worst in
/// the selector's order (CandidateRanksBefore, then row-major index); the first is
/// selection.chosen.
std::vector<std::size_t> CandidatesBestFirst(const LegSelection& selection);

/// Selects a foothold for one leg. `features` may be null: the PCA is then computed on demand
/// for the region's cells only (fast). Throws InputError for bad options.
LegSelection SelectLegFoothold(const RobotModel& model, const ElevationMap& map,
                               const CostWeights& weights, const BodyPose2& pose, double body_z_W,
                               Leg leg, const SelectionOptions& options,
                               const FeatureMap* features = nullptr);

/// Selects footholds for all four legs. Throws InputError when the body is off the map or an
/// option is bad.
SelectionResult SelectFootholds(const RobotModel& model, const ElevationMap& map,
                                const CostWeights& weights, const BodyPose2& pose,
                                const SelectionOptions& options = {},
                                const FeatureMap* features = nullptr);

}  // namespace foothold
