// select: foothold selection of Section 6.1 (docs/SELECTION.md) for the four legs at one body pose.
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#include "foothold/base/error.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/body_fit.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/feature_set.h"
#include "foothold/planning/foothold_selector.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A UserWarning when the smaller PCA radius reaches no neighbour of the map's cells, as `foothold
// select` warns on stderr (CoarseMapRadiiWarning). Needs the GIL; raises when warnings are errors.
void WarnIfRadiiTooSmall(const FeatureOptions& features, const ElevationMap& map) {
  const std::string warning = CoarseMapRadiiWarning(features, map.resolution_m());
  if (warning.empty()) return;
  if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
}

const RegionCell* Chosen(const LegSelection& s) {
  return s.chosen ? &s.cells[*s.chosen] : nullptr;
}

// (K,) array of a per-region-cell double.
template <typename F>
py::array_t<double> CellColumn(const LegSelection& s, F f) {
  py::array_t<double> a(static_cast<py::ssize_t>(s.cells.size()));
  for (std::size_t k = 0; k < s.cells.size(); ++k)
    a.mutable_at(static_cast<py::ssize_t>(k)) = f(s.cells[k]);
  return a;
}

// VERDICT_NAMES: the name of every CellVerdict code, indexed by the code, from the C++ name table
// (kCellVerdictNames), so that a code added there is named here too.
void BindVerdictNames(py::module_& m) {
  py::tuple verdicts(kCellVerdictNames.size());
  for (std::size_t v = 0; v < kCellVerdictNames.size(); ++v)
    verdicts[v] = std::string(CellVerdictName(static_cast<CellVerdict>(v)));
  m.attr("VERDICT_NAMES") = verdicts;
}

// The chosen candidate's values in the weights' feature set (those its cost weighs), or None.
py::object ChosenValues(const LegSelection& s) {
  const RegionCell* c = Chosen(s);
  if (!c || !c->xi || s.feature_set == nullptr) return py::none();
  if (s.feature_set->needs_leg_features() && !c->leg) return py::none();
  const Eigen::VectorXd v =
      s.feature_set->Values(CandidateValues{&*c->xi, c->leg ? &*c->leg : nullptr});
  py::array_t<double> a(v.size());
  for (Eigen::Index k = 0; k < v.size(); ++k) a.mutable_at(k) = v(k);
  return a;
}

// LegSelection: one leg's selection and its region's arrays.
void BindLegSelection(py::module_& m) {
  py::class_<LegSelection>(m, "LegSelection",
                           "The selection for one leg: its default foothold, the chosen cell (or "
                           "None with a reason) and every cell of its candidate region. Region "
                           "arrays have one row per region cell, in row-major order.")
      .def_property_readonly(
          "leg", [](const LegSelection& s) { return std::string(LegName(s.leg)); },
          "'LF', 'RF', 'LB' or 'RB'.")
      .def_property_readonly(
          "default", [](const LegSelection& s) { return ToArray(s.p_W_default); },
          "Default foothold p_d (Eq. 4), shape (2,) [m].")
      .def_property_readonly(
          "chosen",
          [](const LegSelection& s) -> py::object {
            const RegionCell* c = Chosen(s);
            if (!c) return py::none();
            return ToArray(c->p_W);
          },
          "Centre of the chosen cell, shape (2,) [m], or None when no candidate is left.")
      .def_property_readonly(
          "chosen_cell",
          [](const LegSelection& s) -> py::object {
            const RegionCell* c = Chosen(s);
            if (!c) return py::none();
            return py::make_tuple(c->cell.i, c->cell.j);
          },
          "(i, j) of the chosen cell, or None.")
      .def_property_readonly(
          "cost",
          [](const LegSelection& s) -> py::object {
            const RegionCell* c = Chosen(s);
            if (!c) return py::none();
            return py::float_(c->cost);
          },
          "W^T xi (Eq. 22) of the chosen cell (weights' units), or None.")
      .def_property_readonly(
          "score",
          [](const LegSelection& s) -> py::object {
            const RegionCell* c = Chosen(s);
            if (!c) return py::none();
            return py::float_(c->averaged);
          },
          "The chosen cell's normalised cost averaged over the circle, in [0, 1], or None.")
      .def_property_readonly(
          "chosen_features",
          [](const LegSelection& s) -> py::object {
            const RegionCell* c = Chosen(s);
            if (!c || !c->xi) return py::none();
            py::array_t<double> a(kFeatureCount);
            for (int k = 0; k < kFeatureCount; ++k) a.mutable_at(k) = (*c->xi)(k);
            return a;
          },
          "xi (Eq. 20) of the chosen cell, shape (11,), or None: the paper's 11 features, "
          "whatever set the weights use (chosen_values holds those).")
      .def_property_readonly(
          "chosen_values", &ChosenValues,
          "The chosen cell's values in the weights' feature set (feature_set; the order of "
          "CostWeights.feature_names), shape (n,), or None: the vector the cost weighs, so "
          "weights.cost(leg, chosen_values) == cost.")
      .def_property_readonly(
          "feature_set",
          [](const LegSelection& s) -> py::object {
            if (s.feature_set == nullptr) return py::none();
            return py::str(std::string(s.feature_set->name()));
          },
          "Name of the weights' feature set the costs were computed in ('paper', 'extended' or "
          "'rules').")
      .def_property_readonly(
          "joints_deg",
          [](const LegSelection& s) -> py::object {
            if (!s.chosen_joints) return py::none();
            return JointsToDegArray(*s.chosen_joints);
          },
          "Leg joints (alpha, beta, gamma) [deg] at the chosen foothold, or None.")
      .def_readonly("candidates", &LegSelection::candidates, "Cells kept after the exclusions.")
      .def_readonly("off_map", &LegSelection::off_map,
                    "Region cells outside the map (counted as invalid too).")
      .def_property_readonly(
          "excluded",
          [](const LegSelection& s) {
            py::dict d;
            d["invalid"] = s.excluded.invalid;
            d["curvature"] = s.excluded.curvature;
            d["unreachable"] = s.excluded.unreachable;
            d["off_map"] = s.off_map;
            d["filled"] = s.excluded.filled;
            d["slope"] = s.excluded.slope;
            d["height_spread"] = s.excluded.height_spread;
            const InvalidCounts& w = s.excluded.why_invalid;
            py::dict why;
            why["off_map"] = w.off_map;
            why["no_height"] = w.no_height;
            why["too_few_points"] = w.too_few_points;
            why["degenerate"] = w.degenerate;
            why["circle"] = w.circle;
            why["uphill"] = w.uphill;
            d["why_invalid"] = why;
            return d;
          },
          "Excluded region cells by reason: {'invalid', 'curvature', 'unreachable', 'off_map', "
          "'filled', 'slope', 'height_spread', 'why_invalid': {...}} counts, as the 'excluded' "
          "object of `foothold select --json` (off-map cells are counted as invalid too).")
      .def_property_readonly("no_choice_reason", &LegSelection::NoChoiceReason,
                             "One sentence on why nothing was chosen; empty when something was.")
      .def_property_readonly(
          "region_corners",
          [](const LegSelection& s) {
            py::array_t<double> a({py::ssize_t{4}, py::ssize_t{2}});
            auto o = a.mutable_unchecked<2>();
            for (int k = 0; k < 4; ++k) {
              o(k, 0) = s.region_corners_W[static_cast<std::size_t>(k)].x();
              o(k, 1) = s.region_corners_W[static_cast<std::size_t>(k)].y();
            }
            return a;
          },
          "Candidate rectangle corners back-right, front-right, front-left, back-left, shape "
          "(4, 2) [m].")
      .def_property_readonly(
          "cells",
          [](const LegSelection& s) {
            py::array_t<std::int64_t> a({static_cast<py::ssize_t>(s.cells.size()), py::ssize_t{2}});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < s.cells.size(); ++k) {
              o(k, 0) = s.cells[k].cell.i;
              o(k, 1) = s.cells[k].cell.j;
            }
            return a;
          },
          "(i, j) of every region cell, shape (K, 2) int64 (cells off the map included).")
      .def_property_readonly(
          "cells_xy",
          [](const LegSelection& s) {
            py::array_t<double> a({static_cast<py::ssize_t>(s.cells.size()), py::ssize_t{2}});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < s.cells.size(); ++k) {
              o(k, 0) = s.cells[k].p_W.x();
              o(k, 1) = s.cells[k].p_W.y();
            }
            return a;
          },
          "Centres of the region cells, shape (K, 2) [m].")
      .def_property_readonly(
          "verdicts",
          [](const LegSelection& s) {
            py::array_t<std::uint8_t> a(static_cast<py::ssize_t>(s.cells.size()));
            for (std::size_t k = 0; k < s.cells.size(); ++k)
              a.mutable_at(static_cast<py::ssize_t>(k)) =
                  static_cast<std::uint8_t>(s.cells[k].verdict);
            return a;
          },
          "Verdict code of every region cell, shape (K,) uint8: 0 candidate, 1 invalid, 2 "
          "curvature, 3 unreachable, 4 filled, 5 slope, 6 height_spread (VERDICT_NAMES[code] "
          "names each).")
      .def_property_readonly(
          "costs",
          [](const LegSelection& s) {
            return CellColumn(s, [](const RegionCell& c) { return c.cost; });
          },
          "W^T xi of every region cell, shape (K,); NaN unless a candidate.")
      .def_property_readonly(
          "normalized",
          [](const LegSelection& s) {
            return CellColumn(s, [](const RegionCell& c) { return c.normalized; });
          },
          "Min-max normalised cost in [0, 1], shape (K,); 1 where excluded.")
      .def_property_readonly(
          "averaged",
          [](const LegSelection& s) {
            return CellColumn(s, [](const RegionCell& c) { return c.averaged; });
          },
          "Normalised cost averaged over the circle, shape (K,); 1 where excluded. The chosen "
          "cell has the lowest.")
      .def_property_readonly(
          "features",
          [](const LegSelection& s) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(s.cells.size()), py::ssize_t{kFeatureCount}});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < s.cells.size(); ++k) {
              for (int f = 0; f < kFeatureCount; ++f)
                o(k, f) = s.cells[k].xi ? (*s.cells[k].xi)(f) : kNaN;
            }
            return a;
          },
          "xi of every region cell, shape (K, 11); rows of NaN where some feature is invalid.")
      .def("__repr__", [](const LegSelection& s) {
        std::ostringstream out;
        out << "LegSelection(" << LegName(s.leg) << ", ";
        if (const RegionCell* c = Chosen(s)) {
          out << "chosen (" << c->p_W.x() << ", " << c->p_W.y() << ")";
        } else {
          out << "nothing chosen: " << s.NoChoiceReason();
        }
        out << ", " << s.candidates << " candidates)";
        return out.str();
      });
}

// SelectionResult: the four legs at one pose.
void BindSelectionResult(py::module_& m) {
  py::class_<SelectionResult>(m, "SelectionResult",
                              "The selection for all four legs at one body pose; index it with a "
                              "leg name: result['LF'].")
      .def_readonly("pose", &SelectionResult::pose, "The body pose (BodyPose2).")
      .def_readonly("body_z", &SelectionResult::body_z_W,
                    "Body centre height used for the reachability check [m].")
      .def_property_readonly(
          "legs",
          [](const py::object& self) {
            const auto& r = self.cast<const SelectionResult&>();
            py::dict d;
            for (Leg leg : kAllLegs) {
              d[py::str(std::string(LegName(leg)))] =
                  py::cast(&r.ForLeg(leg), py::return_value_policy::reference_internal, self);
            }
            return d;
          },
          "{'LF': LegSelection, 'RF': ..., 'LB': ..., 'RB': ...}.")
      .def(
          "__getitem__",
          [](const SelectionResult& r, const py::object& leg) -> const LegSelection& {
            return r.ForLeg(LegArg(leg));
          },
          py::return_value_policy::reference_internal, py::arg("leg"),
          "The LegSelection of `leg` ('LF', 'RF', 'LB', 'RB').")
      .def_property_readonly(
          "chosen",
          [](const SelectionResult& r) {
            py::array_t<double> a({py::ssize_t{4}, py::ssize_t{2}});
            auto o = a.mutable_unchecked<2>();
            for (const Leg leg : kAllLegs) {
              const RegionCell* c = Chosen(r.legs[leg]);
              o(LegIndex(leg), 0) = c ? c->p_W.x() : kNaN;
              o(LegIndex(leg), 1) = c ? c->p_W.y() : kNaN;
            }
            return a;
          },
          "Chosen footholds, shape (4, 2) [m] in LEGS order; a row of NaN where a leg has no "
          "choice (see its no_choice_reason).")
      .def("__repr__", [](const SelectionResult& r) {
        std::ostringstream out;
        out << "SelectionResult(";
        for (const LegSelection& s : r.legs) {
          out << LegName(s.leg) << ": ";
          if (const RegionCell* c = Chosen(s)) {
            out << "(" << c->p_W.x() << ", " << c->p_W.y() << ")";
          } else {
            out << "none";
          }
          out << (s.leg == Leg::kRB ? ")" : ", ");
        }
        return out.str();
      });
}

// select_footholds: the selection of Section 6.1.
void BindSelectFootholds(py::module_& m) {
  m.def(
      "select_footholds",
      [](const ElevationMap& map, const py::object& weights, const py::object& center,
         std::optional<double> heading_deg, std::optional<double> heading_rad,
         const std::string& mode, const py::object& model, const py::object& feature_map,
         double ahead_m, double behind_m, double side_m, double curvature_limit,
         double average_radius_m, bool check_reachability, std::optional<double> body_z,
         double max_slope_deg, double max_height_spread_m, std::optional<double> spread_radius_m,
         bool allow_filled, double pitch_deg, double roll_deg, bool check_legs,
         double stance_travel_m, const py::object& radii_m, bool fit_body, bool support_spread) {
        BodyPose2 pose = PoseArgs(center, heading_deg, heading_rad);
        if (support_spread && !check_legs) {
          throw InputError(
              "support_spread: it is the leg check's; it cannot be given with check_legs=False");
        }
        if (fit_body && (pitch_deg != 0.0 || roll_deg != 0.0 || body_z)) {
          throw InputError(
              "fit_body: it chooses the pitch, roll and body height; give none of "
              "pitch_deg, roll_deg and body_z with it");
        }
        pose.pitch_rad = DegToRad(pitch_deg);
        pose.roll_rad = DegToRad(roll_deg);
        const CostWeights w = WeightsArg(weights);
        const RobotModel r = ModelArg(model);
        SelectionOptions options;
        options.mode = ParseSelectionMode(mode, "mode");
        options.ahead_m = ahead_m;
        options.behind_m = behind_m;
        options.side_m = side_m;
        options.curvature_limit = curvature_limit;
        options.average_radius_m = average_radius_m;
        options.check_reachability = check_reachability;
        options.body_z_W = body_z;
        options.max_slope_deg = max_slope_deg;
        options.max_height_spread_m = max_height_spread_m;
        options.spread_radius_m = spread_radius_m;
        options.allow_filled = allow_filled;
        if (!radii_m.is_none()) options.features = RadiiArg(radii_m);
        const FeatureMap* features = nullptr;
        if (!feature_map.is_none()) {
          if (!py::isinstance<FeatureMap>(feature_map)) {
            throw InputError("feature_map: expected a foothold.FeatureMap or None, got " +
                             std::string(py::repr(feature_map)));
          }
          features = feature_map.cast<const FeatureMap*>();
          RequireSameGrid(map.geometry(), features->geometry(), "feature_map");
          if (!radii_m.is_none() && options.features.radii_m != features->options().radii_m) {
            throw InputError(
                "radii_m: the feature_map was computed at other radii; give one of "
                "radii_m and feature_map, or the feature_map's radii");
          }
          options.features = features->options();
        }
        WarnIfRadiiTooSmall(options.features, map);
        CheckedSelectionOptions checked;
        checked.check = LegCheckOptionsForFoot(r);  // the support in the foot's radii
        if (support_spread) checked.check.support_spread_sigmas = kSupportSpreadSigmasOn;
        checked.stance_travel_m = stance_travel_m;
        py::gil_scoped_release release;
        if (fit_body) {
          const BodyFit fit = FitBodyPose(r, map, pose, options);
          pose = fit.pose;
          options.body_z_W = fit.body_z_W;
        }
        if (!check_legs) return SelectFootholds(r, map, w, pose, options, features);
        return SelectFootholdsChecked(r, map, w, pose, options, checked, features).selection;
      },
      py::arg("emap"), py::arg("weights"), py::arg("center"), py::kw_only(),
      py::arg("heading_deg") = py::none(), py::arg("heading_rad") = py::none(),
      py::arg("mode") = "rect", py::arg("model") = py::none(), py::arg("feature_map") = py::none(),
      py::arg("ahead_m") = SelectionOptions{}.ahead_m,
      py::arg("behind_m") = SelectionOptions{}.behind_m,
      py::arg("side_m") = SelectionOptions{}.side_m,
      py::arg("curvature_limit") = SelectionOptions{}.curvature_limit,
      py::arg("average_radius_m") = SelectionOptions{}.average_radius_m,
      py::arg("check_reachability") = true, py::arg("body_z") = py::none(),
      py::arg("max_slope_deg") = SelectionOptions{}.max_slope_deg,
      py::arg("max_height_spread_m") = SelectionOptions{}.max_height_spread_m,
      py::arg("spread_radius_m") = py::none(), py::arg("allow_filled") = false,
      py::arg("pitch_deg") = 0.0, py::arg("roll_deg") = 0.0, py::arg("check_legs") = true,
      py::arg("stance_travel_m") = CheckedSelectionOptions{}.stance_travel_m,
      py::arg("radii_m") = py::none(), py::arg("fit_body") = false,
      py::arg("support_spread") = false,
      "Selects a foothold per leg (Section 6.1) on `emap` around the default footholds of the "
      "body at `center` (x, y) [m] with exactly one of heading_deg [deg] / heading_rad [rad], as "
      "`foothold select` does: with check_legs=True (the default) the best candidate whose leg "
      "clears the map over the stance of stance_travel_m [m] (docs/LEG_CHECK.md; "
      "support_spread=True: each cell's height there minus and plus two standard deviations of "
      "its points, as `select --support-spread on`; "
      "select_footholds_checked also returns each leg's check), with check_legs=False the best "
      "by cost alone, the paper's selection, which may be a foothold the leg cannot keep. weights: "
      "CostWeights, 'paper', 'default', a weights file or a "
      "(4, 11) array. mode: 'rect' (the rectangle) or 'line' (the line along D). Rectangle "
      "ahead_m / behind_m / side_m [m] (0.15 / 0.05 / 0.10), curvature_limit (0.16, Section "
      "4.1), average_radius_m [m] (0.02), check_reachability (Table 2 limits), body_z: body "
      "centre height [m] for reachability (default: the ground under the four default footholds "
      "+ body_height). max_slope_deg (35), max_height_spread_m (0.03) over spread_radius_m "
      "(default the foot radius), allow_filled (False: hole-filled cells are excluded), "
      "pitch_deg / roll_deg: trunk attitude [deg] (docs/SELECTION.md); fit_body=True chooses "
      "them and body_z from the terrain as `foothold select --fit-body` (the result's pose and "
      "body_z are the fit's; docs/SELECTION.md, \"The body over the terrain\"). feature_map: a "
      "FeatureMap "
      "of this map (else the PCA is computed for the "
      "region's cells only). radii_m: the two PCA radii (R1, R2) [m] as `foothold select "
      "--radii` (default the paper's 0.02, 0.05 m, or the feature_map's); on a map whose cells "
      "are wider than R1 use about 1 and 2.5 cells (docs/FEATURES.md, \"Minimum data, "
      "stated\"). The GIL is released. Returns a SelectionResult; raises InputError "
      "when the body is off the map or an option is bad.");
}

// select_footholds_checked: the selection with the leg check.
void BindSelectFootholdsChecked(py::module_& m) {
  m.def(
      "select_footholds_checked",
      [](const ElevationMap& map, const py::object& weights, const py::object& center,
         std::optional<double> heading_deg, std::optional<double> heading_rad,
         const std::string& mode, const py::object& model, double stance_travel_m,
         bool support_spread) {
        const BodyPose2 pose = PoseArgs(center, heading_deg, heading_rad);
        const CostWeights w = WeightsArg(weights);
        const RobotModel r = ModelArg(model);
        SelectionOptions options;
        options.mode = ParseSelectionMode(mode, "mode");
        WarnIfRadiiTooSmall(options.features, map);
        CheckedSelectionOptions checked;
        checked.check = LegCheckOptionsForFoot(r);  // the support in the foot's radii
        if (support_spread) checked.check.support_spread_sigmas = kSupportSpreadSigmasOn;
        checked.stance_travel_m = stance_travel_m;
        CheckedSelectionResult result;
        {
          py::gil_scoped_release release;
          result = SelectFootholdsChecked(r, map, w, pose, options, checked);
        }
        py::dict checks;
        for (const Leg leg : kAllLegs) {
          const LegCheckSearch& c = result.CheckOf(leg);
          const LegSelection& sel = result.selection.ForLeg(leg);
          py::dict d;
          d["outcome"] = std::string(LegCheckOutcomeName(c.outcome));
          py::dict by_reason;
          by_reason["support"] = c.rejected.support;
          by_reason["unreachable"] = c.rejected.unreachable;
          by_reason["thigh"] = c.rejected.thigh;
          by_reason["shank"] = c.rejected.shank;
          d["rejected"] = c.rejected.total();
          d["by_reason"] = by_reason;
          d["unchecked"] = c.unchecked
                               ? py::cast(std::array<double, 2>{sel.cells[*c.unchecked].p_W.x(),
                                                                sel.cells[*c.unchecked].p_W.y()})
                               : py::none();
          d["fallback_clearance_m"] = c.fallback_clearance_m;
          d["first_reason"] = c.first_reason;
          checks[py::str(std::string(LegName(leg)))] = d;
        }
        return py::make_tuple(py::cast(std::move(result.selection)), checks);
      },
      py::arg("emap"), py::arg("weights"), py::arg("center"), py::kw_only(),
      py::arg("heading_deg") = py::none(), py::arg("heading_rad") = py::none(),
      py::arg("mode") = "rect", py::arg("model") = py::none(),
      py::arg("stance_travel_m") = CheckedSelectionOptions{}.stance_travel_m,
      py::arg("support_spread") = false,
      "select_footholds with the leg check of `foothold select --check-legs` (docs/LEG_CHECK.md): "
      "candidates best first, the first whose leg clears the map at the selection pose and "
      "+-stance_travel_m/2 [m] along D (default 0.20, the walk's stride) wins; support_spread as "
      "in select_footholds. Returns "
      "(SelectionResult whose chosen footholds are the checked ones, {leg: {'outcome', "
      "'rejected', 'by_reason': {support, unreachable, thigh, shank}, 'unchecked': the plain "
      "choice (x, y) [m] or None, 'fallback_clearance_m', 'first_reason'}}). The GIL is released "
      "during the selection.");
}

}  // namespace

void BindSelect(py::module_& m) {
  BindVerdictNames(m);
  BindLegSelection(m);
  BindSelectionResult(m);
  BindSelectFootholds(m);
  BindSelectFootholdsChecked(m);
}

}  // namespace foothold::python
