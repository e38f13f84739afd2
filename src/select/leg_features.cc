#include "foothold/select/leg_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
  // Insertion sort of the few breakpoints (std::sort's overhead dominates at this size).
  for (std::size_t i = 2; i < n; ++i) {
    for (std::size_t j = i; j > 1 && breaks[j - 1] > breaks[j]; --j)
      std::swap(breaks[j - 1], breaks[j]);
  }
  double best = kInf;
  for (std::size_t s = 0; s < n; ++s) {
    const double t0 = breaks[s], t1 = breaks[s + 1];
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

// Side of the blocks of ObstacleGrid [m]: 5 cm, the paper's larger feature radius (Section 4.2).
// Per capsule the search visits about (2 (radius + cap) / side)^2 blocks and refines the few that
// can hold a nearer obstacle; 5 cm keeps both counts small at 1-2 cm cells.
constexpr double kBlockSideM = 0.05;

// Largest grid ComputeLegFeatures shares between its candidates [cells]: 4e6 (32 MB of heights),
// far more than the about 1 m x 1 m around one leg's candidates; a wider spread of candidates
// gets one grid per candidate instead (the same values, found more slowly).
constexpr double kMaxSharedGridCells = 4e6;

// The map cells of the world box lo..hi, clipped to the map: first cell (i0, j0) and counts.
struct CellBox {
  int i0{0}, j0{0}, cols{0}, rows{0};
  double cells() const { return static_cast<double>(cols) * rows; }
};

CellBox ClippedCellBox(const GridGeometry& g, const Eigen::Vector2d& lo,
                       const Eigen::Vector2d& hi) {
  const CellIndex c_lo = g.UncheckedCellAt(lo), c_hi = g.UncheckedCellAt(hi);
  CellBox b;
  b.i0 = std::max(0, c_lo.i);
  b.j0 = std::max(0, c_lo.j);
  b.cols = std::max(0, std::min(g.cols - 1, c_hi.i) - b.i0 + 1);
  b.rows = std::max(0, std::min(g.rows - 1, c_hi.j) - b.j0 + 1);
  return b;
}

// The measured heights of a box of map cells, copied densely (NaN unmeasured), with the highest
// height of every block of cells: the exact lower bound that lets a capsule skip whole blocks.
class ObstacleGrid {
 public:
  // The cells of `map` in `box`.
  ObstacleGrid(const ElevationMap& map, const CellBox& box)
      : g_(map.geometry()), i0_(box.i0), j0_(box.j0), cols_(box.cols), rows_(box.rows) {
    block_ = std::max(1, static_cast<int>(std::lround(kBlockSideM / g_.resolution)));
    bcols_ = (cols_ + block_ - 1) / block_;
    brows_ = (rows_ + block_ - 1) / block_;
    heights_.assign(static_cast<std::size_t>(cols_) * rows_, kNaN);
    block_max_.assign(static_cast<std::size_t>(bcols_) * brows_, -kInf);
    for (int j = 0; j < rows_; ++j) {
      for (int i = 0; i < cols_; ++i) {
        const std::optional<double> h = map.elevation(CellIndex{i0_ + i, j0_ + j});
        if (!h) continue;
        heights_[Index(i, j)] = *h;
        double& m = block_max_[static_cast<std::size_t>(j / block_) * bcols_ + i / block_];
        m = std::max(m, *h);
      }
    }
  }

  // Smallest distance minus radius between capsule `c` (world frame) and the columns of the
  // cells higher than obstacle_z, looking no farther than `cap` [m]; `cap` when none is nearer.
  // Blocks are refined nearest first and skipped once their lower bound reaches the best so far.
  double CapsuleClearance(const LegCapsule& c, double obstacle_z, double cap) const {
    const double reach = c.radius_m + cap;
    const Eigen::Vector2d lo = c.a_B.head<2>().cwiseMin(c.b_B.head<2>()).array() - reach;
    const Eigen::Vector2d hi = c.a_B.head<2>().cwiseMax(c.b_B.head<2>()).array() + reach;
    const CellIndex c_lo = g_.UncheckedCellAt(lo), c_hi = g_.UncheckedCellAt(hi);
    const int bi0 = std::max(0, c_lo.i - i0_) / block_, bj0 = std::max(0, c_lo.j - j0_) / block_;
    const int bi1 = std::min(cols_ - 1, c_hi.i - i0_), bj1 = std::min(rows_ - 1, c_hi.j - j0_);
    std::vector<std::pair<double, int>> blocks;  // lower bound, block index
    for (int bj = bj0; bj * block_ <= bj1; ++bj) {
      for (int bi = bi0; bi * block_ <= bi1; ++bi) {
        const double top = block_max_[static_cast<std::size_t>(bj) * bcols_ + bi];
        if (top <= obstacle_z) continue;
        const double bound =
            SegmentBoxDistance(c.a_B, c.b_B, Column(bi * block_, bj * block_, block_, top)) -
            c.radius_m;
        if (bound < cap) blocks.emplace_back(bound, bj * bcols_ + bi);
      }
    }
    std::sort(blocks.begin(), blocks.end());
    const Eigen::Vector2d a2 = c.a_B.head<2>(), b2 = c.b_B.head<2>();
    const double z_low = std::min(c.a_B.z(), c.b_B.z());
    const double half_diagonal = 0.5 * std::sqrt(2.0) * g_.resolution;
    double best = cap;
    for (const auto& [bound, b] : blocks) {
      if (bound >= best) break;
      const int bi = b % bcols_, bj = b / bcols_;
      for (int j = bj * block_; j < std::min(rows_, (bj + 1) * block_); ++j) {
        for (int i = bi * block_; i < std::min(cols_, (bi + 1) * block_); ++i) {
          const double h = heights_[Index(i, j)];
          if (!(h > obstacle_z)) continue;  // also skips NaN (unmeasured)
          // A cheaper lower bound first: the horizontal distance to the axis' projection and the
          // height of the axis' lowest end above the column's top.
          const Eigen::Vector2d centre = CellCentre(i, j);
          const double dh = std::max(0.0, PointSegmentDistance2(centre, a2, b2) - half_diagonal);
          if (std::hypot(dh, std::max(0.0, z_low - h)) - c.radius_m >= best) continue;
          best = std::min(best, SegmentBoxDistance(c.a_B, c.b_B, Column(i, j, 1, h)) - c.radius_m);
        }
      }
    }
    return best;
  }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::size_t Index(int i, int j) const { return static_cast<std::size_t>(j) * cols_ + i; }

  Eigen::Vector2d CellCentre(int i, int j) const {
    return g_.origin + g_.resolution * Eigen::Vector2d(i0_ + i + 0.5, j0_ + j + 0.5);
  }

  // The solid column under `top` of the n x n cells from local cell (i, j).
  Box Column(int i, int j, int n, double top) const {
    const Eigen::Vector2d lo = g_.origin + g_.resolution * Eigen::Vector2d(i0_ + i, j0_ + j);
    const Eigen::Vector2d hi = lo + g_.resolution * Eigen::Vector2d(n, n);
    return Box{{lo.x(), lo.y(), -kInf}, {hi.x(), hi.y(), top}};
  }

  GridGeometry g_;
  int i0_{0}, j0_{0}, cols_{0}, rows_{0};
  int block_{1}, bcols_{0}, brows_{0};
  std::vector<double> heights_;
  std::vector<double> block_max_;
};

// The xy box within `reach` [m] of every capsule of `capsules`.
std::pair<Eigen::Vector2d, Eigen::Vector2d> ReachBox(const std::vector<LegCapsule>& capsules,
                                                     double reach) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
  for (const LegCapsule& c : capsules) {
    const double r = c.radius_m + reach;
    lo = lo.cwiseMin((c.a_B.head<2>().cwiseMin(c.b_B.head<2>()).array() - r).matrix());
    hi = hi.cwiseMax((c.a_B.head<2>().cwiseMax(c.b_B.head<2>()).array() + r).matrix());
  }
  return {lo, hi};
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

// The thigh and shank capsules (bodies 2 and 3: the hip links stay high) over the stance of one
// candidate; empty when some pose is unreachable.
std::vector<LegCapsule> StanceCapsules(const RobotModel& model, Leg leg,
                                       const std::vector<CheckPose>& poses,
                                       const std::vector<IkResult>& stance) {
  std::vector<LegCapsule> out;
  if (!AllSolved(stance)) return out;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (LegCapsule& c :
         LegCapsulesInWorld(model, leg, poses[k].pose, poses[k].body_z_W, *stance[k].joints)) {
      if (c.body >= 2) out.push_back(std::move(c));
    }
  }
  return out;
}

// StanceClearance of one candidate from its stance capsules (empty: unreachable) on `grid`, which
// covers ReachBox(capsules, max_clearance_m).
double ClearanceOfStance(const ObstacleGrid& grid, const std::vector<LegCapsule>& capsules,
                         const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  if (capsules.empty()) return -options.max_clearance_m;
  const double obstacle_z = p_W_foot.z() + options.obstacle_above_foot_m;
  double best = options.max_clearance_m;
  for (const LegCapsule& c : capsules) best = grid.CapsuleClearance(c, obstacle_z, best);
  return best;
}

// The grid one candidate's StanceClearance needs.
ObstacleGrid GridFor(const ElevationMap& map, const std::vector<LegCapsule>& capsules,
                     const LegFeatureOptions& options) {
  if (capsules.empty()) return ObstacleGrid(map, CellBox{});
  const auto [lo, hi] = ReachBox(capsules, options.max_clearance_m);
  return ObstacleGrid(map, ClippedCellBox(map.geometry(), lo, hi));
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

// NextSupportTriangle without validating the options.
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
  const std::vector<LegCapsule> capsules =
      StanceCapsules(model, leg, poses, SolveStance(model, leg, poses, p_W_foot));
  return ClearanceOfStance(GridFor(map, capsules, options), capsules, p_W_foot, options);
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

SupportTriangleFeature NextSupportTriangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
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
  // The stance of every candidate first, so that one grid can serve them all.
  std::vector<std::vector<IkResult>> stances;
  std::vector<std::vector<LegCapsule>> capsules;
  std::vector<LegCapsule> all;
  stances.reserve(candidates.size());
  capsules.reserve(candidates.size());
  for (const Eigen::Vector3d& p : candidates) {
    stances.push_back(SolveStance(model, leg, poses, p));
    capsules.push_back(StanceCapsules(model, leg, poses, stances.back()));
    all.insert(all.end(), capsules.back().begin(), capsules.back().end());
  }
  std::optional<ObstacleGrid> shared;
  if (!all.empty()) {
    const auto [lo, hi] = ReachBox(all, options.max_clearance_m);
    const CellBox box = ClippedCellBox(map.geometry(), lo, hi);
    if (box.cells() <= kMaxSharedGridCells) shared.emplace(map, box);
  }
  std::vector<LegFeatures> out;
  out.reserve(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Eigen::Vector3d& p = candidates[k];
    LegFeatures f;
    f.reachable = AllSolved(stances[k]);
    f.stance_clearance_m =
        shared ? ClearanceOfStance(*shared, capsules[k], p, options)
               : ClearanceOfStance(GridFor(map, capsules[k], options), capsules[k], p, options);
    f.reach_margin_deg = MarginOfStance(model, leg, stances[k], options);
    f.edge_distance_ahead_m = EdgeAhead(model, map, pose, p, options);
    f.support = Triangle(leg, p.head<2>(), p_W_feet, pose.p_W_center, options);
    out.push_back(f);
  }
  return out;
}

}  // namespace foothold
