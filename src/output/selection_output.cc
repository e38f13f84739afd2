#include "foothold/output/selection_output.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/output/elevation_figure.h"
#include "foothold/planning/feature_set.h"

namespace foothold {

namespace {
nlohmann::json Xy(const Eigen::Vector2d& p) {
  return nlohmann::json::array({p.x(), p.y()});
}
}  // namespace

nlohmann::json SelectionToJson(const SelectionResult& result) {
  nlohmann::json legs = nlohmann::json::object();
  for (const LegSelection& s : result.legs) {
    nlohmann::json j;
    j["default"] = Xy(s.p_W_default);
    j["candidates"] = s.candidates;
    j["region_cells"] = s.cells.size();
    const InvalidCounts& why = s.excluded.why_invalid;
    j["excluded"] = {{"invalid", s.excluded.invalid},
                     {"curvature", s.excluded.curvature},
                     {"unreachable", s.excluded.unreachable},
                     {"off_map", s.off_map},
                     {"filled", s.excluded.filled},
                     {"slope", s.excluded.slope},
                     {"height_spread", s.excluded.height_spread},
                     {"why_invalid",
                      {{"off_map", why.off_map},
                       {"no_height", why.no_height},
                       {"too_few_points", why.too_few_points},
                       {"degenerate", why.degenerate},
                       {"circle", why.circle},
                       {"uphill", why.uphill}}}};
    if (s.chosen) {
      const RegionCell& c = s.cells[*s.chosen];
      j["chosen"] = Xy(c.p_W);
      j["cell"] = {c.cell.i, c.cell.j};
      j["cost"] = c.cost;
      j["score"] = c.averaged;
      j["offset_from_default"] = (c.p_W - s.p_W_default).norm();
      // The chosen cell's features by their registered names (docs/FEATURES.md): the 11 of
      // Eq. 20, and the leg and stance features when the weights' set used them.
      nlohmann::ordered_json features = nlohmann::ordered_json::object();
      const CandidateValues values{&*c.xi, c.leg ? &*c.leg : nullptr};
      for (const FeatureDefinition& f : FeatureRegistry()) {
        if (f.group != FeatureGroup::kLeg || c.leg) features[std::string(f.name)] = f.value(values);
      }
      j["features"] = std::move(features);
      if (s.chosen_joints) {
        j["joints_deg"] = {RadToDeg(s.chosen_joints->alpha_rad),
                           RadToDeg(s.chosen_joints->beta_rad),
                           RadToDeg(s.chosen_joints->gamma_rad)};
      }
    } else {
      j["chosen"] = nullptr;
      j["cost"] = nullptr;
      j["reason"] = s.NoChoiceReason();
    }
    legs[std::string(LegName(s.leg))] = j;
  }
  return {{"legs", legs},
          {"center", Xy(result.pose.p_W_center)},
          {"heading_deg", RadToDeg(result.pose.heading_rad)},
          {"pitch_deg", RadToDeg(result.pose.pitch_rad)},
          {"roll_deg", RadToDeg(result.pose.roll_rad)},
          {"body_z", result.body_z_W}};
}

std::string SelectionToText(const SelectionResult& result) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "body centre (" << result.pose.p_W_center.x() << ", " << result.pose.p_W_center.y()
      << ") m at z " << result.body_z_W << " m, heading " << std::setprecision(1)
      << RadToDeg(result.pose.heading_rad) << " deg\n";
  out << "leg  default          chosen           offset   cost         cand  invalid curved "
         "unreach filled  steep   edge\n";
  for (const LegSelection& s : result.legs) {
    out << std::left << std::setw(5) << LegName(s.leg) << std::right;
    out << "(" << std::setw(6) << s.p_W_default.x() << "," << std::setw(6) << s.p_W_default.y()
        << ")  ";
    if (s.chosen) {
      const RegionCell& c = s.cells[*s.chosen];
      out << "(" << std::setw(6) << c.p_W.x() << "," << std::setw(6) << c.p_W.y() << ")  "
          << std::setw(6) << (c.p_W - s.p_W_default).norm() << "  " << std::setw(11)
          << std::scientific << std::setprecision(3) << c.cost << std::fixed;
    } else {
      out << "none             " << std::setw(6) << "-"
          << "  " << std::setw(11) << "-";
    }
    out << "  " << std::setw(4) << s.candidates << "  " << std::setw(7) << s.excluded.invalid << " "
        << std::setw(6) << s.excluded.curvature << " " << std::setw(7) << s.excluded.unreachable
        << " " << std::setw(6) << s.excluded.filled << " " << std::setw(6) << s.excluded.slope
        << " " << std::setw(6) << s.excluded.height_spread << "\n";
    if (!s.chosen) out << "     " << s.NoChoiceReason() << "\n";
  }
  return out.str();
}

nlohmann::json CheckedSelectionToJson(const CheckedSelectionResult& result) {
  nlohmann::json j = SelectionToJson(result.selection);
  for (const LegSelection& s : result.selection.legs) {
    const LegCheckSearch& c = result.CheckOf(s.leg);
    nlohmann::json lc;
    lc["outcome"] = LegCheckOutcomeName(c.outcome);
    lc["rejected"] = c.rejected.total();
    lc["by_reason"] = {{"support", c.rejected.support},
                       {"unreachable", c.rejected.unreachable},
                       {"thigh", c.rejected.thigh},
                       {"shank", c.rejected.shank}};
    lc["fallback"] = c.fallback();
    if (c.fallback()) lc["fallback_clearance"] = c.fallback_clearance_m;
    lc["unchecked"] = c.unchecked ? Xy(s.cells[*c.unchecked].p_W) : nlohmann::json(nullptr);
    lc["first_reason"] = c.first_reason;
    nlohmann::json& leg = j["legs"][std::string(LegName(s.leg))];
    leg["leg_check"] = lc;
    if (c.outcome == LegCheckOutcome::kNoneCleared) leg["reason"] = c.NoneClearedReason(s.leg);
  }
  return j;
}

std::string CheckedSelectionToText(const CheckedSelectionResult& result) {
  std::ostringstream out;
  out << SelectionToText(result.selection);
  out << std::fixed << std::setprecision(3);
  for (const LegSelection& s : result.selection.legs) {
    const LegCheckSearch& c = result.CheckOf(s.leg);
    out << std::left << std::setw(5) << LegName(s.leg) << std::right
        << "leg check: " << LegCheckOutcomeName(c.outcome) << ", " << c.rejected.total()
        << " rejected (support " << c.rejected.support << ", unreachable " << c.rejected.unreachable
        << ", thigh " << c.rejected.thigh << ", shank " << c.rejected.shank << ")";
    if (c.fallback()) out << ", fallback with clearance " << c.fallback_clearance_m << " m";
    if (!c.first_reason.empty() && c.unchecked) {
      const Eigen::Vector2d& p = s.cells[*c.unchecked].p_W;
      out << "; unchecked choice (" << p.x() << ", " << p.y() << "): " << c.first_reason;
    }
    out << "\n";
    if (c.outcome == LegCheckOutcome::kNoneCleared) {
      out << "     " << c.NoneClearedReason(s.leg) << "\n";
    }
  }
  return out.str();
}

namespace {

// The classes of the excluded region cells in the selection figure: a dark grey, neutral
// against the elevation (viridis) and the cost ramp (turbo), plain or hatched by reason.
constexpr Rgb kExcludedColor{55, 55, 55};
constexpr Rgb kExcludedHatch{175, 175, 175};

std::vector<CellCategory> ExcludedCategories() {
  return {{"excluded: invalid features", kExcludedColor, std::nullopt},
          {"excluded: curvature", kExcludedColor, kExcludedHatch},
          {"excluded: unreachable", kExcludedColor, Rgb{235, 140, 60}},
          {"excluded: filled, not measured", Rgb{90, 90, 140}, std::nullopt},
          {"excluded: slope", kExcludedColor, Rgb{120, 200, 235}},
          {"excluded: height spread (edge)", kExcludedColor, Rgb{235, 90, 200}}};
}

// Class index of an excluded cell's verdict in ExcludedCategories(); -1 for a candidate.
std::int16_t ExcludedCategory(CellVerdict verdict) {
  switch (verdict) {
    case CellVerdict::kInvalid: return 0;
    case CellVerdict::kCurvature: return 1;
    case CellVerdict::kUnreachable: return 2;
    case CellVerdict::kFilled: return 3;
    case CellVerdict::kSlope: return 4;
    case CellVerdict::kHeightSpread: return 5;
    case CellVerdict::kCandidate: break;
  }
  return -1;
}

}  // namespace

std::string SelectionPoseLine(const std::string& robot, const BodyPose2& pose) {
  return "robot " + robot + ", body centre (" + FormatFixed(pose.p_W_center.x(), 2) + ", " +
         FormatFixed(pose.p_W_center.y(), 2) + ") m, heading " +
         FormatFixed(RadToDeg(pose.heading_rad), 1) + " deg";
}

Figure RenderSelectionFigure(const ElevationMap& map, const SelectionResult& result,
                             const std::string& title, const std::string& robot, bool zoom,
                             const PerLeg<LegCheckSearch>* checks) {
  MapFigureOptions options;
  options.title = title + "\n" + SelectionPoseLine(robot, result.pose);
  // Zoom: the robot's four candidate rectangles and body with a 0.25 m margin.
  if (zoom) {
    Eigen::Vector2d lo = result.pose.p_W_center, hi = result.pose.p_W_center;
    for (const LegSelection& s : result.legs) {
      for (const auto& c : s.region_corners_W) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
    }
    options.window = MapWindow{{lo.x() - 0.25, hi.x() + 0.25}, {lo.y() - 0.25, hi.y() + 0.25}};
  }
  options.body_center_W = result.pose.p_W_center;
  options.heading_rad = result.pose.heading_rad;
  const GridGeometry& g = map.geometry();
  CellScalarOverlay overlay;
  overlay.values.assign(g.cell_count(), std::nan(""));
  CellCategoryOverlay excluded;
  excluded.category.assign(g.cell_count(), -1);
  excluded.categories = ExcludedCategories();
  for (const LegSelection& s : result.legs) {
    options.default_footholds_W.push_back(s.p_W_default);
    options.candidate_regions_W.push_back(s.region_corners_W);
    options.candidate_region_labels.emplace_back(LegName(s.leg));
    if (auto p = s.p_W_chosen()) options.chosen_footholds_W.push_back(*p);
    for (const RegionCell& c : s.cells) {
      if (!g.Contains(c.cell)) continue;
      const std::int16_t category = ExcludedCategory(c.verdict);
      if (category >= 0) {
        excluded.category[g.Linear(c.cell)] = category;
      } else {
        overlay.values[g.Linear(c.cell)] = c.averaged;
      }
    }
    if (checks == nullptr) continue;
    const LegCheckSearch& check = (*checks)[s.leg];
    for (const RejectedCandidate& r : check.rejected_cells) {
      const RegionCell& c = s.cells[r.cell];
      if (g.Contains(c.cell)) overlay.values[g.Linear(c.cell)] = std::nan("");
      MapPointOverlay mark;
      mark.p_W = c.p_W;
      mark.color = Rgb{200, 200, 200};  // light grey: visible on the dark low ground
      mark.shape = MarkerShape::kCross;
      mark.radius_px = 2.0;
      mark.legend = "rejected by the leg check";
      options.points.push_back(mark);
    }
    if (check.unchecked && check.unchecked != check.chosen) {
      MapPointOverlay ring;
      ring.p_W = s.cells[*check.unchecked].p_W;
      ring.color = colors::kOrange;
      ring.shape = MarkerShape::kRing;
      ring.radius_px = 6.0;
      ring.legend = "choice without the leg check";
      options.points.push_back(ring);
    }
  }
  overlay.title = "normalised cost";
  options.cell_overlay = overlay;
  options.cell_categories = excluded;
  return RenderElevationMapFigure(map, options);
}

Figure RenderDefaultFootholdFigure(const ElevationMap& map, const BodyPose2& pose,
                                   const PerLeg<Eigen::Vector2d>& defaults,
                                   const std::string& title, const std::string& robot) {
  MapFigureOptions options;
  options.title = title + "\n" + SelectionPoseLine(robot, pose);
  options.body_center_W = pose.p_W_center;
  options.heading_rad = pose.heading_rad;
  for (Leg leg : kAllLegs) {
    options.default_footholds_W.push_back(defaults[leg]);
    options.default_foothold_labels.emplace_back(LegName(leg));
  }
  return RenderElevationMapFigure(map, options);
}

}  // namespace foothold
