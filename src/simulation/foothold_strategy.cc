#include "foothold/simulation/foothold_strategy.h"

#include "foothold/base/error.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/simulation/walk_map.h"

namespace foothold {

std::string_view StrategyName(Strategy strategy) {
  const std::optional<std::string_view> name = EnumName(kStrategyNames, strategy);
  FOOTHOLD_CHECK(name, "unknown strategy " << static_cast<int>(strategy));
  return *name;
}

Strategy ParseStrategy(std::string_view text, std::string_view what) {
  if (const std::optional<Strategy> strategy = ParseEnum(kStrategyNames, text)) return *strategy;
  throw InputError(std::string(what) + ": unknown strategy '" + std::string(text) + "' (expected " +
                   JoinEnumNames(kStrategyNames) + ")");
}

std::optional<double> PaperFailureRate(Strategy strategy) {
  // Section 6.2: "The walking failure rate of the first group of experiment is 69 %, the second
  // group is 28 %, and the last group is merely 5 %".
  switch (strategy) {
    case Strategy::kStatic: return 0.69;
    case Strategy::kLine: return 0.28;
    case Strategy::kRect: return 0.05;
    case Strategy::kRectCheck: return std::nullopt;
  }
  return std::nullopt;
}

namespace {

// The selection of `request` in `mode` over the region of `selection`.
LegSelection SelectInRegion(const RobotModel& model, const ElevationMap& map,
                            const CostWeights& weights, const FootholdRequest& request,
                            SelectionOptions selection, SelectionMode mode) {
  selection.mode = mode;
  return SelectLegFoothold(model, map, weights, request.selection_pose, request.selection_body_z_W,
                           request.leg, selection);
}

// rect+check in one region: the candidates from best to worst in the selector's own order, the
// first whose leg clears the map and whose swing can be flown wins (SearchCandidatesWithLegCheck).
FootholdChoice CheckedChoice(const RobotModel& model, const ElevationMap& map,
                             const LegSelection& sel, const FootholdRequest& request,
                             const StrategyOptions& options, FootholdChoice choice) {
  choice.candidates = sel.candidates;
  if (!sel.chosen) {
    choice.reason = sel.NoChoiceReason();
    return choice;
  }
  const LegCheckSearch search = SearchCandidatesWithLegCheck(model, map, sel, request.check_poses,
                                                             options.check, request.swing_check);
  choice.rejected_by_check += search.rejected.total();
  if (search.chosen) {
    choice.p_W = CandidateFootPoint(map, sel.cells[*search.chosen]);
    choice.check_fallback = search.fallback();
    return choice;
  }
  choice.reason = search.NoneClearedReason(request.leg);
  return choice;
}

// The rectangle of `selection` with every extent times `factor`.
SelectionOptions Widened(SelectionOptions selection, double factor) {
  selection.ahead_m = std::min(kMaxRegionExtentM, factor * selection.ahead_m);
  selection.behind_m = std::min(kMaxRegionExtentM, factor * selection.behind_m);
  selection.side_m = std::min(kMaxRegionExtentM, factor * selection.side_m);
  return selection;
}

}  // namespace

FootholdChoice ChooseFoothold(Strategy strategy, const RobotModel& model, const ElevationMap& map,
                              const CostWeights& weights, const FootholdRequest& request,
                              const StrategyOptions& options) {
  FootholdChoice choice;
  choice.p_W_default = DefaultFoothold(model, request.selection_pose, request.leg);
  if (strategy == Strategy::kStatic) {
    const std::optional<double> z =
        FootholdElevation(map, choice.p_W_default, options.static_fallback_radius_m);
    if (!z) {
      choice.reason = "the default foothold of " + std::string(LegName(request.leg)) +
                      " and its surroundings are unmapped";
      return choice;
    }
    choice.p_W = Eigen::Vector3d(choice.p_W_default.x(), choice.p_W_default.y(), *z);
    return choice;
  }
  const SelectionMode mode =
      strategy == Strategy::kLine ? SelectionMode::kLine : SelectionMode::kRect;
  const LegSelection sel = SelectInRegion(model, map, weights, request, options.selection, mode);
  if (strategy != Strategy::kRectCheck) {
    choice.candidates = sel.candidates;
    if (!sel.chosen)
      choice.reason = sel.NoChoiceReason();
    else
      choice.p_W = CandidateFootPoint(map, sel.cells[*sel.chosen]);
    return choice;
  }
  FootholdChoice checked = CheckedChoice(model, map, sel, request, options, choice);
  if ((checked.p_W && !checked.check_fallback) || !(options.widen_factor > 1.0)) return checked;
  // Nothing in the rectangle passes: the same search over the rectangle widened, before a
  // foothold that does not clear (docs/LEG_CHECK.md, "Widening").
  const LegSelection wide = SelectInRegion(model, map, weights, request,
                                           Widened(options.selection, options.widen_factor), mode);
  FootholdChoice widened = CheckedChoice(model, map, wide, request, options, choice);
  widened.rejected_by_check += checked.rejected_by_check;
  if (widened.p_W && !widened.check_fallback) {
    widened.widened = true;
    return widened;
  }
  checked.rejected_by_check = widened.rejected_by_check;
  return checked;
}

}  // namespace foothold
