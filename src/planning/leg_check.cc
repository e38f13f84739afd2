#include "foothold/planning/leg_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"

namespace foothold {
namespace {

void Require(bool ok, const char* option, double value, const char* what) {
  if (ok) return;
  std::ostringstream out;
  out << "leg check option " << option << " must be " << what << ", got " << value;
  throw InputError(out.str());
}

// Accumulates the heights of cells into MapHeightStats.
struct StatsAccumulator {
  MapHeightStats stats;
  double sum{0.0};
  double spread_sigmas{0.0};
  void Add(const ElevationMap& map, CellIndex c) {
    ++stats.cells;
    const std::optional<double> z = map.elevation(c);
    if (!z) return;
    double lo = *z, hi = *z;
    if (spread_sigmas > 0.0) {
      const CellMoments& m = map.moments(c);
      const double mean = m.sz / m.count;
      const double sd = std::sqrt(std::max(0.0, m.szz / m.count - mean * mean));
      lo -= spread_sigmas * sd;
      hi += spread_sigmas * sd;
    }
    if (stats.valid == 0) {
      stats.min_z = lo;
      stats.max_z = hi;
    } else {
      stats.min_z = std::min(stats.min_z, lo);
      stats.max_z = std::max(stats.max_z, hi);
    }
    ++stats.valid;
    sum += *z;
  }
  MapHeightStats Finish() {
    if (stats.valid > 0) stats.mean_z = sum / stats.valid;
    return stats;
  }
};

// Distance from p to the segment a-b.
double DistanceToSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

template <typename Inside>
MapHeightStats CollectInBox(const ElevationMap& map, const Eigen::Vector2d& lo,
                            const Eigen::Vector2d& hi, const Inside& inside,
                            const Eigen::Vector2d& p_own, double spread_sigmas = 0.0) {
  const GridGeometry& g = map.geometry();
  StatsAccumulator acc;
  acc.spread_sigmas = spread_sigmas;
  const CellIndex c_lo = g.UncheckedCellAt(lo);
  const CellIndex c_hi = g.UncheckedCellAt(hi);
  const std::optional<CellIndex> own = g.CellAt(p_own);
  bool own_seen = false;
  for (int j = std::max(0, c_lo.j); j <= std::min(g.rows - 1, c_hi.j); ++j) {
    for (int i = std::max(0, c_lo.i); i <= std::min(g.cols - 1, c_hi.i); ++i) {
      const CellIndex c{i, j};
      if (!inside(g.CellCenter(c))) continue;
      if (own && c == *own) own_seen = true;
      acc.Add(map, c);
    }
  }
  // The cell under the point itself always belongs to its neighbourhood.
  if (own && !own_seen) acc.Add(map, *own);
  return acc.Finish();
}

// Smallest clearance between a capsule a-b of radius `radius` and the map's obstacle cells
// (cells higher than `obstacle_z`); +inf when no obstacle cell is near.
double CapsuleClearance(const ElevationMap& map, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        double radius, double obstacle_z, const LegCheckOptions& options) {
  const double length = (b - a).norm();
  const int samples =
      std::max(2, static_cast<int>(std::ceil(length / options.sample_spacing_m)) + 1);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(s) / (samples - 1));
    const MapHeightStats h = HeightsInDisc(map, p.head<2>(), radius + options.clearance_m);
    if (h.valid == 0 || h.max_z <= obstacle_z) continue;
    best = std::min(best, p.z() - radius - h.max_z);
  }
  return best;
}

}  // namespace

MapHeightStats HeightsInDisc(const ElevationMap& map, const Eigen::Vector2d& p_W, double radius_m,
                             double spread_sigmas) {
  const Eigen::Vector2d r(radius_m, radius_m);
  return CollectInBox(
      map, p_W - r, p_W + r,
      [&](const Eigen::Vector2d& c) { return (c - p_W).norm() <= radius_m + 1e-9; }, p_W,
      spread_sigmas);
}

MapHeightStats HeightsAlongSegment(const ElevationMap& map, const Eigen::Vector2d& a_W,
                                   const Eigen::Vector2d& b_W, double radius_m) {
  const Eigen::Vector2d r(radius_m, radius_m);
  return CollectInBox(
      map, a_W.cwiseMin(b_W) - r, a_W.cwiseMax(b_W) + r,
      [&](const Eigen::Vector2d& c) { return DistanceToSegment(a_W, b_W, c) <= radius_m + 1e-9; },
      a_W);
}

void LegCheckOptions::Validate() const {
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(non_negative(clearance_m), "clearance_m", clearance_m, "a number >= 0");
  Require(non_negative(obstacle_above_foot_m), "obstacle_above_foot_m", obstacle_above_foot_m,
          "a number >= 0");
  Require(non_negative(support_margin_m), "support_margin_m", support_margin_m, "a number >= 0");
  Require(non_negative(support_tolerance_m), "support_tolerance_m", support_tolerance_m,
          "a number >= 0");
  Require(non_negative(support_spread_sigmas), "support_spread_sigmas", support_spread_sigmas,
          "a number >= 0");
  Require(support_min_mapped >= 0.0 && support_min_mapped <= 1.0, "support_min_mapped",
          support_min_mapped, "in [0, 1]");
  Require(positive(sample_spacing_m), "sample_spacing_m", sample_spacing_m, "a positive number");
}

LegCheckOptions LegCheckOptionsForFoot(const RobotModel& model) {
  LegCheckOptions options;
  const double r = model.foot_radius_m;
  if (!(std::isfinite(r) && r > 0.0)) {
    throw InputError("the leg check needs a robot foot_radius_m > 0, got " + FormatFixed(r, 4));
  }
  const double scale = r / RobotModel{}.foot_radius_m;
  if (scale == 1.0) return options;  // bit for bit the defaults
  options.support_margin_m *= scale;
  options.support_tolerance_m *= scale;
  return options;
}

std::string_view LegCheckFailureName(LegCheckFailure failure) {
  const std::optional<std::string_view> name = EnumName(kLegCheckFailureNames, failure);
  FOOTHOLD_CHECK(name, "unknown leg check failure " << static_cast<int>(failure));
  return *name;
}

LegCheckResult CheckLegAgainstMap(const RobotModel& model, const ElevationMap& map, Leg leg,
                                  const Eigen::Vector3d& p_W_foot,
                                  const std::vector<CheckPose>& poses,
                                  const LegCheckOptions& options) {
  options.Validate();
  LegCheckResult result;
  result.min_clearance_m = std::numeric_limits<double>::infinity();
  // 1. The ground under the foot: level and mapped.
  const MapHeightStats support =
      HeightsInDisc(map, p_W_foot.head<2>(), model.foot_radius_m + options.support_margin_m,
                    options.support_spread_sigmas);
  result.failure = LegCheckFailure::kSupport;
  if (support.valid_fraction() < options.support_min_mapped) {
    result.reason = "support: only " + FormatFixed(100.0 * support.valid_fraction(), 0) +
                    " % of the ground under the foot is mapped";
    return result;
  }
  if (support.max_z - p_W_foot.z() > options.support_tolerance_m) {
    result.reason = "support: a rise of " + FormatFixed(support.max_z - p_W_foot.z(), 3) +
                    " m next to the foot";
    return result;
  }
  if (p_W_foot.z() - support.min_z > options.support_tolerance_m) {
    result.reason =
        "support: a drop of " + FormatFixed(p_W_foot.z() - support.min_z, 3) + " m under the foot";
    return result;
  }
  // 2. The leg at every pose: reachable, thigh and shank clear of the obstacle cells.
  const double obstacle_z = p_W_foot.z() + options.obstacle_above_foot_m;
  std::optional<JointAngles> reference;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const CheckPose& cp = poses[k];
    const IkResult ik = LegIkWorld(model, leg, cp.pose, cp.body_z_W, p_W_foot, reference);
    if (!ik.ok()) {
      result.failure = LegCheckFailure::kUnreachable;
      result.reason = "unreachable at pose " + std::to_string(k) + ": " + ik.failure;
      return result;
    }
    reference = ik.joints;
    // The leg model's capsules (leg_shapes.h): the shank is the last link, the rest count as the
    // thigh (the paper's rod c, a URDF's hip links).
    double thigh = std::numeric_limits<double>::infinity(), shank = thigh;
    std::string thigh_link, shank_link;
    for (const LegCapsule& c : LegCapsulesInWorld(model, leg, cp.pose, cp.body_z_W, *ik.joints)) {
      const double clearance = CapsuleClearance(map, c.a_B, c.b_B, c.radius_m, obstacle_z, options);
      double& worst = c.body == 3 ? shank : thigh;
      if (clearance < worst) {
        worst = clearance;
        (c.body == 3 ? shank_link : thigh_link) = c.link;
      }
    }
    result.min_clearance_m = std::min({result.min_clearance_m, thigh, shank});
    if (thigh < options.clearance_m || shank < options.clearance_m) {
      const bool is_thigh = thigh < shank;
      result.clearance_only = true;
      result.failure = is_thigh ? LegCheckFailure::kThigh : LegCheckFailure::kShank;
      result.reason = std::string(is_thigh ? "thigh" : "shank") + " clearance " +
                      FormatFixed(is_thigh ? thigh : shank, 3) + " m at pose " + std::to_string(k) +
                      " (" + (is_thigh ? thigh_link : shank_link) + ")";
      return result;
    }
  }
  result.ok = true;
  result.failure = LegCheckFailure::kNone;
  return result;
}

}  // namespace foothold
