#include "foothold/simulation/robot_figures.h"

#include <algorithm>
#include <cmath>

#include "foothold/base/error.h"
#include "foothold/output/elevation_figure.h"
#include "foothold/output/line_plot.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

// Half the side of the square the views show around the trunk's centre [m]: the paper's robot
// (Table 1: 1.02 m between the right feet, Section 2.2) with room for its feet.
constexpr double kViewHalfWidthM = 0.9;

// One colour per leg, kAllLegs order.
constexpr PerLeg<Rgb> kLegColors{colors::kRed, colors::kBlue, colors::kOrange, colors::kMagenta};

Eigen::Vector3d Centre(const RobotSkeleton& s) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& leg : s) c += leg[0] / 4.0;
  return c;
}

// The trunk outline through the hips: LF, RF, RB, LB.
std::vector<Eigen::Vector3d> TrunkOutline(const RobotSkeleton& s) {
  return {s[Leg::kLF][0], s[Leg::kRF][0], s[Leg::kRB][0], s[Leg::kLB][0]};
}

}  // namespace

std::array<std::optional<CrossingMoment>, 2> CrossingKeyMoments(const TrialRecord& record,
                                                                double step_height_m) {
  std::array<std::optional<CrossingMoment>, 2> out;
  for (const SwingEvent& ev : record.swings) {
    const std::size_t k = IsFront(ev.leg) ? 0 : 1;
    if (out[k] || !ev.touched_down || ev.landed_W.z() < 0.5 * step_height_m) continue;
    const auto at = std::lower_bound(record.time_s.begin(), record.time_s.end(), ev.touchdown_s);
    if (at == record.time_s.end()) continue;
    out[k] = CrossingMoment{ev.leg, ev.touchdown_s,
                            static_cast<std::size_t>(at - record.time_s.begin())};
  }
  return out;
}

RobotSkeleton SkeletonInWorld(const RobotModel& robot, const Eigen::Isometry3d& X_W_B,
                              const LegJointArray& q) {
  RobotSkeleton s;
  for (const Leg leg : kAllLegs) {
    const LegSegments p = LegSegmentsInBody(robot, leg, q[LegIndex(leg)]);
    s[leg] = {X_W_B * p.hip, X_W_B * p.link_c_end, X_W_B * p.knee, X_W_B * p.foot};
  }
  return s;
}

Figure RenderRobotTopView(const ElevationMap& map, const RobotSkeleton& s,
                          const std::string& title) {
  MapFigureOptions o;
  o.title = title;
  const Eigen::Vector3d c = Centre(s);
  o.window = MapWindow{{c.x() - kViewHalfWidthM, c.x() + kViewHalfWidthM},
                       {c.y() - kViewHalfWidthM, c.y() + kViewHalfWidthM}};
  MapPolygonOverlay trunk;
  for (const Eigen::Vector3d& p : TrunkOutline(s)) trunk.corners_W.push_back(p.head<2>());
  trunk.color = colors::kBlack;
  trunk.thickness_px = 3.0;
  trunk.legend = "trunk (hips)";
  o.polygons.push_back(trunk);
  for (const Leg leg : kAllLegs) {
    for (std::size_t k = 0; k + 1 < s[leg].size(); ++k) {
      MapPolygonOverlay link;
      link.corners_W = {s[leg][k].head<2>(), s[leg][k + 1].head<2>()};
      link.color = kLegColors[leg];
      link.thickness_px = 3.0;
      o.polygons.push_back(link);
    }
    MapPointOverlay foot;
    foot.p_W = s[leg][3].head<2>();
    foot.color = kLegColors[leg];
    foot.text = std::string(LegName(leg));
    o.points.push_back(foot);
  }
  return RenderElevationMapFigure(map, o);
}

Figure RenderRobotSideView(const Terrain& terrain, const RobotSkeleton& s,
                           const std::string& title) {
  LinePlot plot(title, "x [m]", "z [m]");
  const Eigen::Vector3d c = Centre(s);
  LineSeries ground{"terrain under the trunk", {}, {}, colors::kDarkGray, 2.0};
  for (int k = 0; k <= 360; ++k) {
    const double x = c.x() - kViewHalfWidthM + k * (2.0 * kViewHalfWidthM / 360.0);
    ground.x.push_back(x);
    ground.y.push_back(terrain.HeightAt(x, c.y()));
  }
  plot.AddSeries(ground);
  LineSeries trunk{"trunk", {}, {}, colors::kBlack, 3.0};
  for (const Leg leg : {Leg::kLB, Leg::kLF}) {
    trunk.x.push_back(s[leg][0].x());
    trunk.y.push_back(s[leg][0].z());
  }
  plot.AddSeries(trunk);
  for (const Leg leg : kAllLegs) {
    LineSeries links{std::string(LegName(leg)), {}, {}, kLegColors[leg], 3.0, !IsLeft(leg),
                     MarkerShape::kDot};
    for (const Eigen::Vector3d& p : s[leg]) {
      links.x.push_back(p.x());
      links.y.push_back(p.z());
    }
    plot.AddSeries(links);
  }
  // 960 x 560 px with the legend at the right: about equal metres per pixel on both axes.
  plot.SetXRange({c.x() - kViewHalfWidthM, c.x() + kViewHalfWidthM});
  plot.SetYRange({-0.1, 1.0});
  return plot.Render();
}

}  // namespace foothold
