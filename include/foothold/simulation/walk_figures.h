#pragma once
/// @file
/// The walking experiment's figures, after the paper's Fig. 14 (trunk roll and pitch over time
/// with the +-2 degree band), Fig. 15 (foot heights in the body frame over time, with the phases
/// of the crossing marked) and Fig. 16 (failure rate per strategy, by cause, with the paper's
/// rates as reference markers).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "foothold/output/canvas.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/trial.h"

namespace foothold {

/// The four phase boundaries of Fig. 15 (Section 6.2): [0, t1) all feet on the ground before the
/// step; [t1, t2) the front feet cross it; [t2, t3) all feet down with the step under the body;
/// [t3, t4] the back feet cross it. t1 (t3) is the first lift-off of a front (back) foot towards
/// the step or beyond; t2 (t4) is the touchdown after which both front (back) feet stand past
/// it. A boundary the trial did not reach is nullopt.
struct CrossingPhases {
  std::array<std::optional<double>, 4> t_s;
};

/// The phases of a recorded trial over the step at `step`, `step_depth_m` deep along the walk
/// (TrialOptions::step_depth_m) [m].
CrossingPhases ComputeCrossingPhases(const TrialRecord& record, const StepPlacement& step,
                                     double step_depth_m = StepSpec{}.depth_m);

/// Fig. 14: roll and pitch of the trunk over time [deg] with the +-2 degree band.
/// Throws InputError when the record is empty.
Figure RenderBodyAngleFigure(const TrialRecord& record, const std::string& title);

/// What t1 .. t4 of Fig. 15 are, as the figure's caption says it (three lines).
extern const char* const kPhaseCaption;

/// Fig. 15: height of every foot in the body frame over time [m], phases marked t1 .. t4 and
/// explained under the plot (kPhaseCaption).
/// Throws InputError when the record is empty.
Figure RenderFootHeightFigure(const TrialRecord& record, const CrossingPhases& phases,
                              const std::string& title);

/// One bar of Fig. 16 and one row of its table: a strategy's outcome under a name, so that two
/// runs of one strategy with different costs (`rect` and `rect (boosted)`) stand side by side.
struct NamedSummary {
  std::string name;         ///< Under the bar, e.g. "rect (boosted)".
  StrategySummary summary;  ///< The outcome.
  /// Whether the paper's rate of summary.strategy applies (false for a cost the paper did not
  /// use).
  bool paper_reference{true};
};

/// The summaries under their strategies' names (StrategyName), each with the paper's reference.
std::vector<NamedSummary> NamedSummaries(const std::vector<StrategySummary>& summaries);

/// Fig. 16: failure rate per strategy, stacked by cause, 95 % Wilson intervals, the paper's rate
/// (Section 6.2: 69 %, 28 %, 5 %) as a reference marker; each bar labelled with its rate and
/// count ("0 % (0 of 10)"), a bar of none drawn as a dark line on the zero line. Throws InputError
/// when `bars` is empty.
Figure RenderFailureRateFigure(const std::vector<NamedSummary>& bars, const std::string& title);

/// The same under the strategies' names (NamedSummaries).
Figure RenderFailureRateFigure(const std::vector<StrategySummary>& summaries,
                               const std::string& title);

}  // namespace foothold
