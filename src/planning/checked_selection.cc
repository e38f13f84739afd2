#include "foothold/planning/checked_selection.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

// Replaces the selection's choice by the checked one, with its joints at the selection pose.
void ApplyCheckedChoice(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                        double body_z_W, const LegCheckSearch& check, LegSelection* selection) {
  if (check.chosen == selection->chosen) return;  // the plain choice, joints and all
  selection->chosen = check.chosen;
  selection->chosen_joints.reset();
  if (!check.chosen) return;
  const Eigen::Vector3d p = CandidateFootPoint(map, selection->cells[*check.chosen]);
  selection->chosen_joints = LegIkWorld(model, selection->leg, pose, body_z_W, p).joints;
}

}  // namespace

void LegCheckRejections::Count(LegCheckFailure failure) {
  switch (failure) {
    case LegCheckFailure::kSupport: ++support; return;
    case LegCheckFailure::kUnreachable: ++unreachable; return;
    case LegCheckFailure::kThigh: ++thigh; return;
    case LegCheckFailure::kShank: ++shank; return;
    case LegCheckFailure::kExtra: ++extra; return;
    case LegCheckFailure::kNone: break;
  }
  FOOTHOLD_CHECK(false, "a rejection needs a failure, got " << static_cast<int>(failure));
}

std::string_view LegCheckOutcomeName(LegCheckOutcome outcome) {
  const std::optional<std::string_view> name = EnumName(kLegCheckOutcomeNames, outcome);
  FOOTHOLD_CHECK(name, "unknown leg check outcome " << static_cast<int>(outcome));
  return *name;
}

std::string LegCheckSearch::NoneClearedReason(Leg leg) const {
  if (outcome != LegCheckOutcome::kNoneCleared) return {};
  return "none of the " + std::to_string(candidates) + " candidates of " +
         std::string(LegName(leg)) + " passed the leg check (best: " + first_reason + ")";
}

Eigen::Vector3d CandidateFootPoint(const ElevationMap& map, const RegionCell& cell) {
  const std::optional<double> z = map.ground_elevation(cell.cell);  // filled: --allow-filled
  FOOTHOLD_CHECK(z.has_value(),
                 "candidate cell " << cell.cell.i << "," << cell.cell.j << " has no height");
  return Eigen::Vector3d(cell.p_W.x(), cell.p_W.y(), *z);
}

LegCheckSearch SearchCandidatesWithLegCheck(const RobotModel& model, const ElevationMap& map,
                                            const LegSelection& selection,
                                            const CheckPosesOf& poses_of,
                                            const LegCheckOptions& options,
                                            const ExtraCandidateCheck& extra) {
  options.Validate();
  LegCheckSearch search;
  const std::vector<std::size_t> order = CandidatesBestFirst(selection);
  search.candidates = static_cast<int>(order.size());
  if (order.empty()) return search;  // kNoCandidate
  search.unchecked = order.front();
  FOOTHOLD_CHECK(selection.chosen == search.unchecked,
                 "the selection's choice is not its best candidate");
  std::optional<std::size_t> fallback;
  double best_clearance = -std::numeric_limits<double>::infinity();
  for (const std::size_t k : order) {
    const Eigen::Vector3d p = CandidateFootPoint(map, selection.cells[k]);
    const std::vector<CheckPose> poses = poses_of ? poses_of(p) : std::vector<CheckPose>{};
    LegCheckResult check = CheckLegAgainstMap(model, map, selection.leg, p, poses, options);
    if (check.ok && extra) {
      if (std::optional<std::string> bad = extra(p)) {
        check.ok = false;
        check.failure = LegCheckFailure::kExtra;
        check.reason = *bad;
      }
    }
    if (check.ok) {
      search.outcome = LegCheckOutcome::kCleared;
      search.chosen = k;
      return search;
    }
    if (search.first_reason.empty()) search.first_reason = check.reason;
    search.rejected.Count(check.failure);
    search.rejected_cells.push_back({k, check.failure});
    // The remaining clearance is only known for the poses checked up to the failing one, which
    // sets the minimum.
    if (check.clearance_only && check.min_clearance_m > best_clearance) {
      if (!extra || !extra(p)) {
        best_clearance = check.min_clearance_m;
        fallback = k;
      }
    }
  }
  if (fallback) {
    search.outcome = LegCheckOutcome::kFallback;
    search.chosen = fallback;
    search.fallback_clearance_m = best_clearance;
    return search;
  }
  search.outcome = LegCheckOutcome::kNoneCleared;
  return search;
}

void CheckedSelectionOptions::Validate() const {
  if (!std::isfinite(stance_travel_m) || stance_travel_m < 0.0) {
    std::ostringstream out;
    out << "leg check option stance_travel_m must be a number >= 0, got " << stance_travel_m;
    throw UsageError(out.str());
  }
  check.Validate();
}

std::vector<CheckPose> StanceCheckPoses(const BodyPose2& pose, double body_z_W,
                                        double stance_travel_m, int samples) {
  FOOTHOLD_CHECK(samples >= 1, "stance samples " << samples);
  if (stance_travel_m == 0.0 || samples == 1) return {CheckPose{pose, body_z_W}};
  std::vector<CheckPose> poses;
  for (int k = 0; k < samples; ++k) {
    const double s = static_cast<double>(k) / (samples - 1) - 0.5;
    BodyPose2 moved = pose;
    moved.p_W_center += s * stance_travel_m * pose.direction();
    poses.push_back(CheckPose{moved, body_z_W});
  }
  return poses;
}

std::string CheckedLegSelection::NoChoiceReason() const {
  if (selection.chosen) return {};
  if (check.outcome == LegCheckOutcome::kNoneCleared) return check.NoneClearedReason(selection.leg);
  return selection.NoChoiceReason();
}

CheckedLegSelection SelectLegFootholdChecked(const RobotModel& model, const ElevationMap& map,
                                             const CostWeights& weights, const BodyPose2& pose,
                                             double body_z_W, Leg leg,
                                             const SelectionOptions& options,
                                             const CheckedSelectionOptions& checked,
                                             const FeatureMap* features) {
  checked.Validate();
  CheckedLegSelection out;
  out.selection = SelectLegFoothold(model, map, weights, pose, body_z_W, leg, options, features);
  const std::vector<CheckPose> poses = StanceCheckPoses(pose, body_z_W, checked.stance_travel_m);
  out.check = SearchCandidatesWithLegCheck(
      model, map, out.selection, [&](const Eigen::Vector3d&) { return poses; }, checked.check);
  ApplyCheckedChoice(model, map, pose, body_z_W, out.check, &out.selection);
  return out;
}

CheckedSelectionResult SelectFootholdsChecked(const RobotModel& model, const ElevationMap& map,
                                              const CostWeights& weights, const BodyPose2& pose,
                                              const SelectionOptions& options,
                                              const CheckedSelectionOptions& checked,
                                              const FeatureMap* features) {
  checked.Validate();
  CheckedSelectionResult out;
  out.selection = SelectFootholds(model, map, weights, pose, options, features);
  const double body_z_W = out.selection.body_z_W;
  const std::vector<CheckPose> poses = StanceCheckPoses(pose, body_z_W, checked.stance_travel_m);
  for (const Leg leg : kAllLegs) {
    LegSelection& s = out.selection.legs[leg];
    out.checks[leg] = SearchCandidatesWithLegCheck(
        model, map, s, [&](const Eigen::Vector3d&) { return poses; }, checked.check);
    ApplyCheckedChoice(model, map, pose, body_z_W, out.checks[leg], &s);
  }
  return out;
}

}  // namespace foothold
