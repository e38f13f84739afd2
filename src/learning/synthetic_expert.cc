#include "foothold/learning/synthetic_expert.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/option_check.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/robot/leg_shapes.h"

namespace foothold {
namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "expert option";

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The footprint has no plane (fewer than 3 mapped cells, or all on a line): the expert cannot
// see the ground under the foot and judges it the worst on rules 2 and 4.
constexpr double kNoPlaneSlopeDeg = 90.0;
constexpr double kNoPlaneEdgeM = 1.0;

double Median(std::vector<double>& v) {
  FOOTHOLD_CHECK(!v.empty(), "median of nothing");
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

double TriangleArea(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
}

// One mapped cell of a candidate's footprint: its offset from the candidate's centre [m] and its
// height relative to the candidate's cell [m].
struct FootCell {
  double x, y, h;
};

// The least-squares plane z = p0 x + p1 y + p2 [m] through the cells `use` accepts, if they
// determine one.
template <typename Use>
std::optional<Eigen::Vector3d> FitPlane(const std::vector<FootCell>& cells, Use use) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (const FootCell& c : cells) {
    if (!use(c)) continue;
    const Eigen::Vector3d row(c.x, c.y, 1.0);
    ata += row * row.transpose();
    atb += row * c.h;
    ++n;
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (n < 3 || lu.rank() < 3) return std::nullopt;
  return lu.solve(atb);
}

// The surface the foot stands on (relative to the candidate's cell [m]): the plane through the
// cells within surface_band_m of the median height `z_median_m`, so that a step under part of
// the foot is an edge (rule 4), not a slope (rule 2). When those cells fix no plane (a very steep
// slope, a foot exactly on a step's rim), all cells are used; nullopt when even they fix none.
std::optional<Eigen::Vector3d> SupportingPlane(const std::vector<FootCell>& cells,
                                               double z_median_m, double surface_band_m) {
  std::optional<Eigen::Vector3d> plane = FitPlane(
      cells, [&](const FootCell& c) { return std::abs(c.h - z_median_m) <= surface_band_m; });
  if (!plane) plane = FitPlane(cells, [](const FootCell&) { return true; });
  return plane;
}

// Rule 2 (slope): the supporting plane's inclination [deg]; kNoPlaneSlopeDeg without a plane.
double SlopeDeg(const std::optional<Eigen::Vector3d>& plane) {
  if (!plane) return kNoPlaneSlopeDeg;
  return RadToDeg(std::atan(std::hypot(plane->x(), plane->y())));
}

// Rule 4 (edge): the range of the footprint's heights about the supporting plane [m];
// kNoPlaneEdgeM without a plane.
double EdgeM(const std::vector<FootCell>& cells, const std::optional<Eigen::Vector3d>& plane) {
  if (!plane) return kNoPlaneEdgeM;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const FootCell& c : cells) {
    const double r = c.h - (plane->x() * c.x + plane->y() * c.y + plane->z());
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return hi - lo;
}

// Rule 6 (distance): the length of the candidate's offset `v_W` from the default foothold [m].
double DistanceM(const Eigen::Vector2d& v_W) {
  return v_W.norm();
}

// Rule 7 (front): the x of the candidate's offset `v_W` from the default foothold in the frame
// O_d, along the group's direction D [m].
double FrontM(const TrainingGroup& group, const Eigen::Vector2d& v_W) {
  return v_W.dot(group.pose.direction());
}

// Rule 8 (support triangle): the area of the triangle the candidate at `p_W` supports next
// [m^2], the one options.triangle names.
double SupportTriangleAreaM2(const TrainingGroup& group, const Eigen::Vector2d& p_W,
                             const ExpertOptions& options) {
  const Leg leg = group.leg;
  std::vector<Leg> others;
  for (const Leg other : kAllLegs) {
    if (other != leg) others.push_back(other);
  }
  auto foot = [&](Leg l) { return group.p_W_feet[l]; };
  if (options.triangle == SupportTriangleMode::kNextSwing) {
    const auto& seq = options.gait_sequence;
    const auto it = std::find(seq.begin(), seq.end(), leg);
    const Leg next = seq[static_cast<std::size_t>((it - seq.begin() + 1) % 4)];
    std::vector<Leg> stance;
    for (const Leg l : others) {
      if (l != next) stance.push_back(l);
    }
    FOOTHOLD_CHECK(stance.size() == 2, "support triangle needs two stance legs");
    return TriangleArea(p_W, foot(stance[0]), foot(stance[1]));
  }
  return std::min({TriangleArea(p_W, foot(others[0]), foot(others[1])),
                   TriangleArea(p_W, foot(others[0]), foot(others[2])),
                   TriangleArea(p_W, foot(others[1]), foot(others[2]))});
}

// The scores of the eight rules of a measured candidate, lower is better, in priority order (each
// in its measure's unit). Rule 1 rewards a shallow pit only: a bump or a plane scores 0 like a pit
// deeper than shallow_pit_max_m (which rule 5 judges); a convex surface is left to rules 2 and 4.
std::array<double, kExpertRuleCount> RuleScores(const CandidateAssessment& a,
                                                double shallow_pit_max_m) {
  const double pit_score =
      (a.pit_depth_m > 0.0 && a.pit_depth_m <= shallow_pit_max_m) ? -a.pit_depth_m : 0.0;
  return {pit_score, a.slope_deg,  a.collision_m, a.edge_m,
          a.stick_m, a.distance_m, -a.forward_m,  -a.triangle_area_m2};
}

}  // namespace

// The mapped cells under one candidate and their median height.
struct SyntheticExpert::Footprint {
  std::vector<FootCell> cells;
  double z_median_W{0.0};  // median height of `cells` [m]
};

std::string_view ExpertRuleName(ExpertRule rule) {
  const std::optional<std::string_view> name = EnumName(kExpertRuleNames, rule);
  FOOTHOLD_CHECK(name, "unknown expert rule " << static_cast<int>(rule));
  return *name;
}

std::string_view SupportTriangleModeName(SupportTriangleMode mode) {
  const std::optional<std::string_view> name = EnumName(kSupportTriangleModeNames, mode);
  FOOTHOLD_CHECK(name, "unknown support triangle mode " << static_cast<int>(mode));
  return *name;
}

SupportTriangleMode ParseSupportTriangleMode(std::string_view text, std::string_view what) {
  if (const auto mode = ParseEnum(kSupportTriangleModeNames, text)) return *mode;
  throw InputError(std::string(what) + ": unknown support triangle '" + std::string(text) +
                   "' (expected " + JoinEnumNames(kSupportTriangleModeNames) + ")");
}

void ExpertOptions::Validate() const {
  if (!std::isfinite(surround_factor) || surround_factor <= 1.0) {
    std::ostringstream out;
    out << "expert option surround_factor must be a finite number > 1, got " << surround_factor;
    throw UsageError(out.str());
  }
  RequirePositive(shallow_pit_max_m, kOwner, "shallow_pit_max_m");
  RequireNonNegative(pit_tolerance_m, kOwner, "pit_tolerance_m");
  RequireNonNegative(surface_band_m, kOwner, "surface_band_m");
  RequireNonNegative(slope_tolerance_deg, kOwner, "slope_tolerance_deg");
  RequireNonNegative(leg_clearance_m, kOwner, "leg_clearance_m");
  RequireNonNegative(leg_obstacle_above_foot_m, kOwner, "leg_obstacle_above_foot_m");
  RequireNonNegative(shank_unchecked_m, kOwner, "shank_unchecked_m");
  RequireNonNegative(stance_travel_m, kOwner, "stance_travel_m");
  if (stance_samples < 1 || stance_samples > 100) {
    std::ostringstream out;
    out << "expert option stance_samples must be in [1, 100], got " << stance_samples;
    throw UsageError(out.str());
  }
  RequirePositive(leg_sample_step_m, kOwner, "leg_sample_step_m");
  RequireNonNegative(collision_tolerance_m, kOwner, "collision_tolerance_m");
  RequireNonNegative(edge_tolerance_m, kOwner, "edge_tolerance_m");
  RequirePositive(stick_gap_m, kOwner, "stick_gap_m");
  RequireNonNegative(stick_tolerance_m, kOwner, "stick_tolerance_m");
  RequireNonNegative(distance_tolerance_m, kOwner, "distance_tolerance_m");
  RequireNonNegative(forward_tolerance_m, kOwner, "forward_tolerance_m");
  RequireNonNegative(triangle_tolerance_m2, kOwner, "triangle_tolerance_m2");
  PerLeg<bool> seen{};
  for (const Leg leg : gait_sequence) seen[leg] = true;
  if (!std::all_of(seen.begin(), seen.end(), [](bool b) { return b; })) {
    throw UsageError("expert option gait_sequence must name each of LF, RF, LB, RB once");
  }
}

std::array<double, kExpertRuleCount> ExpertOptions::Tolerances() const {
  return {pit_tolerance_m,   slope_tolerance_deg,  collision_tolerance_m, edge_tolerance_m,
          stick_tolerance_m, distance_tolerance_m, forward_tolerance_m,   triangle_tolerance_m2};
}

SyntheticExpert::SyntheticExpert(const RobotModel& model, const ElevationMap& map,
                                 const ExpertOptions& options)
    : model_(model), map_(map), options_(options) {
  options_.Validate();
  foot_radius_m_ = model.foot_radius_m;
  if (!std::isfinite(foot_radius_m_) || foot_radius_m_ <= 0.0) {
    std::ostringstream out;
    out << "robot model foot_radius must be > 0 for the expert, got " << model.foot_radius_m;
    throw InputError(out.str());
  }
  const GridGeometry& grid = map.geometry();
  const double res = grid.resolution_m;

  // The foot's neighbourhood as cell offsets (centre distances, docs/FEATURES.md, "Validity"'s
  // tolerance).
  const double r_f = foot_radius_m_;
  footprint_ = CellDisk(r_f, res).offsets();
  auto outside_footprint = [&](const CellOffset& o) {
    return std::hypot(o.di * res, o.dj * res) > r_f + CellDisk::kToleranceM;
  };
  const CellDisk surround_disk(options_.surround_factor * r_f, res);
  for (const CellOffset& o : surround_disk.offsets()) {
    if (!outside_footprint(o)) continue;
    // World-fixed sectors of 45 deg centred on +x, +x+y, ...
    const double angle = std::atan2(static_cast<double>(o.dj), static_cast<double>(o.di));
    int sector = static_cast<int>(std::floor(angle / (std::numbers::pi / 4.0) + 0.5));
    sector = ((sector % 8) + 8) % 8;
    surround_.push_back({o, sector});
  }
  const CellDisk stick_disk(r_f + options_.stick_gap_m, res);
  for (const CellOffset& o : stick_disk.offsets()) {
    if (outside_footprint(o)) stick_ring_.push_back(o);
  }

  // Elevations, and the highest mapped cell within the leg's largest radius of each cell (rule 3).
  elevation_W_.assign(grid.cell_count(), kNaN);
  for (int j = 0; j < grid.rows; ++j) {
    for (int i = 0; i < grid.cols; ++i) {
      if (const auto z = map.elevation({i, j})) elevation_W_[grid.Linear({i, j})] = *z;
    }
  }
  leg_height_.emplace(map, LegClearanceRadius(model));
  for (const Leg leg : kAllLegs) {
    default_stance_[leg] = DefaultStanceIk(model, leg).joints;
  }
}

CandidateAssessment SyntheticExpert::Assess(const TrainingGroup& group, int k) const {
  FOOTHOLD_CHECK(k >= 0 && k < kGroupSize, "candidate index " << k);
  return AssessCell(group, group.cells[static_cast<std::size_t>(k)]);
}

double SyntheticExpert::HeightAt(CellIndex cell, const CellOffset& o) const {
  const GridGeometry& grid = map_.geometry();
  const CellIndex c{cell.i + o.di, cell.j + o.dj};
  return grid.Contains(c) ? elevation_W_[grid.Linear(c)] : kNaN;
}

SyntheticExpert::Footprint SyntheticExpert::MeasureFootprint(CellIndex cell,
                                                             double z_cell_W) const {
  const double res = map_.geometry().resolution_m;
  Footprint foot;
  foot.cells.reserve(footprint_.size());
  std::vector<double> heights;
  heights.reserve(footprint_.size());
  for (const CellOffset& o : footprint_) {
    const double h = HeightAt(cell, o);
    if (std::isnan(h)) continue;
    foot.cells.push_back({o.di * res, o.dj * res, h - z_cell_W});  // local: well scaled
    heights.push_back(h);
  }
  foot.z_median_W = Median(heights);  // non-empty: the cell itself is mapped
  return foot;
}

double SyntheticExpert::ShallowPitDepthM(CellIndex cell, double z_foot_W) const {
  std::array<double, 8> sector_sum{};
  std::array<int, 8> sector_count{};
  for (const RingCell& rc : surround_) {
    const double h = HeightAt(cell, rc.offset);
    if (std::isnan(h)) continue;
    sector_sum[static_cast<std::size_t>(rc.sector)] += h;
    ++sector_count[static_cast<std::size_t>(rc.sector)];
  }
  double pit = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < sector_sum.size(); ++k) {
    if (sector_count[k] > 0) pit = std::min(pit, sector_sum[k] / sector_count[k] - z_foot_W);
  }
  return std::isfinite(pit) ? pit : 0.0;
}

void SyntheticExpert::JudgeLegCollision(const TrainingGroup& group, CandidateAssessment* a) const {
  const Eigen::Vector3d p_W_foot(a->p_W.x(), a->p_W.y(), a->foot_z_W);
  const IkResult ik = LegIkWorld(model_, group.leg, group.pose, group.body_z_W, p_W_foot,
                                 default_stance_[group.leg]);
  a->reachable = ik.ok();
  if (!a->reachable) {
    a->collision_m = kUnreachableCollisionM;
    return;
  }
  a->joints = ik.joints;
  const LegClearance clearance =
      ClearanceOverStance(group, p_W_foot, ik, &a->leg_poses_unreachable);
  a->leg_points += clearance.points;
  a->leg_points_unknown += clearance.unknown;
  a->collision_m = std::max(0.0, options_.leg_clearance_m - clearance.clearance_m);
}

LegClearance SyntheticExpert::ClearanceOverStance(const TrainingGroup& group,
                                                  const Eigen::Vector3d& p_W_foot,
                                                  const IkResult& ik,
                                                  int* poses_unreachable) const {
  const Leg leg = group.leg;
  const Eigen::Vector3d sphere_W = p_W_foot + Eigen::Vector3d(0.0, 0.0, model_.foot_radius_m);
  LegFeatureOptions measure;
  measure.obstacle_above_foot_m = options_.leg_obstacle_above_foot_m;
  measure.shank_unchecked_m = options_.shank_unchecked_m;
  measure.sample_step_m = options_.leg_sample_step_m;
  LegClearance clearance;
  // The stance poses, from touchdown (body behind the group's pose) to lift-off; the IK of
  // each starts from the previous solution so the knee keeps its branch.
  std::optional<JointAngles> reference = default_stance_[leg];
  for (const CheckPose& cp : StanceCheckPoses(group.pose, group.body_z_W, options_.stance_travel_m,
                                              options_.stance_samples)) {
    const IkResult ik_k = cp.pose.p_W_center == group.pose.p_W_center
                              ? ik
                              : LegIkWorld(model_, leg, cp.pose, cp.body_z_W, p_W_foot, reference);
    if (!ik_k.ok()) {
      ++*poses_unreachable;
      continue;
    }
    reference = ik_k.joints;
    MeasureLegClearance(
        *leg_height_, LegCapsulesInWorld(model_, leg, cp.pose, cp.body_z_W, *ik_k.joints), sphere_W,
        p_W_foot.z(), measure, std::numeric_limits<double>::infinity(), &clearance);
  }
  return clearance;
}

double SyntheticExpert::StickM(CellIndex cell, double z_foot_W) const {
  double rise = 0.0;
  for (const CellOffset& o : stick_ring_) {
    const double h = HeightAt(cell, o);
    if (!std::isnan(h)) rise = std::max(rise, h - z_foot_W);
  }
  return std::max(0.0, rise - foot_radius_m_);
}

CandidateAssessment SyntheticExpert::AssessCell(const TrainingGroup& group, CellIndex cell) const {
  const GridGeometry& grid = map_.geometry();
  FOOTHOLD_CHECK(grid.Contains(cell), "cell (" << cell.i << ", " << cell.j << ") off the map");
  const double z_cell = elevation_W_[grid.Linear(cell)];
  FOOTHOLD_CHECK(!std::isnan(z_cell), "cell (" << cell.i << ", " << cell.j << ") is not mapped");
  CandidateAssessment a;
  a.cell = cell;
  a.p_W = grid.CellCenter(cell);
  a.foot_z_W = z_cell;
  const Footprint foot = MeasureFootprint(cell, z_cell);
  a.footprint_cells = static_cast<int>(foot.cells.size());
  const std::optional<Eigen::Vector3d> plane =
      SupportingPlane(foot.cells, foot.z_median_W - z_cell, options_.surface_band_m);
  a.slope_deg = SlopeDeg(plane);
  a.edge_m = EdgeM(foot.cells, plane);
  a.pit_depth_m = ShallowPitDepthM(cell, foot.z_median_W);
  a.stick_m = StickM(cell, foot.z_median_W);
  JudgeLegCollision(group, &a);
  const Eigen::Vector2d v_W = a.p_W - group.p_W_default;  // from the default foothold [m]
  a.forward_m = FrontM(group, v_W);
  a.lateral_m = v_W.dot(group.pose.left());
  a.distance_m = DistanceM(v_W);
  a.triangle_area_m2 = SupportTriangleAreaM2(group, a.p_W, options_);
  a.scores = RuleScores(a, options_.shallow_pit_max_m);
  return a;
}

PairDecision SyntheticExpert::Compare(const CandidateAssessment& a,
                                      const CandidateAssessment& b) const {
  PairDecision d;
  d.a = 0;
  d.b = 1;
  const auto tol = options_.Tolerances();
  for (int r = 0; r < kExpertRuleCount; ++r) {
    const double diff =
        a.scores[static_cast<std::size_t>(r)] - b.scores[static_cast<std::size_t>(r)];
    if (diff != 0.0 && std::abs(diff) >= tol[static_cast<std::size_t>(r)]) {
      d.preference = diff < 0.0 ? -1 : 1;
      d.rule = static_cast<ExpertRule>(r);
      return d;
    }
  }
  return d;
}

ExpertJudgement SyntheticExpert::Judge(const TrainingGroup& group) const {
  ExpertJudgement j;
  for (int k = 0; k < kGroupSize; ++k) j.candidates[static_cast<std::size_t>(k)] = Assess(group, k);
  std::size_t p = 0;
  for (int a = 0; a < kGroupSize; ++a) {
    for (int b = a + 1; b < kGroupSize; ++b) {
      PairDecision d = Compare(j.candidates[static_cast<std::size_t>(a)],
                               j.candidates[static_cast<std::size_t>(b)]);
      d.a = a;
      d.b = b;
      j.pairs[p++] = d;
    }
  }
  std::array<std::array<double, kExpertRuleCount>, kGroupSize> scores;
  for (std::size_t k = 0; k < scores.size(); ++k) scores[k] = j.candidates[k].scores;
  j.order = internal::OrderFromPairs(j.pairs, scores, &j.conflicts);
  return j;
}

namespace internal {

std::array<int, kGroupSize> OrderFromPairs(
    const std::array<PairDecision, 6>& pairs,
    const std::array<std::array<double, kExpertRuleCount>, kGroupSize>& scores, int* conflicts) {
  // With four candidates all 24 permutations are scored (a Kemeny ranking of the pairwise
  // judgements).
  std::array<int, kGroupSize> perm{0, 1, 2, 3};
  std::array<int, kGroupSize> best_order = perm;
  int best_conflicts = std::numeric_limits<int>::max();
  int best_secondary = std::numeric_limits<int>::max();
  do {
    std::array<int, kGroupSize> pos{};
    for (std::size_t k = 0; k < perm.size(); ++k)
      pos[static_cast<std::size_t>(perm[k])] = static_cast<int>(k);
    int reversed = 0, secondary = 0;
    for (const PairDecision& d : pairs) {
      const auto a = static_cast<std::size_t>(d.a), b = static_cast<std::size_t>(d.b);
      const bool a_first = pos[a] < pos[b];
      if (d.preference != 0 && a_first != (d.preference < 0)) ++reversed;
      const bool a_lex = std::lexicographical_compare(scores[a].begin(), scores[a].end(),
                                                      scores[b].begin(), scores[b].end());
      const bool b_lex = std::lexicographical_compare(scores[b].begin(), scores[b].end(),
                                                      scores[a].begin(), scores[a].end());
      if ((a_lex && !a_first) || (b_lex && a_first)) ++secondary;
    }
    if (reversed < best_conflicts || (reversed == best_conflicts && secondary < best_secondary)) {
      best_conflicts = reversed;
      best_secondary = secondary;
      best_order = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  if (conflicts != nullptr) *conflicts = best_conflicts;
  return best_order;
}

}  // namespace internal

int ApplyOrderNoise(std::array<int, kGroupSize>& order, double p, DeterministicRandom& rng) {
  FOOTHOLD_CHECK(p >= 0.0 && p <= 1.0, "noise probability " << p << " outside [0, 1]");
  int swaps = 0;
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    // One draw per position whatever p is, so the stream does not depend on the outcome.
    if (rng.Uniform01() < p) {
      std::swap(order[k], order[k + 1]);
      ++swaps;
    }
  }
  return swaps;
}

}  // namespace foothold
