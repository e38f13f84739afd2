#include "foothold/planning/foothold_selector.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/option_check.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/terrain_features.h"
#include "foothold/planning/region_features.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "selection option";

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// sizeof(PcaResult) x 2 radii is the feature memory the map's grid limit counts per cell.
static_assert(kFeatureRadiusCount * sizeof(PcaResult) <= kFeatureBytesPerCell,
              "kFeatureBytesPerCell (elevation_map.h) undercounts the FeatureMap");

// The height of a candidate cell on the map, without the checks: G (Eq. 10) of a measured cell,
// the filled height of a filled one (a candidate only with allow_filled).
double Elevation(const ElevationMap& map, CellIndex c) {
  return map.GroundElevationLinear(map.geometry().Linear(c));
}

// A dense grid of values over a box of cells, for the circle averaging (cells of the region and
// the disk's reach around them); `fill` elsewhere.
class CellGrid {
 public:
  CellGrid(int i_min, int j_min, int i_max, int j_max, int margin, double fill)
      : i0_(i_min - margin),
        j0_(j_min - margin),
        w_(i_max - i_min + 1 + 2 * margin),
        h_(j_max - j_min + 1 + 2 * margin),
        v_(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_), fill) {}
  double& at(CellIndex c) {
    return v_[static_cast<std::size_t>(c.j - j0_) * static_cast<std::size_t>(w_) +
              static_cast<std::size_t>(c.i - i0_)];
  }
  /// Distance in memory from a cell to the cell `o` away from it.
  std::ptrdiff_t Offset(CellOffset o) const {
    return static_cast<std::ptrdiff_t>(o.dj) * w_ + o.di;
  }

 private:
  int i0_, j0_, w_, h_;
  std::vector<double> v_;
};

LegSelection SelectLeg(const RobotModel& model, const ElevationMap& map, const CostWeights& weights,
                       const BodyPose2& pose, double body_z_W, Leg leg,
                       const SelectionOptions& options, const FeatureMap* features,
                       RegionFeatureEvaluator* evaluator);

// The measured heights G (Eq. 10) of a box of cells and the margin of a disk around it, NaN where
// unmeasured or off the map, for the height spread of many cells: one lookup per disk cell in
// contiguous memory instead of a bounds check and a division.
// The cells the height spread reads around a cell: the foot's disk (CellDisk), or, with a
// position covariance, the ellipse whose semi-axes are the radius plus k sigma along its
// principal axes (SelectionOptions::position_covariance_m2).
struct SpreadFootprint {
  int reach{0};
  std::vector<CellOffset> offsets;
};

SpreadFootprint FootprintOf(const RobotModel& model, const SelectionOptions& options,
                            double resolution_m) {
  const double r = SpreadRadius(model, options);
  const CellDisk disk(r, resolution_m);
  if (options.position_covariance_m2.isZero(0.0) || options.position_bound_sigmas == 0.0) {
    return {disk.reach(), disk.offsets()};
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(options.position_covariance_m2);
  const Eigen::Vector2d axes =
      r + options.position_bound_sigmas * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().array();
  const double a = axes.maxCoeff();
  const CellDisk bound(a, resolution_m);  // checks the reach
  SpreadFootprint f{bound.reach(), {}};
  for (const CellOffset& o : bound.offsets()) {
    const Eigen::Vector2d u =
        eig.eigenvectors().transpose() * (resolution_m * Eigen::Vector2d(o.di, o.dj));
    if ((u.array() / axes.array()).square().sum() <= 1.0 + 1e-9) f.offsets.push_back(o);
  }
  return f;
}

class MeasuredHeights {
 public:
  MeasuredHeights(const ElevationMap& map, int i_min, int j_min, int i_max, int j_max,
                  const SpreadFootprint& disk)
      : i0_(i_min - disk.reach),
        j0_(j_min - disk.reach),
        w_(i_max - i_min + 1 + 2 * disk.reach),
        h_(j_max - j_min + 1 + 2 * disk.reach),
        z_(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_), kNaN) {
    const GridGeometry& g = map.geometry();
    const auto& moments = map.all_moments();
    for (int b = 0; b < h_; ++b) {
      for (int a = 0; a < w_; ++a) {
        const CellIndex c{i0_ + a, j0_ + b};
        if (!g.Contains(c)) continue;
        const CellMoments& m = moments[g.Linear(c)];
        if (m.count > 0) z_[Index(c)] = map.z_ref() + m.sz / m.count;
      }
    }
    for (const CellOffset& o : disk.offsets) {
      offsets_.push_back(static_cast<std::ptrdiff_t>(o.dj) * w_ + o.di);
    }
  }

  /// Max minus min of the measured heights of the disk's cells around c [m], 0 with fewer than
  /// two; precondition: c inside the box.
  double Spread(CellIndex c) const {
    const double* const center = z_.data() + Index(c);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const std::ptrdiff_t o : offsets_) {
      const double z = center[o];
      if (std::isnan(z)) continue;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
    return hi > lo ? hi - lo : 0.0;
  }

 private:
  std::size_t Index(CellIndex c) const {
    return static_cast<std::size_t>(c.j - j0_) * static_cast<std::size_t>(w_) +
           static_cast<std::size_t>(c.i - i0_);
  }
  int i0_, j0_, w_, h_;
  std::vector<double> z_;
  std::vector<std::ptrdiff_t> offsets_;
};

// TerrainVerdict with the height spread from `heights` (around the cells asked about).
CellVerdict TerrainVerdictWithHeights(const ElevationMap& map, CellIndex c,
                                      const std::optional<FeatureVector>& xi,
                                      const SelectionOptions& options,
                                      const MeasuredHeights& heights) {
  if (!options.allow_filled && map.source(c) == CellSource::kFilled) return CellVerdict::kFilled;
  if (!xi) return CellVerdict::kInvalid;
  const FeatureVector& v = *xi;
  if (v[kCurvature2cm] > options.curvature_limit || v[kCurvature5cm] > options.curvature_limit) {
    return CellVerdict::kCurvature;  // Section 4.1
  }
  if (v[kSlope2cm] > options.max_slope_deg || v[kSlope5cm] > options.max_slope_deg) {
    return CellVerdict::kSlope;
  }
  if (heights.Spread(c) > options.max_height_spread_m) return CellVerdict::kHeightSpread;
  return CellVerdict::kCandidate;
}

// Counts a cell's exclusion in `counts`.
void CountExclusion(CellVerdict verdict, InvalidReason reason, ExclusionCounts& counts) {
  switch (verdict) {
    case CellVerdict::kInvalid:
      ++counts.invalid;
      counts.why_invalid.Add(reason);
      return;
    case CellVerdict::kCurvature: ++counts.curvature; return;
    case CellVerdict::kUnreachable: ++counts.unreachable; return;
    case CellVerdict::kFilled: ++counts.filled; return;
    case CellVerdict::kSlope: ++counts.slope; return;
    case CellVerdict::kHeightSpread: ++counts.height_spread; return;
    case CellVerdict::kCandidate: return;
  }
}

// A NaN heading or centre would make every region cell "off the map"; say what is wrong instead.
void RequireFinitePose(const BodyPose2& pose) {
  if (!pose.p_W_center.allFinite() || !std::isfinite(pose.heading_rad)) {
    std::ostringstream out;
    out << "selection pose: centre (" << pose.p_W_center.x() << ", " << pose.p_W_center.y()
        << ") m and heading " << pose.heading_rad << " rad must be finite";
    throw InputError(out.str());
  }
  const double limit = DegToRad(kMaxTrunkTiltDeg);
  for (const auto& [value, name] : {std::pair{pose.pitch_rad, "pitch"}, {pose.roll_rad, "roll"}}) {
    if (!(std::abs(value) <= limit)) {
      std::ostringstream out;
      out << "selection pose: " << name << " " << RadToDeg(value) << " deg must be within +-"
          << kMaxTrunkTiltDeg << " deg";
      throw InputError(out.str());
    }
  }
}

}  // namespace

std::string_view SelectionModeName(SelectionMode mode) {
  const std::optional<std::string_view> name = EnumName(kSelectionModeNames, mode);
  FOOTHOLD_CHECK(name, "unknown selection mode " << static_cast<int>(mode));
  return *name;
}

SelectionMode ParseSelectionMode(std::string_view text, std::string_view what) {
  if (const std::optional<SelectionMode> mode = ParseEnum(kSelectionModeNames, text)) return *mode;
  throw UsageError(std::string(what) + ": unknown selection mode '" + std::string(text) +
                   "' (expected " + JoinEnumNames(kSelectionModeNames) + ")");
}

void SelectionOptions::Validate() const {
  leg_features.Validate();
  RequireWithin(ahead_m, kOwner, "ahead_m", 0.0, kMaxRegionExtentM, "metres");
  RequireWithin(behind_m, kOwner, "behind_m", 0.0, kMaxRegionExtentM, "metres");
  RequireWithin(side_m, kOwner, "side_m", 0.0, kMaxRegionExtentM, "metres");
  RequirePositive(curvature_limit, kOwner, "curvature_limit");
  RequireWithin(average_radius_m, kOwner, "average_radius_m", 0.0, kMaxSelectionRadiusM, "metres");
  if (body_z_W && !std::isfinite(*body_z_W)) {
    ThrowBadOption(kOwner, "body_z_W", *body_z_W, "a finite height in metres");
  }
  if (!(max_slope_deg > 0.0 && max_slope_deg <= 90.0)) {
    ThrowBadOption(kOwner, "max_slope_deg", max_slope_deg, "a number of degrees in (0, 90]");
  }
  RequirePositive(max_height_spread_m, kOwner, "max_height_spread_m");
  if (spread_radius_m) {
    RequireWithin(*spread_radius_m, kOwner, "spread_radius_m", 0.0, kMaxSelectionRadiusM, "metres");
  }
  RequireWithin(position_bound_sigmas, kOwner, "position_bound_sigmas", 0.0, 10.0, "sigmas");
  const Eigen::Matrix2d& P = position_covariance_m2;
  if (!P.allFinite() || P(0, 1) != P(1, 0) || !(P(0, 0) >= 0.0) || !(P(1, 1) >= 0.0) ||
      P.determinant() < -1e-12 * P.squaredNorm()) {
    throw InputError(
        "selection option position_covariance_m2 must be finite, symmetric and positive "
        "semi-definite");
  }
  const double longest = std::sqrt(std::max(0.0, P.trace())) * position_bound_sigmas;
  RequireWithin(longest, kOwner, "position_bound_sigmas x sqrt(trace(position_covariance_m2))", 0.0,
                kMaxSelectionRadiusM, "metres");
  features.Validate();
  for (const double r : features.radii_m) {
    RequireWithin(r, kOwner, "features.radii_m", 0.0, kMaxSelectionRadiusM, "metres");
  }
}

void RequireRegionWithinLimits(const GridGeometry& grid, double heading_rad,
                               const SelectionOptions& options) {
  const double res = grid.resolution_m;
  double region = 0.0;
  if (options.mode == SelectionMode::kLine) {
    region = std::ceil((options.ahead_m + options.behind_m) / (res / 4.0)) + 1.0;  // samples
  } else {
    // The rectangle's bounding box plus the one-cell border CandidateRegionCells scans.
    const auto corners = CandidateRectangle(Eigen::Vector2d::Zero(), heading_rad, options);
    Eigen::Vector2d lo = corners[0], hi = corners[0];
    for (const auto& c : corners) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    region =
        (std::ceil((hi.x() - lo.x()) / res) + 3.0) * (std::ceil((hi.y() - lo.y()) / res) + 3.0);
  }
  double radius = options.average_radius_m;
  for (const double r : options.features.radii_m) radius = std::max(radius, r);
  const double side = 2.0 * std::ceil(radius / res) + 1.0;
  const double circle = side * side;
  std::ostringstream out;
  out.precision(4);
  out << "the candidate region (ahead " << options.ahead_m << " m, behind " << options.behind_m
      << " m, side " << options.side_m << " m) on a map of resolution " << res << " m ";
  if (!(region <= kMaxRegionCells)) {
    out << "would have " << region << " cells, more than the limit of " << kMaxRegionCells;
  } else if (!(circle <= kMaxRegionCells)) {
    out << "would need circles of radius " << radius << " m over " << circle
        << " cells, more than the limit of " << kMaxRegionCells;
  } else if (!(region * circle <= kMaxRegionWork)) {
    out << "with circles of radius " << radius << " m would need " << region * circle
        << " cell sums, more than the limit of " << kMaxRegionWork;
  } else {
    return;
  }
  out << "; use smaller selection options or a coarser map";
  throw InputError(out.str());
}

std::string_view CellVerdictName(CellVerdict verdict) {
  const std::optional<std::string_view> name = EnumName(kCellVerdictNames, verdict);
  FOOTHOLD_CHECK(name, "unknown verdict " << static_cast<int>(verdict));
  return *name;
}

std::string_view InvalidReasonName(InvalidReason reason) {
  const std::optional<std::string_view> name = EnumName(kInvalidReasonNames, reason);
  FOOTHOLD_CHECK(name, "unknown invalid reason " << static_cast<int>(reason));
  return *name;
}

InvalidCounts& InvalidCounts::operator+=(const InvalidCounts& o) {
  off_map += o.off_map;
  no_height += o.no_height;
  too_few_points += o.too_few_points;
  degenerate += o.degenerate;
  circle += o.circle;
  uphill += o.uphill;
  return *this;
}

ExclusionCounts& ExclusionCounts::operator+=(const ExclusionCounts& o) {
  invalid += o.invalid;
  curvature += o.curvature;
  unreachable += o.unreachable;
  filled += o.filled;
  slope += o.slope;
  height_spread += o.height_spread;
  why_invalid += o.why_invalid;
  return *this;
}

void InvalidCounts::Add(InvalidReason reason) {
  switch (reason) {
    case InvalidReason::kOffMap: ++off_map; return;
    case InvalidReason::kNoHeight: ++no_height; return;
    case InvalidReason::kTooFewPoints: ++too_few_points; return;
    case InvalidReason::kDegenerate: ++degenerate; return;
    case InvalidReason::kCircle: ++circle; return;
    case InvalidReason::kUphill: ++uphill; return;
    case InvalidReason::kNone: break;
  }
  FOOTHOLD_CHECK(false, "no invalid reason to count");
}

std::optional<Eigen::Vector2d> LegSelection::p_W_chosen() const {
  if (!chosen) return std::nullopt;
  return cells[*chosen].p_W;
}

namespace {

// The end of NoChoiceReason when every cell on the map is invalid for too few points.
std::string TooFewPointsHint(const FeatureOptions& features, double resolution_m) {
  const double r = std::min(features.radii_m[0], features.radii_m[1]);
  if (resolution_m <= 0.0 || !RadiusTooSmallForCells(r, resolution_m)) {
    return "; every cell with a height has too few points for the PCA (it needs " +
           std::to_string(kPcaMinPoints) + " within each radius)";
  }
  return "; every cell with a height has too few points within the " +
         FormatSignificant(100.0 * r, 6) + " cm radius on a " +
         FormatSignificant(100.0 * resolution_m, 6) + " cm map: try --radii " +
         RadiiText(RadiiForCells(resolution_m));
}

}  // namespace

std::string LegSelection::NoChoiceReason() const {
  if (chosen) return {};
  std::ostringstream out;
  if (cells.empty()) {
    out << "no foothold for " << LegName(leg)
        << ": the candidate region holds no cell centre of the map; make it larger than a cell "
           "(--ahead, --behind, --side) or use a finer map";
    return out.str();
  }
  out << "no foothold left for " << LegName(leg) << ": " << cells.size() << " cells in the region ("
      << off_map << " off the map), " << excluded.invalid - off_map << " invalid, "
      << excluded.filled << " filled, " << excluded.curvature << " too curved, " << excluded.slope
      << " too steep, " << excluded.height_spread << " across an edge, " << excluded.unreachable
      << " unreachable";
  // Every cell with a height invalid for too few points: the radii are too small for the map.
  const InvalidCounts& why = excluded.why_invalid;
  const int on_map = static_cast<int>(cells.size()) - off_map;
  if (why.too_few_points > 0 && why.too_few_points + why.no_height == on_map) {
    out << TooFewPointsHint(features, resolution_m);
  }
  return out.str();
}

std::array<Eigen::Vector2d, 4> CandidateRectangle(const Eigen::Vector2d& p_W_default,
                                                  double heading_rad,
                                                  const SelectionOptions& options) {
  const Eigen::Vector2d d(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d l(-d.y(), d.x());
  return {p_W_default - options.behind_m * d - options.side_m * l,
          p_W_default + options.ahead_m * d - options.side_m * l,
          p_W_default + options.ahead_m * d + options.side_m * l,
          p_W_default - options.behind_m * d + options.side_m * l};
}

std::vector<CellIndex> CandidateRegionCells(const GridGeometry& grid,
                                            const Eigen::Vector2d& p_W_default, double heading_rad,
                                            const SelectionOptions& options) {
  RequireRegionWithinLimits(grid, heading_rad, options);
  const Eigen::Vector2d d(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d l(-d.y(), d.x());
  std::vector<CellIndex> cells;
  constexpr double kTol = 1e-9;  // cell centres exactly on the boundary belong to the region
  const auto row_major = [](CellIndex a, CellIndex b) {
    return a.j != b.j ? a.j < b.j : a.i < b.i;
  };
  if (options.mode == SelectionMode::kLine) {
    // The cells the segment passes through, sampled at a quarter cell; each cell once (sorted
    // and made unique below, so the work stays linear in the samples).
    const double length = options.ahead_m + options.behind_m;
    const int steps = std::max(1, static_cast<int>(std::ceil(length / (grid.resolution_m / 4.0))));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d p = p_W_default + (-options.behind_m + length * s / steps) * d;
      const CellIndex c = grid.UncheckedCellAt(p);
      if (cells.empty() || !(cells.back() == c)) cells.push_back(c);
    }
    std::sort(cells.begin(), cells.end(), row_major);
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    return cells;
  } else {
    const auto corners = CandidateRectangle(p_W_default, heading_rad, options);
    Eigen::Vector2d lo = corners[0], hi = corners[0];
    for (const auto& c : corners) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    const CellIndex c_lo = grid.UncheckedCellAt(lo);
    const CellIndex c_hi = grid.UncheckedCellAt(hi);
    for (int j = c_lo.j - 1; j <= c_hi.j + 1; ++j) {
      const double vy = (grid.origin.y() + (j + 0.5) * grid.resolution_m) - p_W_default.y();
      for (int i = c_lo.i - 1; i <= c_hi.i + 1; ++i) {
        // v = CellCenter({i, j}) - p_W_default.
        const double vx = (grid.origin.x() + (i + 0.5) * grid.resolution_m) - p_W_default.x();
        const double x = vx * d.x() + vy * d.y();
        const double y = vx * l.x() + vy * l.y();
        if (x >= -options.behind_m - kTol && x <= options.ahead_m + kTol &&
            std::abs(y) <= options.side_m + kTol) {
          cells.push_back({i, j});
        }
      }
    }
  }
  if (!std::is_sorted(cells.begin(), cells.end(), row_major)) {  // the rectangle's loop is
    std::sort(cells.begin(), cells.end(), row_major);
  }
  return cells;
}

namespace {}  // namespace

InvalidReason WhyInvalid(const ElevationMap& map, CellIndex c,
                         const std::array<const PcaResult*, kFeatureRadiusCount>& pca,
                         const FeatureOptions& features) {
  if (!map.ground_elevation(c)) return InvalidReason::kNoHeight;
  for (const PcaResult* r : pca) {
    if (!r->valid) {
      return r->status == PcaStatus::kTooFewPoints ? InvalidReason::kTooFewPoints
                                                   : InvalidReason::kDegenerate;
    }
  }
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    if (!ConcavityDeg(map, c, pca[static_cast<std::size_t>(k)]->normal, features.radii_m[k])) {
      return InvalidReason::kCircle;
    }
  }
  return InvalidReason::kUphill;
}

double SpreadRadius(const RobotModel& model, const SelectionOptions& options) {
  return options.spread_radius_m ? *options.spread_radius_m : model.foot_radius_m;
}

CellVerdict TerrainVerdict(const RobotModel& model, const ElevationMap& map, CellIndex c,
                           const std::optional<FeatureVector>& xi,
                           const SelectionOptions& options) {
  FOOTHOLD_CHECK(map.geometry().Contains(c), "cell (" << c.i << "," << c.j << ") off the map");
  const SpreadFootprint foot = FootprintOf(model, options, map.resolution_m());
  return TerrainVerdictWithHeights(map, c, xi, options,
                                   MeasuredHeights(map, c.i, c.j, c.i, c.j, foot));
}

bool CandidateRanksBefore(const RegionCell& a, const RegionCell& b) {
  // Lowest average wins; ties go to the lower raw cost.
  if (a.averaged != b.averaged) return a.averaged < b.averaged;
  return a.cost < b.cost;
}

std::vector<std::size_t> CandidatesBestFirst(const LegSelection& selection) {
  std::vector<std::size_t> order;
  order.reserve(static_cast<std::size_t>(selection.candidates));
  for (std::size_t k = 0; k < selection.cells.size(); ++k) {
    if (selection.cells[k].verdict == CellVerdict::kCandidate) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return CandidateRanksBefore(selection.cells[a], selection.cells[b]);
  });
  return order;
}

namespace {

// The leg and stance features of the candidates among `pending` (RegionCell::leg).
void AddLegFeatures(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                    double body_z_W, Leg leg, const SelectionOptions& options,
                    const std::vector<std::size_t>& pending, LegSelection* out) {
  std::vector<RegionLegCandidate> candidates;
  std::vector<std::size_t> index;
  for (const std::size_t k : pending) {
    const RegionCell& rc = out->cells[k];
    if (rc.verdict != CellVerdict::kCandidate) continue;
    candidates.push_back(
        {rc.cell, Eigen::Vector3d(rc.p_W.x(), rc.p_W.y(), Elevation(map, rc.cell))});
    index.push_back(k);
  }
  PerLeg<Eigen::Vector2d> feet;
  for (const Leg l : kAllLegs) feet[l] = DefaultFoothold(model, pose, l);
  const std::vector<LegFeatures> f = ComputeRegionLegFeatures(model, map, leg, pose, body_z_W, feet,
                                                              candidates, options.leg_features);
  for (std::size_t q = 0; q < index.size(); ++q) out->cells[index[q]].leg = f[q];
}

}  // namespace

LegSelection SelectLegFoothold(const RobotModel& model, const ElevationMap& map,
                               const CostWeights& weights, const BodyPose2& pose, double body_z_W,
                               Leg leg, const SelectionOptions& options,
                               const FeatureMap* features) {
  options.Validate();
  RequireFinitePose(pose);
  if (features)
    return SelectLeg(model, map, weights, pose, body_z_W, leg, options, features, nullptr);
  RegionFeatureEvaluator evaluator(options.features);
  return SelectLeg(model, map, weights, pose, body_z_W, leg, options, nullptr, &evaluator);
}

namespace {

// The features xi of the region's cells on the map, in the region's order: from `features`, or
// all at once by `evaluator` (which then holds their PCA).
std::vector<std::optional<FeatureVector>> RegionFeatureVectors(const ElevationMap& map,
                                                               const std::vector<CellIndex>& region,
                                                               const Eigen::Vector2d& p_W_default,
                                                               double heading_rad,
                                                               const FeatureMap* features,
                                                               RegionFeatureEvaluator* evaluator) {
  const GridGeometry& grid = map.geometry();
  std::vector<CellIndex> on_map;
  on_map.reserve(region.size());
  for (const CellIndex c : region) {
    if (grid.Contains(c)) on_map.push_back(c);
  }
  std::vector<std::optional<FeatureVector>> xi;
  if (features) {
    xi.reserve(on_map.size());
    for (const CellIndex c : on_map) {
      xi.push_back(ComputeFeatureVector(map, *features, c, p_W_default, heading_rad));
    }
  } else {
    evaluator->Evaluate(map, on_map, p_W_default, heading_rad, &xi);
  }
  return xi;
}

// The smallest box of cells holding every cell of a non-empty region.
struct CellBox {
  int i_min, j_min, i_max, j_max;
};
CellBox BoundingBox(const std::vector<CellIndex>& region) {
  int i_min = region.front().i, i_max = i_min, j_min = region.front().j, j_max = j_min;
  for (const CellIndex c : region) {
    i_min = std::min(i_min, c.i);
    i_max = std::max(i_max, c.i);
    j_min = std::min(j_min, c.j);
    j_max = std::max(j_max, c.j);
  }
  return {i_min, j_min, i_max, j_max};
}

// The terrain's verdict on every region cell (TerrainVerdict) into out->cells, counting the
// exclusions; returns the indices of the terrain's candidates, whose reachability decides.
// `xi` (RegionFeatureVectors) is moved from; the PCA of an invalid cell comes from `features`
// or `evaluator`.
std::vector<std::size_t> JudgeTerrain(const RobotModel& model, const ElevationMap& map,
                                      const std::vector<CellIndex>& region, const CellBox& box,
                                      std::vector<std::optional<FeatureVector>>& xi,
                                      const SelectionOptions& options, const FeatureMap* features,
                                      const RegionFeatureEvaluator* evaluator, LegSelection* out) {
  const GridGeometry& grid = map.geometry();
  out->cells.reserve(region.size());
  std::vector<std::size_t> pending;
  pending.reserve(region.size());
  const SpreadFootprint foot = FootprintOf(model, options, grid.resolution_m);
  const MeasuredHeights heights(map, box.i_min, box.j_min, box.i_max, box.j_max, foot);
  std::size_t next = 0;  // into xi
  for (std::size_t k = 0; k < region.size(); ++k) {
    const CellIndex c = region[k];
    // Every member given: no value-initialisation of the whole cell first.
    RegionCell& rc = out->cells.emplace_back(
        RegionCell{c, grid.CellCenter(c), CellVerdict::kInvalid, InvalidReason::kNone, kNaN, 1.0,
                   1.0, std::nullopt, std::nullopt});
    if (!grid.Contains(c)) {
      ++out->off_map;
      rc.invalid = InvalidReason::kOffMap;
      CountExclusion(rc.verdict, rc.invalid, out->excluded);
      continue;
    }
    const std::size_t n = next++;
    rc.xi = std::move(xi[n]);
    rc.verdict = TerrainVerdictWithHeights(map, c, rc.xi, options, heights);
    if (rc.verdict == CellVerdict::kInvalid) {
      std::array<const PcaResult*, kFeatureRadiusCount> pca;
      for (int r = 0; r < kFeatureRadiusCount; ++r) {
        pca[static_cast<std::size_t>(r)] = features ? &features->at(c, r) : &evaluator->pca(n, r);
      }
      rc.invalid = WhyInvalid(map, c, pca, options.features);
    }
    if (rc.verdict == CellVerdict::kCandidate) {
      pending.push_back(k);  // unless unreachable
    } else {
      CountExclusion(rc.verdict, rc.invalid, out->excluded);
    }
  }
  return pending;
}

// Marks and counts the cells among `pending` the leg cannot reach with its foot on the cell's
// elevation: all at once (ClassifyReach), LegIkWorld where that cannot tell.
void ExcludeUnreachable(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                        double body_z_W, Leg leg, const std::vector<std::size_t>& pending,
                        LegSelection* out) {
  const auto n = static_cast<Eigen::Index>(pending.size());
  Eigen::ArrayXd x(n), y(n), z(n);
  for (Eigen::Index q = 0; q < n; ++q) {
    const RegionCell& rc = out->cells[pending[static_cast<std::size_t>(q)]];
    x[q] = rc.p_W.x();
    y[q] = rc.p_W.y();
    z[q] = Elevation(map, rc.cell);
  }
  std::vector<signed char> quick(pending.size());
  ClassifyReach(model, leg, pose, body_z_W, x, y, z, quick.data());
  for (std::size_t q = 0; q < pending.size(); ++q) {
    RegionCell& rc = out->cells[pending[q]];
    const bool ok =
        quick[q] >= 0 ? quick[q] == 1
                      : LegIkWorld(model, leg, pose, body_z_W,
                                   Eigen::Vector3d(rc.p_W.x(), rc.p_W.y(), Elevation(map, rc.cell)))
                            .ok();
    if (!ok) {
      rc.verdict = CellVerdict::kUnreachable;
      CountExclusion(rc.verdict, rc.invalid, out->excluded);
    }
  }
}

// The lowest and the highest cost of the candidates.
struct CostRange {
  double lo, hi;
};

// The cost W^T xi (Eq. 22) of the candidates among `pending`, counted in out->candidates.
CostRange CostCandidates(const CostWeights& weights, Leg leg,
                         const std::vector<std::size_t>& pending, LegSelection* out) {
  std::vector<std::size_t> index;
  std::vector<CandidateValues> values;
  for (const std::size_t k : pending) {
    const RegionCell& rc = out->cells[k];
    if (rc.verdict != CellVerdict::kCandidate) continue;
    index.push_back(k);
    values.push_back({&*rc.xi, rc.leg ? &*rc.leg : nullptr});
  }
  std::vector<double> cost(index.size());
  weights.Costs(leg, values, cost.data());  // Eq. 22
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t q = 0; q < index.size(); ++q) {
    out->cells[index[q]].cost = cost[q];
    lo = std::min(lo, cost[q]);
    hi = std::max(hi, cost[q]);
  }
  out->candidates += static_cast<int>(index.size());
  return {lo, hi};
}

// Min-max normalisation of the costs inside the region (Section 6.1), into every cell's
// `normalized` and into `grid`; excluded cells count as 1.
void NormalizeCosts(const CostRange& range, std::vector<RegionCell>& cells, CellGrid& grid) {
  const double lo = range.lo, hi = range.hi;
  for (RegionCell& rc : cells) {
    if (rc.verdict == CellVerdict::kCandidate) {
      rc.normalized = hi > lo ? (rc.cost - lo) / (hi - lo) : 0.0;
    } else {
      rc.normalized = 1.0;
    }
    grid.at(rc.cell) = rc.normalized;
  }
}

// The normalised cost of `normalized` averaged over `disk` around each candidate, into its
// `averaged`; cells outside the region count as 1 ("the costs of candidate footholds outside all
// the rectangles are set to ... 1", Sec. 6.1). Four candidates at a time, each summed in the
// disk's order: independent chains.
void AverageOverDisk(const CellDisk& disk, CellGrid& normalized, LegSelection* out) {
  std::vector<std::ptrdiff_t> disk_offsets;  // of the disk's cells in `normalized`, in order
  disk_offsets.reserve(disk.size());
  for (const CellOffset& o : disk.offsets()) disk_offsets.push_back(normalized.Offset(o));
  std::vector<std::size_t> candidates;
  candidates.reserve(static_cast<std::size_t>(out->candidates));
  for (std::size_t k = 0; k < out->cells.size(); ++k) {
    if (out->cells[k].verdict == CellVerdict::kCandidate) candidates.push_back(k);
  }
  const double disk_cells = static_cast<double>(disk.size());
  std::size_t q = 0;
  for (; q + 4 <= candidates.size(); q += 4) {
    const double* c[4];
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    for (int u = 0; u < 4; ++u) c[u] = &normalized.at(out->cells[candidates[q + u]].cell);
    for (const std::ptrdiff_t o : disk_offsets) {
      for (int u = 0; u < 4; ++u) sum[u] += c[u][o];
    }
    for (int u = 0; u < 4; ++u) out->cells[candidates[q + u]].averaged = sum[u] / disk_cells;
  }
  for (; q < candidates.size(); ++q) {
    RegionCell& rc = out->cells[candidates[q]];
    double sum = 0.0;
    const double* const center = &normalized.at(rc.cell);
    for (const std::ptrdiff_t o : disk_offsets) sum += center[o];
    rc.averaged = sum / disk_cells;
  }
}

// The index of the best candidate in the selector's order (CandidateRanksBefore); of equal ones
// the earlier (row-major) cell; nullopt without candidates.
std::optional<std::size_t> BestCandidate(const std::vector<RegionCell>& cells) {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const RegionCell& rc = cells[k];
    if (rc.verdict != CellVerdict::kCandidate) continue;
    if (!best || CandidateRanksBefore(rc, cells[*best])) best = k;
  }
  return best;
}

LegSelection SelectLeg(const RobotModel& model, const ElevationMap& map, const CostWeights& weights,
                       const BodyPose2& pose, double body_z_W, Leg leg,
                       const SelectionOptions& options, const FeatureMap* features,
                       RegionFeatureEvaluator* evaluator) {
  const GridGeometry& grid = map.geometry();
  if (features) {
    FOOTHOLD_CHECK(features->geometry().cols == grid.cols && features->geometry().rows == grid.rows,
                   "feature map grid differs from the elevation map");
  }
  LegSelection out;
  out.leg = leg;
  out.feature_set = &weights.feature_set();
  out.features = features ? features->options() : options.features;
  out.resolution_m = grid.resolution_m;
  out.p_W_default = DefaultFoothold(model, pose, leg);
  out.region_corners_W = CandidateRectangle(out.p_W_default, pose.heading_rad, options);
  const std::vector<CellIndex> region =
      CandidateRegionCells(grid, out.p_W_default, pose.heading_rad, options);
  if (region.empty()) return out;  // no cell centre in the rectangle: NoChoiceReason says so
  std::vector<std::optional<FeatureVector>> xi =
      RegionFeatureVectors(map, region, out.p_W_default, pose.heading_rad, features, evaluator);
  const CellBox box = BoundingBox(region);
  const std::vector<std::size_t> pending =
      JudgeTerrain(model, map, region, box, xi, options, features, evaluator, &out);
  if (options.check_reachability) {
    ExcludeUnreachable(model, map, pose, body_z_W, leg, pending, &out);
  }
  if (weights.feature_set().needs_leg_features()) {
    AddLegFeatures(model, map, pose, body_z_W, leg, options, pending, &out);
  }
  const CostRange costs = CostCandidates(weights, leg, pending, &out);
  if (out.candidates == 0) return out;
  const CellDisk disk(options.average_radius_m, grid.resolution_m);
  CellGrid normalized(box.i_min, box.j_min, box.i_max, box.j_max, disk.reach(), 1.0);
  NormalizeCosts(costs, out.cells, normalized);
  AverageOverDisk(disk, normalized, &out);
  out.chosen = BestCandidate(out.cells);
  if (out.chosen) {
    const RegionCell& rc = out.cells[*out.chosen];
    out.chosen_joints = LegIkWorld(model, leg, pose, body_z_W,
                                   Eigen::Vector3d(rc.p_W.x(), rc.p_W.y(), Elevation(map, rc.cell)))
                            .joints;
  }
  return out;
}

}  // namespace

SelectionResult SelectFootholds(const RobotModel& model, const ElevationMap& map,
                                const CostWeights& weights, const BodyPose2& pose,
                                const SelectionOptions& options, const FeatureMap* features) {
  options.Validate();
  RequireFinitePose(pose);
  SelectionResult result;
  result.pose = pose;
  result.body_z_W = options.body_z_W ? *options.body_z_W : BodyHeightOverMap(model, map, pose);
  // One evaluator for the four legs: its buffers are allocated once.
  std::optional<RegionFeatureEvaluator> evaluator;
  if (!features) evaluator.emplace(options.features);
  for (Leg leg : kAllLegs) {
    result.legs[leg] = SelectLeg(model, map, weights, pose, result.body_z_W, leg, options, features,
                                 evaluator ? &*evaluator : nullptr);
  }
  return result;
}

}  // namespace foothold
