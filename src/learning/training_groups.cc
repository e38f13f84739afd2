#include "foothold/learning/training_groups.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/planning/leg_features.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

// TrainingGroup::leg_features of `group`'s candidates.
void AddLegFeatures(const RobotModel& model, const ElevationMap& map,
                    const LegFeatureOptions& options, TrainingGroup* group) {
  std::vector<Eigen::Vector3d> feet;
  for (const CellIndex c : group->cells) {
    const Eigen::Vector2d p = map.geometry().CellCenter(c);
    feet.emplace_back(p.x(), p.y(), map.GroundElevationLinear(map.geometry().Linear(c)));
  }
  const std::vector<LegFeatures> f = ComputeLegFeatures(
      model, map, group->leg, group->pose, group->body_z_W, group->p_W_feet, feet, options);
  std::copy(f.begin(), f.end(), group->leg_features.begin());
}

// Why a cell cannot be drawn, or kDrawable.
enum class CellStatus { kDrawable, kOffMap, kInvalid, kCurvature, kUnreachable };

CellStatus ClassifyCell(const RobotModel& model, const ElevationMap& map,
                        const FeatureMap& features, const BodyPose2& pose, double body_z_W, Leg leg,
                        const Eigen::Vector2d& p_W_default, CellIndex cell,
                        const TrainingGroupOptions& options, FeatureVector* xi_out) {
  if (!map.geometry().Contains(cell)) return CellStatus::kOffMap;
  const auto xi = ComputeFeatureVector(map, features, cell, p_W_default, pose.heading_rad);
  if (!xi) return CellStatus::kInvalid;
  if (options.pool == CandidatePool::kSelectable) {
    // The exclusions of the selection, by its own functions: the terrain's (TerrainVerdict),
    // then Table 2's reachability.
    switch (TerrainVerdict(model, map, cell, xi, options.selection)) {
      case CellVerdict::kCandidate: break;
      case CellVerdict::kInvalid:
      case CellVerdict::kFilled: return CellStatus::kInvalid;
      default: return CellStatus::kCurvature;
    }
    const Eigen::Vector2d p = map.geometry().CellCenter(cell);
    const Eigen::Vector3d foot(p.x(), p.y(), *map.ground_elevation(cell));
    if (!LegIkWorld(model, leg, pose, body_z_W, foot).ok()) return CellStatus::kUnreachable;
  } else if (map.source(cell) == CellSource::kFilled) {
    return CellStatus::kInvalid;  // nothing measured there: never a candidate to order
  }
  *xi_out = *xi;
  return CellStatus::kDrawable;
}

void RequireFeatureMapMatches(const FeatureMap& features, const ElevationMap& map,
                              const SelectionOptions& selection) {
  const GridGeometry& a = features.geometry();
  const GridGeometry& b = map.geometry();
  FOOTHOLD_CHECK(a.cols == b.cols && a.rows == b.rows && a.resolution_m == b.resolution_m &&
                     a.origin == b.origin,
                 "feature map grid differs from the elevation map");
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    FOOTHOLD_CHECK(features.radius_m(k) == selection.features.radii_m[static_cast<std::size_t>(k)],
                   "feature map radius "
                       << k << " is " << features.radius_m(k) << " m, the options ask for "
                       << selection.features.radii_m[static_cast<std::size_t>(k)]);
  }
}

std::string PoseText(const BodyPose2& pose) {
  std::ostringstream out;
  out << "(" << pose.p_W_center.x() << ", " << pose.p_W_center.y() << ") m, heading "
      << RadToDeg(pose.heading_rad) << " deg";
  return out.str();
}

}  // namespace

std::string_view CandidatePoolName(CandidatePool pool) {
  const std::optional<std::string_view> name = EnumName(kCandidatePoolNames, pool);
  FOOTHOLD_CHECK(name, "unknown candidate pool " << static_cast<int>(pool));
  return *name;
}

CandidatePool ParseCandidatePool(std::string_view text, std::string_view what) {
  if (const std::optional<CandidatePool> pool = ParseEnum(kCandidatePoolNames, text)) return *pool;
  throw InputError(std::string(what) + ": unknown candidate pool '" + std::string(text) +
                   "' (expected " + JoinEnumNames(kCandidatePoolNames) + ")");
}

void TrainingGroupOptions::Validate() const {
  if (groups_per_leg < 1) {
    throw UsageError("training option groups_per_leg must be at least 1, got " +
                     std::to_string(groups_per_leg));
  }
  if (!std::isfinite(heading_min_deg) || !std::isfinite(heading_max_deg) ||
      heading_min_deg > heading_max_deg || heading_max_deg - heading_min_deg > 360.0) {
    std::ostringstream out;
    out << "training option heading range must be finite with min <= max and at most 360 deg "
           "wide, got ["
        << heading_min_deg << ", " << heading_max_deg << "]";
    throw UsageError(out.str());
  }
  selection.Validate();
  if (selection.mode != SelectionMode::kRect) {
    throw UsageError(
        "training option selection.mode must be rect: Section 5.1 draws candidates "
        "around the default foothold");
  }
  if (!(min_trunk_mapped_fraction >= 0.0 && min_trunk_mapped_fraction <= 1.0)) {
    std::ostringstream out;
    out << "training option min_trunk_mapped_fraction must lie in [0, 1], got "
        << min_trunk_mapped_fraction;
    throw UsageError(out.str());
  }
  if (max_draws_per_pose < 1) {
    throw UsageError("training option max_draws_per_pose must be at least 1, got " +
                     std::to_string(max_draws_per_pose));
  }
}

namespace internal {

bool RobotInsideGrid(const RobotModel& model, const GridGeometry& grid, const BodyPose2& pose,
                     const SelectionOptions& selection) {
  const Eigen::Vector2d d = pose.direction();
  const Eigen::Vector2d l = pose.left();
  // Trunk and rectangles are convex: inside the (convex) grid when their corners are.
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      if (!grid.CellAt(pose.p_W_center + sx * model.a * d + sy * model.b * l)) return false;
    }
  }
  for (const Leg leg : kAllLegs) {
    for (const Eigen::Vector2d& corner :
         CandidateRectangle(DefaultFoothold(model, pose, leg), pose.heading_rad, selection)) {
      if (!grid.CellAt(corner)) return false;
    }
  }
  return true;
}

double TrunkMappedFraction(const RobotModel& model, const ElevationMap& map,
                           const BodyPose2& pose) {
  const Eigen::Vector2d d = pose.direction();
  const Eigen::Vector2d l = pose.left();
  const double res = map.resolution_m();
  std::size_t mapped = 0, total = 0;
  // The samples of BodyHeightOverMap: the trunk footprint on the grid's spacing.
  for (double x = -model.a; x <= model.a + 1e-12; x += res) {
    for (double y = -model.b; y <= model.b + 1e-12; y += res) {
      ++total;
      if (map.ElevationAt(pose.p_W_center + x * d + y * l)) ++mapped;
    }
  }
  return total == 0 ? 0.0 : static_cast<double>(mapped) / static_cast<double>(total);
}

}  // namespace internal

namespace {

[[noreturn]] void ThrowMapCannotHostTheRobot(const GridGeometry& grid,
                                             const TrainingGroupOptions& options,
                                             const TrainingGroupStats& stats) {
  std::ostringstream out_msg;
  out_msg << "the map (" << grid.cols * grid.resolution_m << " m x "
          << grid.rows * grid.resolution_m << " m) cannot host the robot: only " << stats.poses_kept
          << " of " << options.groups_per_leg
          << " poses had the whole robot over mapped ground with 4 "
          << CandidatePoolName(options.pool) << " candidates per leg after " << stats.poses_drawn
          << " random draws (" << stats.rejected_off_map << " off the map, "
          << stats.rejected_unmapped << " over unmapped ground, " << stats.rejected_candidates
          << " short of candidates)";
  throw InputError(out_msg.str());
}

// A uniformly random body centre over the grid and heading in the options' range.
BodyPose2 DrawPose(const GridGeometry& grid, const TrainingGroupOptions& options,
                   DeterministicRandom& rng) {
  const double x0 = grid.origin.x(), y0 = grid.origin.y();
  const double x1 = x0 + grid.cols * grid.resolution_m, y1 = y0 + grid.rows * grid.resolution_m;
  BodyPose2 pose;
  pose.p_W_center = Eigen::Vector2d(rng.Uniform(x0, x1), rng.Uniform(y0, y1));
  pose.heading_rad = DegToRad(rng.Uniform(options.heading_min_deg, options.heading_max_deg));
  return pose;
}

// Whether the robot at `pose` lies inside the grid with enough mapped ground under its trunk;
// counts the rejection in `stats` when not.
bool RobotOverMappedGround(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                           const TrainingGroupOptions& options, TrainingGroupStats& stats) {
  if (!internal::RobotInsideGrid(model, map.geometry(), pose, options.selection)) {
    ++stats.rejected_off_map;
    return false;
  }
  // BodyHeightOverMap needs at least one mapped cell, whatever the fraction asked for.
  const double mapped = internal::TrunkMappedFraction(model, map, pose);
  if (mapped < options.min_trunk_mapped_fraction || mapped == 0.0) {
    ++stats.rejected_unmapped;
    return false;
  }
  return true;
}

// Draws the four candidates of `group` (its leg, pose and default foothold set) from the cells of
// its candidate rectangle; counts the cells found not drawable in `stats`. Whether it found four.
bool DrawCandidates(const RobotModel& model, const ElevationMap& map, const FeatureMap& features,
                    const TrainingGroupOptions& options, DeterministicRandom& rng,
                    TrainingGroupStats& stats, TrainingGroup& group) {
  const GridGeometry& grid = map.geometry();
  const BodyPose2& pose = group.pose;
  std::vector<CellIndex> cells =
      CandidateRegionCells(grid, group.p_W_default, pose.heading_rad, options.selection);
  // A partial Fisher-Yates shuffle visits the cells in uniformly random order; the first 4
  // drawable ones are a uniform draw without replacement from the drawable cells.
  int taken = 0;
  const std::size_t n = cells.size();
  for (std::size_t i = 0; i < n && taken < kGroupSize; ++i) {
    const std::size_t j = i + rng.UniformIndex(n - i);
    std::swap(cells[i], cells[j]);
    FeatureVector xi;
    switch (ClassifyCell(model, map, features, pose, group.body_z_W, group.leg, group.p_W_default,
                         cells[i], options, &xi)) {
      case CellStatus::kDrawable: {
        const auto k = static_cast<std::size_t>(taken++);
        group.cells[k] = cells[i];
        group.p_W_candidates[k] = grid.CellCenter(cells[i]);
        group.features[k] = xi;
        break;
      }
      case CellStatus::kOffMap:  // RobotInsideGrid put the whole rectangle on the grid
        FOOTHOLD_CHECK(false,
                       "rectangle cell (" << cells[i].i << ", " << cells[i].j << ") off the grid");
        break;
      case CellStatus::kInvalid: ++stats.cells_invalid; break;
      case CellStatus::kCurvature: ++stats.cells_curvature; break;
      case CellStatus::kUnreachable: ++stats.cells_unreachable; break;
    }
  }
  return taken >= kGroupSize;
}

// The groups of the four legs at `pose`, leg after leg; false as soon as a leg has fewer than
// four drawable candidates.
bool DrawPoseGroups(const RobotModel& model, const ElevationMap& map, const FeatureMap& features,
                    const BodyPose2& pose, const TrainingGroupOptions& options,
                    DeterministicRandom& rng, TrainingGroupStats& stats,
                    PerLeg<TrainingGroup>& pose_groups) {
  const double body_z_W = BodyHeightOverMap(model, map, pose);
  const PerLeg<Eigen::Vector2d> feet = DefaultFootholds(model, pose);
  for (const Leg leg : kAllLegs) {
    TrainingGroup& group = pose_groups[leg];
    group.leg = leg;
    group.pose = pose;
    group.body_z_W = body_z_W;
    group.p_W_default = feet[leg];
    group.p_W_feet = feet;
    if (!DrawCandidates(model, map, features, options, rng, stats, group)) return false;
  }
  return true;
}

}  // namespace

TrainingGroupSet GenerateTrainingGroups(const RobotModel& model, const ElevationMap& map,
                                        const TrainingGroupOptions& options,
                                        const FeatureMap* features) {
  options.Validate();
  FeatureMap computed;
  if (features == nullptr) {
    computed = ComputeFeatureMapFast(map, options.selection.features);
    features = &computed;
  } else {
    RequireFeatureMapMatches(*features, map, options.selection);
  }
  TrainingGroupSet out;
  TrainingGroupStats& stats = out.stats;
  out.groups.reserve(static_cast<std::size_t>(options.groups_per_leg) * 4);
  DeterministicRandom rng(options.seed);
  ProgressCounter progress(options.progress, "drawing poses",
                           static_cast<std::size_t>(options.groups_per_leg));
  const long long max_draws =
      static_cast<long long>(options.max_draws_per_pose) * options.groups_per_leg;
  while (stats.poses_kept < options.groups_per_leg) {
    if (stats.poses_drawn >= max_draws) ThrowMapCannotHostTheRobot(map.geometry(), options, stats);
    ++stats.poses_drawn;
    const BodyPose2 pose = DrawPose(map.geometry(), options, rng);
    if (!RobotOverMappedGround(model, map, pose, options, stats)) continue;
    PerLeg<TrainingGroup> pose_groups;
    if (!DrawPoseGroups(model, map, *features, pose, options, rng, stats, pose_groups)) {
      ++stats.rejected_candidates;
      continue;
    }
    ++stats.poses_kept;
    for (TrainingGroup& g : pose_groups) {
      AddLegFeatures(model, map, options.selection.leg_features, &g);
      out.groups.push_back(std::move(g));
    }
    progress.Advance();
  }
  return out;
}

TrainingGroup MakeTrainingGroup(const RobotModel& model, const ElevationMap& map,
                                const FeatureMap& features, const BodyPose2& pose, Leg leg,
                                const std::array<CellIndex, kGroupSize>& cells,
                                const SelectionOptions& selection) {
  RequireFeatureMapMatches(features, map, selection);
  if (!internal::RobotInsideGrid(model, map.geometry(), pose, selection)) {
    throw InputError("the robot at " + PoseText(pose) +
                     " is off the map: its trunk or a candidate rectangle lies outside the grid");
  }
  TrainingGroup group;
  group.leg = leg;
  group.pose = pose;
  group.body_z_W = BodyHeightOverMap(model, map, pose);  // throws when nothing is mapped
  group.p_W_feet = DefaultFootholds(model, pose);
  group.p_W_default = group.p_W_feet[leg];
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const CellIndex c = cells[k];
    if (!map.geometry().Contains(c)) {
      throw InputError("candidate cell (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                       ") is off the map");
    }
    const auto xi = ComputeFeatureVector(map, features, c, group.p_W_default, pose.heading_rad);
    if (!xi) {
      throw InputError("candidate cell (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                       ") has an invalid feature (too few mapped points around it)");
    }
    group.cells[k] = c;
    group.p_W_candidates[k] = map.geometry().CellCenter(c);
    group.features[k] = *xi;
  }
  AddLegFeatures(model, map, selection.leg_features, &group);
  return group;
}

LabelGroup ToLabelGroup(const TrainingGroup& group, const std::array<int, kGroupSize>& order,
                        const std::string& map_path, const std::string& source, std::uint64_t seed,
                        const FeatureSet& set) {
  LabelGroup label;
  label.leg = group.leg;
  label.order = order;
  label.feature_set = &set;
  for (std::size_t k = 0; k < group.features.size(); ++k) {
    label.features[k] = set.Values({&group.features[k], &group.leg_features[k]});
  }
  label.map_path = map_path;
  label.p_W_center = group.pose.p_W_center;
  label.heading_deg = RadToDeg(group.pose.heading_rad);
  label.p_W_default = group.p_W_default;
  label.p_W_candidates = group.p_W_candidates;
  label.source = source;
  label.seed = seed;
  return label;
}

}  // namespace foothold
