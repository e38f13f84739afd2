#include "foothold/select/leg_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "foothold/core/error.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/select/checked_selection.h"

namespace foothold {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void Require(bool ok, const char* option, double value, const std::string& what) {
  if (ok) return;
  std::ostringstream out;
  out << "leg feature option " << option << " must be " << what << ", got " << value;
  throw UsageError(out.str());
}

// An axis-aligned box; its lower z bound is -inf for a map cell's column.
struct Box {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

// Distance from point p to box b [m] (0 inside).
double PointBoxDistance(const Eigen::Vector3d& p, const Box& b) {
  const Eigen::Vector3d excess = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0);
  return excess.norm();
}

// Exact distance from the segment a-b to box `box` [m]. Along the segment each axis is below,
// inside or above the box's slab on at most three intervals of the parameter t in [0, 1]; on
// every interval between these breakpoints the squared distance is one quadratic in t, whose
// minimum on the interval is taken in closed form.
double SegmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box) {
  const Eigen::Vector3d d = b - a;
  // 0, up to two breakpoints per axis, 1; unused entries stay 1 (empty intervals).
  std::array<double, 8> breaks;
  breaks.fill(1.0);
  breaks[0] = 0.0;
  std::size_t n = 1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    for (const double bound : {box.lo[k], box.hi[k]}) {
      if (!std::isfinite(bound)) continue;
      const double t = (bound - a[k]) / d[k];
      if (t > 0.0 && t < 1.0) breaks[n++] = t;
    }
  }
  std::sort(breaks.begin(), breaks.end());
  double best = kInf;
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    const double t0 = breaks[s], t1 = breaks[s + 1];
    if (s > 0 && t1 <= t0) continue;
    const Eigen::Vector3d mid = a + 0.5 * (t0 + t1) * d;
    double quad = 0.0, lin = 0.0;  // squared distance = quad t^2 + lin t + const
    for (int k = 0; k < 3; ++k) {
      double bound;
      if (mid[k] < box.lo[k]) {
        bound = box.lo[k];
      } else if (mid[k] > box.hi[k]) {
        bound = box.hi[k];
      } else {
        continue;
      }
      quad += d[k] * d[k];
      lin += 2.0 * (a[k] - bound) * d[k];
    }
    const double t = quad > 0.0 ? std::clamp(-lin / (2.0 * quad), t0, t1) : t0;
    best = std::min(best, PointBoxDistance(a + t * d, box));
  }
  return best;
}

// Distance from p to the segment a-b in the plane [m].
double PointSegmentDistance2(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                             const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// Smallest distance minus radius between capsule `c` (world frame) and the columns of the map's
// cells higher than obstacle_z, looking no farther than `cap` [m]; `cap` when none is nearer.
double CapsuleClearanceToColumns(const ElevationMap& map, const LegCapsule& c, double obstacle_z,
                                 double cap) {
  const GridGeometry& g = map.geometry();
  const double half = 0.5 * g.resolution;
  const double reach = c.radius_m + cap;
  const Eigen::Vector2d a2 = c.a_B.head<2>(), b2 = c.b_B.head<2>();
  const CellIndex lo = g.UncheckedCellAt(a2.cwiseMin(b2).array() - reach);
  const CellIndex hi = g.UncheckedCellAt(a2.cwiseMax(b2).array() + reach);
  const double z_low = std::min(c.a_B.z(), c.b_B.z());
  const double half_diagonal = half * std::sqrt(2.0);
  double best = cap;  // clearance found so far
  for (int j = std::max(0, lo.j); j <= std::min(g.rows - 1, hi.j); ++j) {
    for (int i = std::max(0, lo.i); i <= std::min(g.cols - 1, hi.i); ++i) {
      const std::optional<double> h = map.elevation(CellIndex{i, j});
      if (!h || *h <= obstacle_z) continue;
      const Eigen::Vector2d centre = g.CellCenter(CellIndex{i, j});
      // A lower bound first: the horizontal distance to the axis' projection and the height
      // of the axis' lowest end above the column's top.
      const double dh = std::max(0.0, PointSegmentDistance2(centre, a2, b2) - half_diagonal);
      const double dz = std::max(0.0, z_low - *h);
      if (std::hypot(dh, dz) - c.radius_m >= best) continue;
      const Box column{{centre.x() - half, centre.y() - half, -kInf},
                       {centre.x() + half, centre.y() + half, *h}};
      best = std::min(best, SegmentBoxDistance(c.a_B, c.b_B, column) - c.radius_m);
    }
  }
  return best;
}

// The stance inverse kinematics of one candidate: one IkResult per pose, each started from the
// previous pose's solution (as CheckLegAgainstMap).
std::vector<IkResult> SolveStance(const RobotModel& model, Leg leg,
                                  const std::vector<CheckPose>& poses,
                                  const Eigen::Vector3d& p_W_foot) {
  std::vector<IkResult> out;
  out.reserve(poses.size());
  std::optional<JointAngles> reference;
  for (const CheckPose& cp : poses) {
    out.push_back(LegIkWorld(model, leg, cp.pose, cp.body_z_W, p_W_foot, reference));
    if (out.back().ok()) reference = out.back().joints;
  }
  return out;
}

bool AllSolved(const std::vector<IkResult>& stance) {
  return std::all_of(stance.begin(), stance.end(), [](const IkResult& r) { return r.ok(); });
}

// Smallest distance of q's joints to their ranges [deg] (negative outside).
double JointMarginDeg(const std::array<JointRange, 3>& ranges, const JointAngles& q) {
  const std::array<double, 3> deg{RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad),
                                  RadToDeg(q.gamma_rad)};
  double m = kInf;
  for (int k = 0; k < 3; ++k) {
    m = std::min({m, deg[k] - ranges[k].min_deg, ranges[k].max_deg - deg[k]});
  }
  return m;
}

double ClearanceOfStance(const RobotModel& model, const ElevationMap& map, Leg leg,
                         const std::vector<CheckPose>& poses, const std::vector<IkResult>& stance,
                         const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  if (!AllSolved(stance)) return -options.max_clearance_m;
  const double obstacle_z = p_W_foot.z() + options.obstacle_above_foot_m;
  double best = options.max_clearance_m;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (const LegCapsule& c :
         LegCapsulesInWorld(model, leg, poses[k].pose, poses[k].body_z_W, *stance[k].joints)) {
      if (c.body < 2) continue;  // the thigh and the shank only (the hip links stay high)
      best = std::min(best, CapsuleClearanceToColumns(map, c, obstacle_z, best));
    }
  }
  return best;
}

double MarginOfStance(const RobotModel& model, Leg leg, const std::vector<IkResult>& stance,
                      const LegFeatureOptions& options) {
  const std::array<JointRange, 3> ranges = JointRanges(model, leg);
  double margin = kInf;
  for (const IkResult& r : stance) {
    double pose_margin = -kInf;
    if (r.ok()) {
      pose_margin = JointMarginDeg(ranges, *r.joints);
    } else {
      for (const JointAngles& q : r.all_solutions) {
        pose_margin = std::max(pose_margin, JointMarginDeg(ranges, q));
      }
    }
    margin = std::min(margin, std::max(pose_margin, options.unreachable_margin_deg));
  }
  return margin;
}

std::vector<CheckPose> StancePoses(const BodyPose2& pose, double body_z_W,
                                   const LegFeatureOptions& options) {
  return StanceCheckPoses(pose, body_z_W, options.stance_travel_m, options.stance_samples);
}

// EdgeDistanceAhead without validating the options.
double EdgeAhead(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                 const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  const GridGeometry& g = map.geometry();
  const Eigen::Vector2d p = p_W_foot.head<2>(), dir = pose.direction(), left = pose.left();
  const double half_width = model.foot_radius;
  // Half the extent of a cell's square along D.
  const double half_extent = 0.5 * g.resolution * (std::abs(dir.x()) + std::abs(dir.y()));
  // The corridor's bounding box: the foothold to edge_range_m + a cell ahead, foot_radius wide.
  const Eigen::Vector2d far = p + (options.edge_range_m + half_extent) * dir;
  const Eigen::Vector2d side = half_width * left.cwiseAbs();
  const CellIndex lo = g.UncheckedCellAt(p.cwiseMin(far) - side);
  const CellIndex hi = g.UncheckedCellAt(p.cwiseMax(far) + side);
  double best = options.edge_range_m;
  for (int j = std::max(0, lo.j); j <= std::min(g.rows - 1, hi.j); ++j) {
    for (int i = std::max(0, lo.i); i <= std::min(g.cols - 1, hi.i); ++i) {
      const Eigen::Vector2d v = g.CellCenter(CellIndex{i, j}) - p;
      const double along = v.dot(dir);
      if (along <= 0.0 || std::abs(v.dot(left)) > half_width + 1e-9) continue;
      const double distance = std::max(0.0, along - half_extent);
      if (distance >= best) continue;
      const std::optional<double> h = map.elevation(CellIndex{i, j});
      if (h && std::abs(*h - p_W_foot.z()) > options.edge_step_m) best = distance;
    }
  }
  return best;
}

// SupportTriangle without validating the options.
SupportTriangleFeature Triangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
                                const std::array<Eigen::Vector2d, 4>& p_W_feet,
                                const Eigen::Vector2d& p_W_center,
                                const LegFeatureOptions& options) {
  const auto& seq = options.gait_sequence;
  const auto it = std::find(seq.begin(), seq.end(), leg);
  const Leg next = seq[static_cast<std::size_t>((it - seq.begin() + 1) % 4)];
  std::array<Eigen::Vector2d, 3> t{p_W_candidate, {}, {}};
  int n = 1;
  for (const Leg l : kAllLegs) {
    if (l != leg && l != next) t[n++] = p_W_feet[static_cast<std::size_t>(LegIndex(l))];
  }
  FOOTHOLD_CHECK(n == 3, "support triangle needs two stance legs");
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  SupportTriangleFeature out;
  out.area_m2 = 0.5 * std::abs(cross(t[1] - t[0], t[2] - t[0]));
  double boundary = kInf;
  bool has_neg = false, has_pos = false;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = t[k];
    const Eigen::Vector2d& b = t[(k + 1) % 3];
    boundary = std::min(boundary, PointSegmentDistance2(p_W_center, a, b));
    const double side = cross(b - a, p_W_center - a);
    has_neg = has_neg || side < 0.0;
    has_pos = has_pos || side > 0.0;
  }
  const bool inside = !(has_neg && has_pos) && out.area_m2 > 0.0;
  out.com_margin_m = inside ? boundary : -boundary;
  return out;
}

}  // namespace

void LegFeatureOptions::Validate() const {
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto in_range = [](double v) { return v > 0.0 && v <= kMaxLegFeatureRangeM; };
  Require(non_negative(stance_travel_m), "stance_travel_m", stance_travel_m, "a number >= 0");
  Require(stance_samples >= 1 && stance_samples <= kMaxStanceSamples, "stance_samples",
          stance_samples, "in [1, " + std::to_string(kMaxStanceSamples) + "]");
  Require(non_negative(obstacle_above_foot_m), "obstacle_above_foot_m", obstacle_above_foot_m,
          "a number >= 0");
  Require(in_range(max_clearance_m), "max_clearance_m", max_clearance_m, "in (0, 1] m");
  Require(non_negative(edge_step_m), "edge_step_m", edge_step_m, "a number >= 0");
  Require(in_range(edge_range_m), "edge_range_m", edge_range_m, "in (0, 1] m");
  Require(std::isfinite(unreachable_margin_deg) && unreachable_margin_deg < 0.0,
          "unreachable_margin_deg", unreachable_margin_deg, "a negative number");
  std::array<bool, 4> seen{};
  for (const Leg leg : gait_sequence) seen[static_cast<std::size_t>(LegIndex(leg))] = true;
  if (!std::all_of(seen.begin(), seen.end(), [](bool b) { return b; })) {
    throw UsageError("leg feature option gait_sequence must name each of LF, RF, LB, RB once");
  }
}

double StanceClearance(const RobotModel& model, const ElevationMap& map, Leg leg,
                       const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_W_foot,
                       const LegFeatureOptions& options) {
  options.Validate();
  const std::vector<CheckPose> poses = StancePoses(pose, body_z_W, options);
  return ClearanceOfStance(model, map, leg, poses, SolveStance(model, leg, poses, p_W_foot),
                           p_W_foot, options);
}

double ReachMargin(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W,
                   const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  options.Validate();
  const std::vector<CheckPose> poses = StancePoses(pose, body_z_W, options);
  return MarginOfStance(model, leg, SolveStance(model, leg, poses, p_W_foot), options);
}

double EdgeDistanceAhead(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                         const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  options.Validate();
  return EdgeAhead(model, map, pose, p_W_foot, options);
}

SupportTriangleFeature SupportTriangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
                                       const std::array<Eigen::Vector2d, 4>& p_W_feet,
                                       const Eigen::Vector2d& p_W_center,
                                       const LegFeatureOptions& options) {
  options.Validate();
  return Triangle(leg, p_W_candidate, p_W_feet, p_W_center, options);
}

std::vector<LegFeatures> ComputeLegFeatures(const RobotModel& model, const ElevationMap& map,
                                            Leg leg, const BodyPose2& pose, double body_z_W,
                                            const std::array<Eigen::Vector2d, 4>& p_W_feet,
                                            const std::vector<Eigen::Vector3d>& candidates,
                                            const LegFeatureOptions& options) {
  options.Validate();
  const std::vector<CheckPose> poses = StancePoses(pose, body_z_W, options);
  std::vector<LegFeatures> out;
  out.reserve(candidates.size());
  for (const Eigen::Vector3d& p : candidates) {
    const std::vector<IkResult> stance = SolveStance(model, leg, poses, p);
    LegFeatures f;
    f.reachable = AllSolved(stance);
    f.stance_clearance_m = ClearanceOfStance(model, map, leg, poses, stance, p, options);
    f.reach_margin_deg = MarginOfStance(model, leg, stance, options);
    f.edge_distance_ahead_m = EdgeAhead(model, map, pose, p, options);
    f.support = Triangle(leg, p.head<2>(), p_W_feet, pose.p_W_center, options);
    out.push_back(f);
  }
  return out;
}

}  // namespace foothold
