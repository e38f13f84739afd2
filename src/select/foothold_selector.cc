#include "foothold/select/foothold_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "foothold/core/error.h"
#include "foothold/features/cell_disk.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void RequirePositive(double value, const char* option) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream out;
    out << "selection option " << option << " must be a positive number, got " << value;
    throw InputError(out.str());
  }
}

void RequireNonNegative(double value, const char* option) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream out;
    out << "selection option " << option << " must be a number >= 0, got " << value;
    throw InputError(out.str());
  }
}

// Key of a cell for hash lookups (cells of one region are few).
std::int64_t CellKey(CellIndex c) {
  return (static_cast<std::int64_t>(c.j) << 32) ^ static_cast<std::uint32_t>(c.i);
}

}  // namespace

std::string_view SelectionModeName(SelectionMode mode) {
  return mode == SelectionMode::kRect ? "rect" : "line";
}

SelectionMode ParseSelectionMode(std::string_view text, std::string_view what) {
  if (text == "rect") return SelectionMode::kRect;
  if (text == "line") return SelectionMode::kLine;
  throw InputError(std::string(what) + ": unknown selection mode '" + std::string(text) +
                   "' (expected rect or line)");
}

void SelectionOptions::Validate() const {
  RequireNonNegative(ahead_m, "ahead");
  RequireNonNegative(behind_m, "behind");
  RequireNonNegative(side_m, "side");
  RequirePositive(curvature_limit, "curvature limit");
  RequireNonNegative(average_radius_m, "average radius");
  if (body_z_W && !std::isfinite(*body_z_W)) {
    throw InputError("selection option body height must be finite");
  }
  features.Validate();
}

std::string_view CellVerdictName(CellVerdict verdict) {
  switch (verdict) {
    case CellVerdict::kCandidate: return "candidate";
    case CellVerdict::kInvalid: return "invalid";
    case CellVerdict::kCurvature: return "curvature";
    case CellVerdict::kUnreachable: return "unreachable";
  }
  FOOTHOLD_CHECK(false, "unknown verdict " << static_cast<int>(verdict));
}

std::optional<Eigen::Vector2d> LegSelection::p_W_chosen() const {
  if (!chosen) return std::nullopt;
  return cells[*chosen].p_W;
}

std::string LegSelection::NoChoiceReason() const {
  if (chosen) return {};
  std::ostringstream out;
  out << "no foothold left for " << LegName(leg) << ": " << cells.size() << " cells in the region ("
      << off_map << " off the map), " << excluded.invalid << " invalid, " << excluded.curvature
      << " too curved, " << excluded.unreachable << " unreachable";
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
  const Eigen::Vector2d d(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d l(-d.y(), d.x());
  std::vector<CellIndex> cells;
  constexpr double kTol = 1e-9;  // cell centres exactly on the boundary belong to the region
  if (options.mode == SelectionMode::kLine) {
    // The cells the segment passes through, sampled at a quarter cell.
    const double length = options.ahead_m + options.behind_m;
    const int steps = std::max(1, static_cast<int>(std::ceil(length / (grid.resolution / 4.0))));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d p = p_W_default + (-options.behind_m + length * s / steps) * d;
      const CellIndex c = grid.UncheckedCellAt(p);
      if (std::find(cells.begin(), cells.end(), c) == cells.end()) cells.push_back(c);
    }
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
      for (int i = c_lo.i - 1; i <= c_hi.i + 1; ++i) {
        const Eigen::Vector2d v = grid.CellCenter({i, j}) - p_W_default;
        const double x = v.dot(d);
        const double y = v.dot(l);
        if (x >= -options.behind_m - kTol && x <= options.ahead_m + kTol &&
            std::abs(y) <= options.side_m + kTol) {
          cells.push_back({i, j});
        }
      }
    }
  }
  std::sort(cells.begin(), cells.end(),
            [](CellIndex a, CellIndex b) { return a.j != b.j ? a.j < b.j : a.i < b.i; });
  return cells;
}

double BodyHeightOverMap(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose) {
  const Eigen::Vector2d d = pose.direction();
  const Eigen::Vector2d l = pose.left();
  double sum = 0.0;
  std::size_t n = 0;
  const double res = map.resolution();
  // Sample the trunk footprint (2a x 2b, Table 1) on the grid's own spacing.
  for (double x = -model.a; x <= model.a + 1e-12; x += res) {
    for (double y = -model.b; y <= model.b + 1e-12; y += res) {
      if (auto z = map.ElevationAt(pose.p_W_center + x * d + y * l)) {
        sum += *z;
        ++n;
      }
    }
  }
  if (n == 0) {
    std::ostringstream out;
    out << "the robot at (" << pose.p_W_center.x() << ", " << pose.p_W_center.y()
        << ") is off the map: no mapped cell under its trunk";
    throw InputError(out.str());
  }
  return sum / static_cast<double>(n) + model.body_height;
}

LegSelection SelectLegFoothold(const RobotModel& model, const ElevationMap& map,
                               const CostWeights& weights, const BodyPose2& pose, double body_z_W,
                               Leg leg, const SelectionOptions& options,
                               const FeatureMap* features) {
  options.Validate();
  const GridGeometry& grid = map.geometry();
  if (features) {
    FOOTHOLD_CHECK(features->geometry().cols == grid.cols && features->geometry().rows == grid.rows,
                   "feature map grid differs from the elevation map");
  }
  LegSelection out;
  out.leg = leg;
  out.p_W_default = DefaultFoothold(model, pose, leg);
  out.region_corners_W = CandidateRectangle(out.p_W_default, pose.heading_rad, options);

  // 1. Features, cost and exclusions of every region cell.
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const CellIndex c : CandidateRegionCells(grid, out.p_W_default, pose.heading_rad, options)) {
    RegionCell rc;
    rc.cell = c;
    rc.p_W = grid.CellCenter(c);
    rc.cost = kNaN;
    if (!grid.Contains(c)) {
      ++out.off_map;
      rc.verdict = CellVerdict::kInvalid;
      ++out.excluded.invalid;
      out.cells.push_back(rc);
      continue;
    }
    rc.xi = features
                ? ComputeFeatureVector(map, *features, c, out.p_W_default, pose.heading_rad)
                : ComputeFeatureVector(map, c, out.p_W_default, pose.heading_rad, options.features);
    if (!rc.xi) {
      rc.verdict = CellVerdict::kInvalid;
      ++out.excluded.invalid;
    } else if ((*rc.xi)[kCurvature2cm] > options.curvature_limit ||
               (*rc.xi)[kCurvature5cm] > options.curvature_limit) {
      rc.verdict = CellVerdict::kCurvature;
      ++out.excluded.curvature;
    } else if (options.check_reachability &&
               !LegIkWorld(model, leg, pose, body_z_W,
                           Eigen::Vector3d(rc.p_W.x(), rc.p_W.y(), *map.elevation(c)))
                    .ok()) {
      rc.verdict = CellVerdict::kUnreachable;
      ++out.excluded.unreachable;
    } else {
      rc.verdict = CellVerdict::kCandidate;
      rc.cost = weights.Cost(leg, *rc.xi);  // Eq. 22
      lo = std::min(lo, rc.cost);
      hi = std::max(hi, rc.cost);
      ++out.candidates;
    }
    out.cells.push_back(rc);
  }
  if (out.candidates == 0) return out;

  // 2. Min-max normalisation inside the region (Section 6.1); excluded cells count as 1.
  std::unordered_map<std::int64_t, double> normalized;
  normalized.reserve(out.cells.size() * 2);
  for (RegionCell& rc : out.cells) {
    if (rc.verdict == CellVerdict::kCandidate) {
      rc.normalized = hi > lo ? (rc.cost - lo) / (hi - lo) : 0.0;
    } else {
      rc.normalized = 1.0;
    }
    normalized[CellKey(rc.cell)] = rc.normalized;
  }

  // 3. Average over the circle around each candidate; cells outside the region count as 1
  //    ("the costs of candidate footholds outside all the rectangles are set to ... 1", Sec. 6.1).
  const CellDisk disk(options.average_radius_m, grid.resolution);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < out.cells.size(); ++k) {
    RegionCell& rc = out.cells[k];
    if (rc.verdict != CellVerdict::kCandidate) continue;
    double sum = 0.0;
    for (const CellOffset& o : disk.offsets()) {
      const auto it = normalized.find(CellKey({rc.cell.i + o.di, rc.cell.j + o.dj}));
      sum += it == normalized.end() ? 1.0 : it->second;
    }
    rc.averaged = sum / static_cast<double>(disk.size());
    // Lowest average wins; ties go to the lower raw cost, then to the earlier (row-major) cell.
    if (rc.averaged < best ||
        (rc.averaged == best && out.chosen && rc.cost < out.cells[*out.chosen].cost)) {
      best = rc.averaged;
      out.chosen = k;
    }
  }
  if (out.chosen) {
    const RegionCell& rc = out.cells[*out.chosen];
    out.chosen_joints = LegIkWorld(model, leg, pose, body_z_W,
                                   Eigen::Vector3d(rc.p_W.x(), rc.p_W.y(), *map.elevation(rc.cell)))
                            .joints;
  }
  return out;
}

SelectionResult SelectFootholds(const RobotModel& model, const ElevationMap& map,
                                const CostWeights& weights, const BodyPose2& pose,
                                const SelectionOptions& options, const FeatureMap* features) {
  options.Validate();
  SelectionResult result;
  result.pose = pose;
  result.body_z_W = options.body_z_W ? *options.body_z_W : BodyHeightOverMap(model, map, pose);
  for (Leg leg : kAllLegs) {
    result.legs[static_cast<std::size_t>(LegIndex(leg))] =
        SelectLegFoothold(model, map, weights, pose, result.body_z_W, leg, options, features);
  }
  return result;
}

}  // namespace foothold
