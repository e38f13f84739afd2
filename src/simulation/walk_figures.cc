#include "foothold/simulation/walk_figures.h"

#include <algorithm>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/output/bar_chart.h"
#include "foothold/output/line_plot.h"
#include "foothold/terrain/terrain.h"

namespace foothold {

const char* const kPhaseCaption =
    "t1: the first lift-off of a front foot towards the step; t2: both front feet stand past it "
    "([t1, t2): the front feet cross).\n"
    "t3: the first lift-off of a back foot towards the step; t4: both back feet stand past it "
    "([t3, t4]: the back feet cross).\n"
    "Before t1 all feet stand before the step; between t2 and t3 all four feet are down with the "
    "step under the body (Section 6.2).";

CrossingPhases ComputeCrossingPhases(const TrialRecord& record, const StepPlacement& step,
                                     double step_depth_m) {
  TerrainBox box;
  box.center_W = Eigen::Vector2d(step.center_x_m, step.center_y_m);
  box.yaw_rad = step.yaw_rad;
  box.length_m = step_depth_m;
  const double half = 0.5 * box.length_m;
  const auto before = [&](const Eigen::Vector3d& p) {
    return box.ToBoxFrame(p.head<2>()).x() < -half;
  };
  const auto past = [&](const Eigen::Vector3d& p) {
    return box.ToBoxFrame(p.head<2>()).x() > half;
  };
  CrossingPhases phases;
  for (int group = 0; group < 2; ++group) {  // 0: front legs, 1: back legs
    std::optional<double> start;
    std::array<std::optional<double>, 2> done;
    for (const SwingEvent& ev : record.swings) {
      if (IsFront(ev.leg) != (group == 0)) continue;
      const int side = IsLeft(ev.leg) ? 0 : 1;
      if (!start && before(ev.from_W) && !before(ev.target_W)) start = ev.lift_s;
      if (ev.touched_down && !done[static_cast<std::size_t>(side)] && past(ev.landed_W)) {
        done[static_cast<std::size_t>(side)] = ev.touchdown_s;
      }
    }
    phases.t_s[static_cast<std::size_t>(2 * group)] = start;
    if (done[0] && done[1]) {
      phases.t_s[static_cast<std::size_t>(2 * group + 1)] = std::max(*done[0], *done[1]);
    }
  }
  return phases;
}

Figure RenderBodyAngleFigure(const TrialRecord& record, const std::string& title) {
  if (record.time_s.empty()) throw InputError("the trial record for Fig. 14 is empty");
  LinePlot plot(title, "time [s]", "angle [deg]");
  plot.mutable_style().title_size = 17.0;
  plot.AddHorizontalBand({-2.0, 2.0, "+-2 deg (paper Fig. 14)"});
  plot.AddSeries({"roll", record.time_s, record.roll_deg, colors::kBlue});
  plot.AddSeries({"pitch", record.time_s, record.pitch_deg, colors::kOrange});
  double peak = 2.5;
  for (double v : record.roll_deg) peak = std::max(peak, std::abs(v) * 1.1);
  for (double v : record.pitch_deg) peak = std::max(peak, std::abs(v) * 1.1);
  plot.SetYRange({-peak, peak});
  return plot.Render();
}

Figure RenderFootHeightFigure(const TrialRecord& record, const CrossingPhases& phases,
                              const std::string& title) {
  if (record.time_s.empty()) throw InputError("the trial record for Fig. 15 is empty");
  LinePlot plot(title, "time [s]", "foot z in the body frame [m]");
  plot.mutable_style().title_size = 17.0;
  const PerLeg<Rgb> color{colors::kBlue, colors::kRed, colors::kGreen, colors::kPurple};
  for (const Leg leg : kAllLegs) {
    plot.AddSeries({std::string(LegName(leg)), record.time_s, record.foot_z_B[leg], color[leg]});
  }
  for (std::size_t k = 0; k < phases.t_s.size(); ++k) {
    if (!phases.t_s[k]) continue;
    std::string label(1, 't');
    label += std::to_string(k + 1);
    plot.AddVerticalMarker({*phases.t_s[k], label});
  }
  plot.set_caption(kPhaseCaption);
  return plot.Render(960, 620);
}

std::vector<NamedSummary> NamedSummaries(const std::vector<StrategySummary>& summaries) {
  std::vector<NamedSummary> out;
  for (const StrategySummary& s : summaries) {
    out.push_back({std::string(StrategyName(s.strategy)), s, true});
  }
  return out;
}

Figure RenderFailureRateFigure(const std::vector<NamedSummary>& bars, const std::string& title) {
  if (bars.empty()) throw InputError("no strategy to plot in Fig. 16");
  std::vector<std::string> names;
  for (const FailureCause c : kFailureCauses) names.emplace_back(FailureCauseName(c));
  BarChart chart(title, "failure rate", names,
                 {colors::kOrange, colors::kRed, colors::kPurple, colors::kDarkGray});
  chart.set_reference_label("paper (Section 6.2)");
  for (const NamedSummary& named : bars) {
    const StrategySummary& s = named.summary;
    StackedBar bar;
    for (const FailureCause c : kFailureCauses) {
      bar.segments.push_back(static_cast<double>(s.count(c)) / s.trials);
    }
    const auto ci = s.ci95();
    bar.interval = AxisRange{ci.first, ci.second};
    bar.label = FormatPercent(s.failure_rate(), 0) + " (" + std::to_string(s.failures) + " of " +
                std::to_string(s.trials) + ")";
    BarGroup group;
    group.name = named.name;
    group.bars.push_back(bar);
    if (named.paper_reference) group.reference = PaperFailureRate(s.strategy);
    chart.AddGroup(group);
  }
  chart.SetYRange({0.0, 1.05});
  return chart.Render(1000, 560);
}

Figure RenderFailureRateFigure(const std::vector<StrategySummary>& summaries,
                               const std::string& title) {
  return RenderFailureRateFigure(NamedSummaries(summaries), title);
}

}  // namespace foothold
