#include "foothold/planning/leg_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/simd.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"

namespace foothold {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void Require(bool ok, const char* option, double value, const std::string& what) {
  if (ok) return;
  std::ostringstream out;
  out << "leg feature option " << option << " must be " << what << ", got " << value;
  throw UsageError(out.str());
}

// Squared distance from p to the segment a-b in the plane [m^2].
double PointSegmentSquaredDistance2(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                    const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).squaredNorm();
}

// One stance pose with the cosine and sine of its heading computed once: WorldToBody and
// BodyToWorld of a level pose written out with them (the same arithmetic, the same results),
// for the many points the stance features transform.
struct PoseFrame {
  explicit PoseFrame(const CheckPose& p)
      : cp(p),
        level(p.pose.level()),
        c(std::cos(p.pose.heading_rad)),
        s(std::sin(p.pose.heading_rad)) {}
  Eigen::Vector3d ToBody(const Eigen::Vector3d& p_W) const {
    if (!level) return WorldToBody(cp.pose, cp.body_z_W, p_W);
    const double dx = p_W.x() - cp.pose.p_W_center.x(), dy = p_W.y() - cp.pose.p_W_center.y();
    return {c * dx + s * dy, -s * dx + c * dy, p_W.z() - cp.body_z_W};
  }
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& p_B) const {
    if (!level) return BodyToWorld(cp.pose, cp.body_z_W, p_B);
    return {cp.pose.p_W_center.x() + c * p_B.x() - s * p_B.y(),
            cp.pose.p_W_center.y() + s * p_B.x() + c * p_B.y(), cp.body_z_W + p_B.z()};
  }
  CheckPose cp;
  bool level;
  double c, s;
};

std::vector<PoseFrame> Frames(const std::vector<CheckPose>& poses) {
  return std::vector<PoseFrame>(poses.begin(), poses.end());
}

// The stance inverse kinematics of one candidate: one IkResult per pose, each started from the
// previous pose's solution (as CheckLegAgainstMap).
std::vector<IkResult> SolveStance(const RobotModel& model, Leg leg,
                                  const std::vector<PoseFrame>& poses,
                                  const Eigen::Vector3d& p_W_foot) {
  std::vector<IkResult> out;
  out.reserve(poses.size());
  std::optional<JointAngles> reference;
  for (const PoseFrame& f : poses) {
    out.push_back(LegIkBody(model, leg, f.ToBody(p_W_foot), reference));  // = LegIkWorld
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
                                       const std::vector<PoseFrame>& poses,
                                       const std::vector<IkResult>& stance) {
  std::vector<LegCapsule> out;
  if (!AllSolved(stance)) return out;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    // = LegCapsulesInWorld
    for (LegCapsule& c : LegCapsulesInBody(model, leg, *stance[k].joints)) {
      if (c.body < 2) continue;
      c.a_B = poses[k].ToWorld(c.a_B);
      c.b_B = poses[k].ToWorld(c.b_B);
      out.push_back(std::move(c));
    }
  }
  return out;
}

// The xy box of the end points of capsules, grown by `capsules` (start: lo = +inf, hi = -inf,
// the empty box).
void GrowCapsuleBox(const std::vector<LegCapsule>& capsules, Eigen::Vector2d* lo,
                    Eigen::Vector2d* hi) {
  for (const LegCapsule& c : capsules) {
    *lo = lo->cwiseMin(c.a_B.head<2>()).cwiseMin(c.b_B.head<2>());
    *hi = hi->cwiseMax(c.a_B.head<2>()).cwiseMax(c.b_B.head<2>());
  }
}

// StanceClearance of one candidate from its stance capsules (empty: unreachable) on `grid`.
double ClearanceOfStance(const RobotModel& model, const LegHeightGrid& grid,
                         const std::vector<LegCapsule>& capsules, const Eigen::Vector3d& p_W_foot,
                         const LegFeatureOptions& options) {
  const double cap = options.max_clearance_m;
  if (capsules.empty()) return -cap;
  LegClearance c;
  const Eigen::Vector3d sphere = p_W_foot + Eigen::Vector3d(0.0, 0.0, model.foot_radius_m);
  MeasureLegClearance(grid, capsules, sphere, p_W_foot.z(), options, cap, &c);
  return std::clamp(c.clearance_m, -cap, cap);
}

// The grid that capsules whose end points lie in the xy box lo..hi need: the box widened by a
// cell (an empty box: an empty grid).
LegHeightGrid GridFor(const RobotModel& model, const ElevationMap& map, const Eigen::Vector2d& lo,
                      const Eigen::Vector2d& hi) {
  const double margin = map.resolution_m();
  return LegHeightGrid(map, LegClearanceRadius(model), lo.array() - margin, hi.array() + margin);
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

std::vector<PoseFrame> StancePoses(const BodyPose2& pose, double body_z_W,
                                   const LegFeatureOptions& options) {
  return Frames(StanceCheckPoses(pose, body_z_W, options.stance_travel_m, options.stance_samples));
}

// The measured heights of a box of map cells, copied densely (NaN unmeasured): cheap lookups
// for the many cells EdgeAhead visits.
class DenseHeights {
 public:
  DenseHeights(const ElevationMap& map, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi)
      : g_(map.geometry()) {
    const CellIndex a = g_.UncheckedCellAt(lo), b = g_.UncheckedCellAt(hi);
    i0_ = std::max(0, a.i);
    j0_ = std::max(0, a.j);
    cols_ = std::max(0, std::min(g_.cols - 1, b.i) - i0_ + 1);
    rows_ = std::max(0, std::min(g_.rows - 1, b.j) - j0_ + 1);
    z_.resize(static_cast<std::size_t>(cols_) * rows_);
    for (int j = 0; j < rows_; ++j) {
      for (int i = 0; i < cols_; ++i) {
        z_[static_cast<std::size_t>(j) * cols_ + i] =
            map.ElevationLinear(g_.Linear(CellIndex{i0_ + i, j0_ + j}));
      }
    }
  }
  const GridGeometry& grid() const { return g_; }
  // The row stride of the box.
  int stride() const { return cols_; }
  // The heights of the cells (i + di, j + dj) for di in [lo.i, hi.i] and dj in [lo.j, hi.j], as
  // a pointer to (i, j) (rows stride() apart), when all of them lie in the box; null otherwise.
  const double* Window(int i, int j, CellIndex lo, CellIndex hi) const {
    i -= i0_;
    j -= j0_;
    if (i + lo.i < 0 || j + lo.j < 0 || i + hi.i >= cols_ || j + hi.j >= rows_) return nullptr;
    return &z_[static_cast<std::size_t>(j) * cols_ + i];
  }
  // Height of map cell (i, j); NaN when unmeasured or outside the box.
  double at(int i, int j) const {
    i -= i0_;
    j -= j0_;
    if (i < 0 || j < 0 || i >= cols_ || j >= rows_) return kNaN;
    return z_[static_cast<std::size_t>(j) * cols_ + i];
  }

 private:
  GridGeometry g_;
  int i0_{0}, j0_{0}, cols_{0}, rows_{0};
  std::vector<double> z_;
};

// The xy box EdgeAhead looks into for a foot at p.
std::pair<Eigen::Vector2d, Eigen::Vector2d> EdgeBox(const RobotModel& model, const GridGeometry& g,
                                                    const BodyPose2& pose, const Eigen::Vector2d& p,
                                                    const LegFeatureOptions& options) {
  const Eigen::Vector2d dir = pose.direction(), left = pose.left();
  const double half_extent = 0.5 * g.resolution_m * (std::abs(dir.x()) + std::abs(dir.y()));
  const Eigen::Vector2d far = p + (options.edge_range_m + half_extent) * dir;
  const Eigen::Vector2d side = (model.foot_radius_m + g.resolution_m) * left.cwiseAbs();
  return {p.cwiseMin(far) - side, p.cwiseMax(far) + side};
}

// Narrows [lo, hi] to the x with a x + b in [min, max] (all x when a is 0 and b is inside).
void Narrow(double a, double b, double min, double max, double* lo, double* hi) {
  if (std::abs(a) < 1e-12) {
    if (b < min || b > max) *hi = -kInf;
    return;
  }
  double x0 = (min - b) / a, x1 = (max - b) / a;
  if (x0 > x1) std::swap(x0, x1);
  *lo = std::max(*lo, x0);
  *hi = std::min(*hi, x1);
}

// EdgeDistanceAhead without validating the options. Per row of cells, only the cells whose
// centres can lie in the corridor are visited (the corridor's constraints are linear in x along
// a row); each is tested exactly.
double EdgeAhead(const RobotModel& model, const DenseHeights& heights, const BodyPose2& pose,
                 const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  const GridGeometry& g = heights.grid();
  const Eigen::Vector2d p = p_W_foot.head<2>(), dir = pose.direction(), left = pose.left();
  const double half_width = model.foot_radius_m;
  // Half the extent of a cell's square along D.
  const double half_extent = 0.5 * g.resolution_m * (std::abs(dir.x()) + std::abs(dir.y()));
  const auto [box_lo, box_hi] = EdgeBox(model, g, pose, p, options);
  const CellIndex lo = g.UncheckedCellAt(box_lo), hi = g.UncheckedCellAt(box_hi);
  const double slack = g.resolution_m;  // widen each row's interval; the exact test decides
  double best = options.edge_range_m;
  for (int j = std::max(0, lo.j); j <= std::min(g.rows - 1, hi.j); ++j) {
    const double dy = g.origin.y() + (j + 0.5) * g.resolution_m - p.y();
    // x of a cell centre in this row with |v . left| <= w and 0 < v . dir <= range + extent.
    double x_lo = -kInf, x_hi = kInf;
    Narrow(left.x(), dy * left.y(), -half_width, half_width, &x_lo, &x_hi);
    Narrow(dir.x(), dy * dir.y(), 0.0, options.edge_range_m + half_extent, &x_lo, &x_hi);
    if (!(x_lo <= x_hi)) continue;
    const int i_first = std::max(
        {0, lo.i,
         static_cast<int>(std::floor((p.x() + x_lo - slack - g.origin.x()) / g.resolution_m))});
    const int i_last = std::min(
        {g.cols - 1, hi.i,
         static_cast<int>(std::floor((p.x() + x_hi + slack - g.origin.x()) / g.resolution_m))});
    for (int i = i_first; i <= i_last; ++i) {
      const Eigen::Vector2d v = g.CellCenter(CellIndex{i, j}) - p;
      const double along = v.dot(dir);
      if (along <= 0.0 || std::abs(v.dot(left)) > half_width + 1e-9) continue;
      const double distance = std::max(0.0, along - half_extent);
      if (distance >= best) continue;
      const double h = heights.at(i, j);
      if (!std::isnan(h) && std::abs(h - p_W_foot.z()) > options.edge_step_m) best = distance;
    }
  }
  return best;
}

// One cell of the corridor of EdgeAhead relative to the foothold's cell, for a foothold at a
// cell centre: the same offsets for every cell of the grid.
struct CorridorCell {
  int di{0}, dj{0};
  double distance_m{0.0};  // EdgeAhead's distance to the cell
};

// The corridor of CorridorOffsets with the box of its offsets.
struct Corridor {
  std::vector<CorridorCell> cells;
  CellIndex lo{0, 0}, hi{0, 0};  // smallest and largest di, dj
};

// The corridor cells nearer than edge_range_m, nearest first, for a foothold at the centre of a
// cell of `g` (the cell-centre geometry is the same for every cell).
Corridor CorridorOffsets(const RobotModel& model, const GridGeometry& g, const BodyPose2& pose,
                         const LegFeatureOptions& options) {
  const Eigen::Vector2d dir = pose.direction(), left = pose.left();
  const double half_extent = 0.5 * g.resolution_m * (std::abs(dir.x()) + std::abs(dir.y()));
  const int reach =
      static_cast<int>(
          std::ceil((options.edge_range_m + half_extent + model.foot_radius_m) / g.resolution_m)) +
      1;
  std::vector<CorridorCell> out;
  for (int dj = -reach; dj <= reach; ++dj) {
    for (int di = -reach; di <= reach; ++di) {
      const Eigen::Vector2d v = g.resolution_m * Eigen::Vector2d(di, dj);
      const double along = v.dot(dir);
      if (along <= 0.0 || std::abs(v.dot(left)) > model.foot_radius_m + 1e-9) continue;
      const double distance = std::max(0.0, along - half_extent);
      if (distance < options.edge_range_m) out.push_back({di, dj, distance});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const CorridorCell& a, const CorridorCell& b) {
    return a.distance_m < b.distance_m;
  });
  Corridor corridor{std::move(out), {0, 0}, {0, 0}};
  for (const CorridorCell& c : corridor.cells) {
    corridor.lo = {std::min(corridor.lo.i, c.di), std::min(corridor.lo.j, c.dj)};
    corridor.hi = {std::max(corridor.hi.i, c.di), std::max(corridor.hi.j, c.dj)};
  }
  return corridor;
}

// The first q < n whose height w[offset[q]] differs from z by more than `step` (never a NaN
// height); n when there is none. Sixteen cells at a time are tested without a branch, then the
// block with the first edge cell by cell.
FOOTHOLD_SIMD_CLONES
std::size_t FirstEdge(const double* w, const std::ptrdiff_t* offset, std::size_t n, double z,
                      double step) {
  constexpr std::size_t kChunk = 16;
  std::size_t q = 0;
  for (; q + kChunk <= n; q += kChunk) {
    int edges = 0;
    for (std::size_t k = 0; k < kChunk; ++k) edges += std::abs(w[offset[q + k]] - z) > step;
    if (edges > 0) break;
  }
  for (; q < n; ++q) {
    if (std::abs(w[offset[q]] - z) > step) return q;  // false for NaN
  }
  return n;
}

// EdgeAhead of a foothold at the centre of `cell`: the nearest corridor cell that is an edge.
// `offsets` are the corridor cells' offsets in `heights` (dj * stride + di).
double EdgeAheadOfCell(const DenseHeights& heights, CellIndex cell, double z,
                       const Corridor& corridor, const std::vector<std::ptrdiff_t>& offsets,
                       const LegFeatureOptions& options) {
  if (const double* w = heights.Window(cell.i, cell.j, corridor.lo, corridor.hi)) {
    // Every cell in the box: no bounds checks.
    const std::size_t q = FirstEdge(w, offsets.data(), offsets.size(), z, options.edge_step_m);
    return q < offsets.size() ? corridor.cells[q].distance_m : options.edge_range_m;
  }
  for (const CorridorCell& o : corridor.cells) {
    const double h = heights.at(cell.i + o.di, cell.j + o.dj);
    if (!std::isnan(h) && std::abs(h - z) > options.edge_step_m) return o.distance_m;
  }
  return options.edge_range_m;
}

// EdgeAhead of one foot point on `map`.
double EdgeAhead(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                 const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  const auto [lo, hi] = EdgeBox(model, map.geometry(), pose, p_W_foot.head<2>(), options);
  return EdgeAhead(model, DenseHeights(map, lo, hi), pose, p_W_foot, options);
}

// The heights every EdgeAhead of `feet` needs.
DenseHeights EdgeHeights(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                         const std::vector<Eigen::Vector3d>& feet,
                         const LegFeatureOptions& options) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
  for (const Eigen::Vector3d& f : feet) {
    const auto [a, b] = EdgeBox(model, map.geometry(), pose, f.head<2>(), options);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  return DenseHeights(map, lo, hi);
}

// NextSupportTriangle without validating the options.
SupportTriangleFeature Triangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
                                const PerLeg<Eigen::Vector2d>& p_W_feet,
                                const Eigen::Vector2d& p_W_center,
                                const LegFeatureOptions& options) {
  const auto& seq = options.gait_sequence;
  const auto it = std::find(seq.begin(), seq.end(), leg);
  const Leg next = seq[static_cast<std::size_t>((it - seq.begin() + 1) % 4)];
  std::array<Eigen::Vector2d, 3> t{p_W_candidate, {}, {}};
  int n = 1;
  for (const Leg l : kAllLegs) {
    if (l != leg && l != next) t[n++] = p_W_feet[l];
  }
  FOOTHOLD_CHECK(n == 3, "support triangle needs two stance legs");
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  SupportTriangleFeature out;
  out.area_m2 = 0.5 * std::abs(cross(t[1] - t[0], t[2] - t[0]));
  double boundary2 = kInf;  // squared; the root of the smallest is the smallest root
  bool has_neg = false, has_pos = false;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = t[k];
    const Eigen::Vector2d& b = t[(k + 1) % 3];
    boundary2 = std::min(boundary2, PointSegmentSquaredDistance2(p_W_center, a, b));
    const double side = cross(b - a, p_W_center - a);
    has_neg = has_neg || side < 0.0;
    has_pos = has_pos || side > 0.0;
  }
  const bool inside = !(has_neg && has_pos) && out.area_m2 > 0.0;
  const double boundary = std::sqrt(boundary2);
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
  Require(non_negative(shank_unchecked_m), "shank_unchecked_m", shank_unchecked_m, "a number >= 0");
  Require(sample_step_m >= 0.001 && sample_step_m <= 1.0, "sample_step_m", sample_step_m,
          "in [0.001, 1] m");
  Require(in_range(max_clearance_m), "max_clearance_m", max_clearance_m, "in (0, 1] m");
  Require(non_negative(edge_step_m), "edge_step_m", edge_step_m, "a number >= 0");
  Require(in_range(edge_range_m), "edge_range_m", edge_range_m, "in (0, 1] m");
  Require(std::isfinite(unreachable_margin_deg) && unreachable_margin_deg < 0.0,
          "unreachable_margin_deg", unreachable_margin_deg, "a negative number");
  Require(lattice_stride >= 1 && lattice_stride <= kMaxLatticeStride, "lattice_stride",
          lattice_stride, "in [1, " + std::to_string(kMaxLatticeStride) + "]");
  Require(non_negative(lattice_max_dz_m), "lattice_max_dz_m", lattice_max_dz_m, "a number >= 0");
  Require(non_negative(lattice_max_clearance_spread_m), "lattice_max_clearance_spread_m",
          lattice_max_clearance_spread_m, "a number >= 0");
  Require(non_negative(lattice_max_margin_spread_deg), "lattice_max_margin_spread_deg",
          lattice_max_margin_spread_deg, "a number >= 0");
  PerLeg<bool> seen{};
  for (const Leg leg : gait_sequence) seen[leg] = true;
  if (!std::all_of(seen.begin(), seen.end(), [](bool b) { return b; })) {
    throw UsageError("leg feature option gait_sequence must name each of LF, RF, LB, RB once");
  }
}

LegHeightGrid::LegHeightGrid(const ElevationMap& map, double radius_m)
    : grid_(map.geometry()), radius_m_(radius_m) {
  Build(map, CellIndex{0, 0}, CellIndex{grid_.cols - 1, grid_.rows - 1});
}

LegHeightGrid::LegHeightGrid(const ElevationMap& map, double radius_m,
                             const Eigen::Vector2d& p_W_lo, const Eigen::Vector2d& p_W_hi)
    : grid_(map.geometry()), radius_m_(radius_m) {
  if (!(p_W_lo.x() <= p_W_hi.x() && p_W_lo.y() <= p_W_hi.y())) return;  // empty box
  const CellIndex lo = grid_.UncheckedCellAt(p_W_lo.cwiseMax(grid_.origin));
  const CellIndex hi = grid_.UncheckedCellAt(
      p_W_hi.cwiseMin(grid_.origin + grid_.resolution_m * Eigen::Vector2d(grid_.cols, grid_.rows)));
  Build(map, lo, hi);
}

void LegHeightGrid::Build(const ElevationMap& map, CellIndex lo, CellIndex hi) {
  inv_resolution_ = 1.0 / grid_.resolution_m;
  i0_ = std::max(0, lo.i);
  j0_ = std::max(0, lo.j);
  cols_ = std::max(0, std::min(grid_.cols - 1, hi.i) - i0_ + 1);
  rows_ = std::max(0, std::min(grid_.rows - 1, hi.j) - j0_ + 1);
  if (cols_ == 0 || rows_ == 0) {
    cols_ = rows_ = 0;
    return;
  }
  const CellDisk disk(radius_m_, grid_.resolution_m);
  const int reach = disk.reach();
  // The map's elevations over the box widened by the disk (-inf unmeasured or off the map),
  // then per row the highest of each run of 2w + 1 cells for every half-width w the disk has,
  // then per cell the highest of its rows' runs.
  const int wc = cols_ + 2 * reach, wr = rows_ + 2 * reach;
  std::vector<double> z(static_cast<std::size_t>(wc) * wr, -kInf);
  for (int j = 0; j < wr; ++j) {
    for (int i = 0; i < wc; ++i) {
      const CellIndex c{i0_ - reach + i, j0_ - reach + j};
      if (!grid_.Contains(c)) continue;
      const double h = map.ElevationLinear(grid_.Linear(c));
      if (!std::isnan(h)) z[static_cast<std::size_t>(j) * wc + i] = h;
    }
  }
  // The run of half-width w is that of w - 1 and the two cells w away (max is exact in any
  // order); every half-width up to the disk's reach.
  std::vector<std::vector<double>> run(static_cast<std::size_t>(reach) + 1);
  for (int w = 0; w <= reach; ++w) {
    std::vector<double>& r = run[static_cast<std::size_t>(w)];
    r.resize(static_cast<std::size_t>(cols_) * wr);
    for (int j = 0; j < wr; ++j) {
      const double* row = &z[static_cast<std::size_t>(j) * wc + reach];
      double* out = &r[static_cast<std::size_t>(j) * cols_];
      const double* prev = w == 0 ? row : &run[static_cast<std::size_t>(w - 1)][out - r.data()];
      for (int i = 0; i < cols_; ++i) out[i] = std::max({prev[i], row[i - w], row[i + w]});
    }
  }
  height_.assign(static_cast<std::size_t>(cols_) * rows_, kNaN);
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < cols_; ++i) {
      double m = -kInf;
      for (int dj = -reach; dj <= reach; ++dj) {
        const std::vector<double>& r = run[static_cast<std::size_t>(disk.half_width(dj))];
        m = std::max(m, r[static_cast<std::size_t>(j + reach + dj) * cols_ + i]);
      }
      if (m > -kInf) height_[static_cast<std::size_t>(j) * cols_ + i] = m;
      max_height_ = std::max(max_height_, m);
    }
  }
}

double LegClearanceRadius(const RobotModel& model) {
  double r = 0.0;
  for (const Leg leg : kAllLegs) {
    const IkResult stance = DefaultStanceIk(model, leg);
    if (!stance.ok()) continue;
    for (const LegCapsule& c : LegCapsulesInBody(model, leg, *stance.joints)) {
      if (c.body >= 2) r = std::max(r, c.radius_m);
    }
  }
  return r;
}

void MeasureLegClearance(const LegHeightGrid& grid, const std::vector<LegCapsule>& capsules,
                         const Eigen::Vector3d& p_W_sphere, double p_W_foot_z,
                         const LegFeatureOptions& options, double limit_m, LegClearance* out) {
  const double obstacle_z = p_W_foot_z + options.obstacle_above_foot_m;
  const double unchecked2 = options.shank_unchecked_m * options.shank_unchecked_m;
  // No obstacle anywhere under the leg: nothing below the limit (infinite limit: count them).
  if (std::isfinite(limit_m) && !(grid.max_height() > obstacle_z)) return;
  for (const LegCapsule& capsule : capsules) {
    if (capsule.body < 2) continue;  // the rod and hip links stay high
    const Eigen::Vector3d from = capsule.a_B, step = capsule.b_B - capsule.a_B;
    const int n = std::max(1, static_cast<int>(std::ceil(step.norm() / options.sample_step_m)));
    // Points above top can give no clearance below limit_m: z is linear along the capsule, so
    // only the parameters s in [s_lo, s_hi] need a look.
    const double top = grid.max_height() + capsule.radius_m + limit_m;
    int s_lo = 0, s_hi = n;
    if (std::isfinite(top) && step.z() != 0.0) {
      // Where z crosses top, kept within [-1, n + 1] before the conversion to int.
      const double t = std::clamp((top - from.z()) / step.z() * n, -1.0, n + 1.0);
      if (step.z() > 0.0) {
        s_hi = std::min(n, static_cast<int>(std::floor(t)) + 1);
      } else {
        s_lo = std::max(0, static_cast<int>(std::ceil(t)) - 1);
      }
    } else if (std::isfinite(top) && from.z() > top) {
      continue;
    }
    for (int s = s_lo; s <= s_hi; ++s) {
      const Eigen::Vector3d p = from + (static_cast<double>(s) / n) * step;
      if (capsule.body == 3 && (p - p_W_sphere).squaredNorm() < unchecked2) continue;
      ++out->points;
      const double h = grid.at(p.head<2>());
      if (std::isnan(h)) {
        ++out->unknown;
        continue;
      }
      if (h > obstacle_z)
        out->clearance_m = std::min(out->clearance_m, p.z() - capsule.radius_m - h);
    }
  }
}

double StanceClearance(const RobotModel& model, const ElevationMap& map, Leg leg,
                       const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_W_foot,
                       const LegFeatureOptions& options) {
  options.Validate();
  const std::vector<PoseFrame> poses = StancePoses(pose, body_z_W, options);
  const std::vector<LegCapsule> capsules =
      StanceCapsules(model, leg, poses, SolveStance(model, leg, poses, p_W_foot));
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
  GrowCapsuleBox(capsules, &lo, &hi);
  return ClearanceOfStance(model, GridFor(model, map, lo, hi), capsules, p_W_foot, options);
}

double ReachMargin(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W,
                   const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  options.Validate();
  const std::vector<PoseFrame> poses = StancePoses(pose, body_z_W, options);
  return MarginOfStance(model, leg, SolveStance(model, leg, poses, p_W_foot), options);
}

double EdgeDistanceAhead(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                         const Eigen::Vector3d& p_W_foot, const LegFeatureOptions& options) {
  options.Validate();
  return EdgeAhead(model, map, pose, p_W_foot, options);
}

SupportTriangleFeature NextSupportTriangle(Leg leg, const Eigen::Vector2d& p_W_candidate,
                                           const PerLeg<Eigen::Vector2d>& p_W_feet,
                                           const Eigen::Vector2d& p_W_center,
                                           const LegFeatureOptions& options) {
  options.Validate();
  return Triangle(leg, p_W_candidate, p_W_feet, p_W_center, options);
}

namespace {

// The stance features (clearance, margin, reachable) of foot points, exactly, sharing one grid.
class StanceFeatureSolver {
 public:
  StanceFeatureSolver(const RobotModel& model, const ElevationMap& map, Leg leg,
                      const BodyPose2& pose, double body_z_W, const LegFeatureOptions& options)
      : model_(model),
        map_(map),
        leg_(leg),
        options_(options),
        poses_(StancePoses(pose, body_z_W, options)) {}

  // Solves the stance of every point and measures them all on one grid over their capsules.
  void Solve(const std::vector<Eigen::Vector3d>& feet, std::vector<LegFeatures>* out) {
    std::vector<std::vector<IkResult>> stances;
    std::vector<std::vector<LegCapsule>> capsules;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
    stances.reserve(feet.size());
    capsules.reserve(feet.size());
    for (const Eigen::Vector3d& p : feet) {
      stances.push_back(SolveStance(model_, leg_, poses_, p));
      capsules.push_back(StanceCapsules(model_, leg_, poses_, stances.back()));
      GrowCapsuleBox(capsules.back(), &lo, &hi);
    }
    const LegHeightGrid grid = GridFor(model_, map_, lo, hi);
    for (std::size_t k = 0; k < feet.size(); ++k) {
      LegFeatures& f = (*out)[k];
      f.reachable = AllSolved(stances[k]);
      f.stance_clearance_m = ClearanceOfStance(model_, grid, capsules[k], feet[k], options_);
      f.reach_margin_deg = MarginOfStance(model_, leg_, stances[k], options_);
    }
  }

 private:
  const RobotModel& model_;
  const ElevationMap& map_;
  Leg leg_;
  const LegFeatureOptions& options_;
  std::vector<PoseFrame> poses_;
};

}  // namespace

std::vector<LegFeatures> ComputeLegFeatures(const RobotModel& model, const ElevationMap& map,
                                            Leg leg, const BodyPose2& pose, double body_z_W,
                                            const PerLeg<Eigen::Vector2d>& p_W_feet,
                                            const std::vector<Eigen::Vector3d>& candidates,
                                            const LegFeatureOptions& options) {
  options.Validate();
  std::vector<LegFeatures> out(candidates.size());
  StanceFeatureSolver(model, map, leg, pose, body_z_W, options).Solve(candidates, &out);
  const DenseHeights heights = EdgeHeights(model, map, pose, candidates, options);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    out[k].edge_distance_ahead_m = EdgeAhead(model, heights, pose, candidates[k], options);
    out[k].support = Triangle(leg, candidates[k].head<2>(), p_W_feet, pose.p_W_center, options);
  }
  return out;
}

namespace {

// The lattice of ComputeRegionLegFeatures: which candidates take their stance features from
// which lattice cells.
struct LatticePlan {
  std::vector<CellIndex> nodes;             // lattice cells to solve exactly
  std::vector<Eigen::Vector3d> node_feet;   // their foot points
  std::vector<std::array<int, 4>> corners;  // per candidate: node indices, or -1 = exact
  std::vector<Eigen::Vector2d> weights;     // per candidate: bilinear (u, v)
  std::vector<int> exact;                   // candidates solved exactly
};

LatticePlan PlanLattice(const ElevationMap& map, const std::vector<RegionLegCandidate>& candidates,
                        const LegFeatureOptions& options) {
  LatticePlan plan;
  const int s = options.lattice_stride;
  const GridGeometry& g = map.geometry();
  std::unordered_map<long long, int> node_of;  // linear cell index -> node
  auto node = [&](CellIndex c) -> int {
    const long long key = static_cast<long long>(c.j) * g.cols + c.i;
    const auto it = node_of.find(key);
    if (it != node_of.end()) return it->second;
    const int n = static_cast<int>(plan.nodes.size());
    plan.nodes.push_back(c);
    plan.node_feet.emplace_back(g.CellCenter(c).x(), g.CellCenter(c).y(), *map.elevation(c));
    node_of.emplace(key, n);
    return n;
  };
  auto floor_to = [s](int v) { return v >= 0 ? v / s * s : -((-v + s - 1) / s) * s; };
  plan.corners.resize(candidates.size(), {-1, -1, -1, -1});
  plan.weights.resize(candidates.size(), Eigen::Vector2d::Zero());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const CellIndex c = candidates[k].cell;
    const int i0 = floor_to(c.i), j0 = floor_to(c.j);
    const double z = candidates[k].p_W_foot.z();
    std::array<CellIndex, 4> corner{CellIndex{i0, j0}, CellIndex{i0 + s, j0}, CellIndex{i0, j0 + s},
                                    CellIndex{i0 + s, j0 + s}};
    const bool on_node = c.i == i0 && c.j == j0;
    bool ok = s > 1;
    for (int q = 0; ok && q < 4; ++q) {
      const CellIndex& n = corner[static_cast<std::size_t>(q)];
      const std::optional<double> h = g.Contains(n) ? map.elevation(n) : std::nullopt;
      ok = h && std::abs(*h - z) <= options.lattice_max_dz_m;
      if (on_node) break;  // only its own cell is used
    }
    if (!ok) {
      plan.exact.push_back(static_cast<int>(k));
      continue;
    }
    if (on_node) {
      plan.corners[k] = {node(c), -1, -1, -1};
      continue;
    }
    for (int q = 0; q < 4; ++q)
      plan.corners[k][static_cast<std::size_t>(q)] = node(corner[static_cast<std::size_t>(q)]);
    plan.weights[k] =
        Eigen::Vector2d(static_cast<double>(c.i - i0) / s, static_cast<double>(c.j - j0) / s);
  }
  return plan;
}

// The stance features of a candidate between four lattice cells (bilinear; reachable when all
// four are).
void Interpolate(const std::array<const LegFeatures*, 4>& n, const Eigen::Vector2d& uv,
                 LegFeatures* out) {
  const double u = uv.x(), v = uv.y();
  const std::array<double, 4> w{(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v};
  out->stance_clearance_m = 0.0;
  out->reach_margin_deg = 0.0;
  out->reachable = true;
  for (std::size_t q = 0; q < 4; ++q) {
    out->stance_clearance_m += w[q] * n[q]->stance_clearance_m;
    out->reach_margin_deg += w[q] * n[q]->reach_margin_deg;
    out->reachable = out->reachable && n[q]->reachable;
  }
}

// True when the four lattice cells agree closely enough to interpolate between them: all
// reachable, their clearances and margins within the lattice spreads.
bool CornersAgree(const std::array<const LegFeatures*, 4>& n, const LegFeatureOptions& options) {
  double c_lo = kInf, c_hi = -kInf, m_lo = kInf, m_hi = -kInf;
  for (const LegFeatures* f : n) {
    if (!f->reachable) return false;
    c_lo = std::min(c_lo, f->stance_clearance_m);
    c_hi = std::max(c_hi, f->stance_clearance_m);
    m_lo = std::min(m_lo, f->reach_margin_deg);
    m_hi = std::max(m_hi, f->reach_margin_deg);
  }
  return c_hi - c_lo <= options.lattice_max_clearance_spread_m &&
         m_hi - m_lo <= options.lattice_max_margin_spread_deg;
}

// The stance features of every candidate (ComputeRegionLegFeatures): 1. the lattice cells and
// the candidates the plan leaves off the lattice, exactly; 2. each other candidate bilinear
// between its four lattice cells when they agree (CornersAgree), else 3. exactly.
void InterpolateStanceFeatures(StanceFeatureSolver& solver, const ElevationMap& map,
                               const std::vector<RegionLegCandidate>& candidates,
                               const LegFeatureOptions& options, std::vector<LegFeatures>* out) {
  const LatticePlan plan = PlanLattice(map, candidates, options);
  std::vector<int> exact = plan.exact;
  std::vector<Eigen::Vector3d> feet = plan.node_feet;
  for (const int k : exact) feet.push_back(candidates[static_cast<std::size_t>(k)].p_W_foot);
  std::vector<LegFeatures> solved(feet.size());
  solver.Solve(feet, &solved);
  for (std::size_t e = 0; e < exact.size(); ++e) {
    (*out)[static_cast<std::size_t>(exact[e])] = solved[plan.nodes.size() + e];
  }
  std::vector<int> disagree;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::array<int, 4>& c = plan.corners[k];
    if (c[0] < 0) continue;  // solved exactly above
    if (c[1] < 0) {
      (*out)[k] = solved[static_cast<std::size_t>(c[0])];  // a lattice cell
      continue;
    }
    const std::array<const LegFeatures*, 4> n{
        &solved[static_cast<std::size_t>(c[0])], &solved[static_cast<std::size_t>(c[1])],
        &solved[static_cast<std::size_t>(c[2])], &solved[static_cast<std::size_t>(c[3])]};
    if (CornersAgree(n, options)) {
      Interpolate(n, plan.weights[k], &(*out)[k]);
    } else {
      disagree.push_back(static_cast<int>(k));
    }
  }
  if (disagree.empty()) return;
  std::vector<Eigen::Vector3d> more;
  for (const int k : disagree) more.push_back(candidates[static_cast<std::size_t>(k)].p_W_foot);
  std::vector<LegFeatures> more_solved(more.size());
  solver.Solve(more, &more_solved);
  for (std::size_t e = 0; e < disagree.size(); ++e) {
    (*out)[static_cast<std::size_t>(disagree[e])] = more_solved[e];
  }
}

// The edge and support features of every candidate, exactly (ComputeRegionLegFeatures).
void AddEdgeAndSupport(const RobotModel& model, const ElevationMap& map, Leg leg,
                       const BodyPose2& pose, const PerLeg<Eigen::Vector2d>& p_W_feet,
                       const std::vector<RegionLegCandidate>& candidates,
                       const LegFeatureOptions& options, std::vector<LegFeatures>* out) {
  const Corridor corridor = CorridorOffsets(model, map.geometry(), pose, options);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
  for (const RegionLegCandidate& c : candidates) {
    lo = lo.cwiseMin(c.p_W_foot.head<2>());
    hi = hi.cwiseMax(c.p_W_foot.head<2>());
  }
  // The candidates' box widened by the corridor's offsets and a cell of slack.
  const double res = map.resolution_m();
  const DenseHeights heights(map, lo + res * Eigen::Vector2d(corridor.lo.i - 1, corridor.lo.j - 1),
                             hi + res * Eigen::Vector2d(corridor.hi.i + 1, corridor.hi.j + 1));
  std::vector<std::ptrdiff_t> offsets;
  offsets.reserve(corridor.cells.size());
  for (const CorridorCell& o : corridor.cells) {
    offsets.push_back(static_cast<std::ptrdiff_t>(o.dj) * heights.stride() + o.di);
  }
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Eigen::Vector3d& p = candidates[k].p_W_foot;
    (*out)[k].edge_distance_ahead_m =
        EdgeAheadOfCell(heights, candidates[k].cell, p.z(), corridor, offsets, options);
    (*out)[k].support = Triangle(leg, p.head<2>(), p_W_feet, pose.p_W_center, options);
  }
}

}  // namespace

std::vector<LegFeatures> ComputeRegionLegFeatures(const RobotModel& model, const ElevationMap& map,
                                                  Leg leg, const BodyPose2& pose, double body_z_W,
                                                  const PerLeg<Eigen::Vector2d>& p_W_feet,
                                                  const std::vector<RegionLegCandidate>& candidates,
                                                  const LegFeatureOptions& options) {
  options.Validate();
  if (candidates.empty()) return {};
  StanceFeatureSolver solver(model, map, leg, pose, body_z_W, options);
  std::vector<LegFeatures> out(candidates.size());
  InterpolateStanceFeatures(solver, map, candidates, options, &out);
  AddEdgeAndSupport(model, map, leg, pose, p_W_feet, candidates, options, &out);
  return out;
}

}  // namespace foothold
