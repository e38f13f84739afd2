// learn: expert-ordered groups of four candidates (Eq. 23-24, docs/LEARNING.md), their pairwise
// ordering accuracy (Table 5) and the ranking SVM that learns the weights (Section 5.2), as
// `foothold train` and `foothold evaluate` use them (docs/LEARNING.md).
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/planning/cost_weights.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

/// A list of label groups and the name of where they came from (a file path, or "arrays").
struct LabelGroupSet {
  std::vector<LabelGroup> groups;
  std::string origin;
};

LabelGroupSet FromArrays(const py::object& legs, const py::object& order,
                         const py::object& features, const std::string& feature_set) {
  const FeatureSet& fs = FeatureSet::ByName(feature_set, "feature_set");
  const int n = fs.size();
  if (!py::isinstance<py::sequence>(legs) || py::isinstance<py::str>(legs)) {
    throw InputError("legs: expected a sequence of leg names ('LF', 'RF', 'LB', 'RB')");
  }
  const py::sequence leg_list = py::reinterpret_borrow<py::sequence>(legs);
  const auto g = static_cast<long>(py::len(leg_list));
  const std::string shape = "(G, 4, " + std::to_string(n) + ") with G = len(legs) for the " +
                            std::string(fs.name()) + " feature set";
  const DoubleArray f = RequireArray(features, "features", {g, kGroupSize, n}, shape.c_str());
  RequireFinite(f, "features");
  const DoubleArray o = RequireArray(order, "order", {g, kGroupSize}, "(G, 4) with G = len(legs)");
  LabelGroupSet set;
  set.origin = "arrays";
  set.groups.resize(static_cast<std::size_t>(g));
  auto fin = f.unchecked<3>();
  auto oin = o.unchecked<2>();
  for (long k = 0; k < g; ++k) {
    LabelGroup& group = set.groups[static_cast<std::size_t>(k)];
    group.leg = LegArg(leg_list[static_cast<std::size_t>(k)], "legs");
    group.feature_set = &fs;
    for (int c = 0; c < kGroupSize; ++c) {
      const double v = oin(k, c);
      if (v != static_cast<double>(static_cast<int>(v))) {
        throw InputError("order: row " + std::to_string(k) + " holds a non-integer index " +
                         std::to_string(v));
      }
      group.order[static_cast<std::size_t>(c)] = static_cast<int>(v);
      group.features[static_cast<std::size_t>(c)].resize(n);
      for (int j = 0; j < n; ++j) group.features[static_cast<std::size_t>(c)](j) = fin(k, c, j);
    }
    // The library's own checks of a group (order a permutation of 0..3) via its JSON form.
    try {
      LabelGroupFromJson(LabelGroupToJson(group), "group " + std::to_string(k));
    } catch (const InputError& e) {
      throw InputError("order/features: group " + std::to_string(k) + ": " + e.what());
    }
  }
  return set;
}

py::dict CountsToDict(const PairwiseCounts& c) {
  py::dict d;
  d["groups"] = c.groups;
  d["pairs"] = c.pairs;
  d["correct"] = c.correct;
  d["accuracy"] = c.accuracy() ? py::object(py::float_(*c.accuracy())) : py::object(py::none());
  return d;
}

std::vector<Leg> LegsArg(const py::object& legs) {
  if (legs.is_none()) return {kAllLegs.begin(), kAllLegs.end()};
  if (py::isinstance<py::str>(legs)) return {LegArg(legs, "legs")};
  std::vector<Leg> out;
  for (const py::handle item : legs) {
    const Leg leg = LegArg(item, "legs");
    for (Leg seen : out) {
      if (seen == leg)
        throw InputError("legs: leg " + std::string(LegName(leg)) + " is listed twice");
    }
    out.push_back(leg);
  }
  return out;
}

}  // namespace

void BindLearn(py::module_& m) {
  py::class_<LabelGroupSet>(m, "LabelGroups",
                            "Expert-ordered groups of four candidate footholds (Eq. 23-24): per "
                            "group a leg, the 4 feature vectors xi (Eq. 20, raw units) and the "
                            "order of the candidates from best to worst.")
      .def(py::init(&FromArrays), py::arg("legs"), py::arg("order"), py::arg("features"),
           py::arg("feature_set") = "paper",
           "LabelGroups(legs, order, features, feature_set='paper'): legs a sequence of G leg "
           "names, order (G, 4) integer permutations of 0..3 (best first), features (G, 4, n) "
           "in the order of FEATURE_SETS[feature_set] (n = 11 for 'paper', 16 for 'extended') "
           "and raw units. Raises InputError naming the bad argument or group.")
      .def_static(
          "read",
          [](const std::string& path) {
            LabelGroupSet set;
            set.groups = ReadLabelGroups(path);
            set.origin = path;
            return set;
          },
          py::arg("path"),
          "Reads a label file (JSON Lines, docs/LEARNING.md); InputError naming the file and line.")
      .def(
          "save",
          [](const LabelGroupSet& s, const std::string& path) { WriteLabelGroups(path, s.groups); },
          py::arg("path"), "Writes the groups as JSON Lines atomically.")
      .def_readonly("origin", &LabelGroupSet::origin,
                    "Where the groups came from: the file path, or 'arrays'.")
      .def("__len__", [](const LabelGroupSet& s) { return s.groups.size(); })
      .def_property_readonly(
          "legs",
          [](const LabelGroupSet& s) {
            py::list l;
            for (const LabelGroup& g : s.groups) l.append(std::string(LegName(g.leg)));
            return l;
          },
          "Leg name of every group (a list of G strings).")
      .def_property_readonly(
          "order",
          [](const LabelGroupSet& s) {
            py::array_t<std::int64_t> a(
                {static_cast<py::ssize_t>(s.groups.size()), py::ssize_t{kGroupSize}});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < s.groups.size(); ++k) {
              for (int c = 0; c < kGroupSize; ++c)
                o(k, c) = s.groups[k].order[static_cast<std::size_t>(c)];
            }
            return a;
          },
          "Candidate indices from best to worst, shape (G, 4) int64.")
      .def_property_readonly(
          "feature_set",
          [](const LabelGroupSet& s) { return std::string(CommonFeatureSet(s.groups).name()); },
          "The feature set every group carries ('paper' when they differ or there are none).")
      .def_property_readonly(
          "features",
          [](const LabelGroupSet& s) {
            const FeatureSet& fs = CommonFeatureSet(s.groups);
            const std::vector<LabelGroup> groups = ProjectGroups(s.groups, fs, s.origin);
            const int n = fs.size();
            py::array_t<double> a(
                {static_cast<py::ssize_t>(groups.size()), py::ssize_t{kGroupSize}, py::ssize_t{n}});
            auto o = a.mutable_unchecked<3>();
            for (std::size_t k = 0; k < groups.size(); ++k) {
              for (int c = 0; c < kGroupSize; ++c) {
                for (int j = 0; j < n; ++j)
                  o(k, c, j) = groups[k].features[static_cast<std::size_t>(c)](j);
              }
            }
            return a;
          },
          "The feature vectors of the 4 candidates of every group, shape (G, 4, n) in the order "
          "of FEATURE_SETS[feature_set], raw units.")
      .def(
          "project",
          [](const LabelGroupSet& s, const std::string& feature_set) {
            LabelGroupSet out;
            out.groups =
                ProjectGroups(s.groups, FeatureSet::ByName(feature_set, "feature_set"), s.origin);
            out.origin = s.origin;
            return out;
          },
          py::arg("feature_set"),
          "The groups reduced to the features of `feature_set` (e.g. 'paper' from 'extended'); "
          "InputError naming the group and the missing feature when a group lacks one.")
      .def(
          "of_leg",
          [](const LabelGroupSet& s, const py::object& leg) {
            LabelGroupSet out;
            out.groups = GroupsOfLeg(s.groups, LegArg(leg));
            out.origin = s.origin;
            return out;
          },
          py::arg("leg"), "The groups of `leg`, in file order (a new LabelGroups).")
      .def("__repr__", [](const LabelGroupSet& s) {
        return "LabelGroups(" + std::to_string(s.groups.size()) + " groups from " + s.origin + ")";
      });

  m.def(
      "read_label_groups",
      [](const std::string& path) {
        LabelGroupSet set;
        set.groups = ReadLabelGroups(path);
        set.origin = path;
        return set;
      },
      py::arg("path"), "Same as LabelGroups.read(path).");

  m.def(
      "pairwise_accuracy",
      [](const LabelGroupSet& groups, const py::object& weights) {
        const CostWeights w = WeightsArg(weights);
        const PairwiseReport report = EvaluatePairwise(groups.groups, w);
        py::dict d;
        for (Leg leg : kAllLegs)
          d[py::str(std::string(LegName(leg)))] = CountsToDict(report.ForLeg(leg));
        return d;
      },
      py::arg("groups"), py::arg("weights"),
      "Pairwise ordering accuracy (Section 5.2, Table 5): of the 6 ordered pairs of every "
      "group, those whose better candidate has a strictly lower cost W^T xi. weights: "
      "CostWeights, 'paper', 'default', a file or a (4, 11) array. Returns {leg: {'groups', "
      "'pairs', 'correct', 'accuracy'}} with accuracy a fraction in [0, 1] (None without "
      "groups), as `foothold evaluate` reports.");

  m.def(
      "train_weights",
      [](const LabelGroupSet& groups, const py::object& legs, int folds, std::uint64_t seed,
         const py::object& c_grid, int min_groups, const py::object& base,
         const py::object& features) {
        RankingSvmOptions options;
        options.folds = folds;
        options.seed = seed;
        options.min_groups = min_groups;
        if (!c_grid.is_none()) {
          const DoubleArray c = RequireArray(c_grid, "c_grid", {-1}, "(K,)");
          options.c_grid.assign(c.data(), c.data() + c.size());
          for (double v : options.c_grid) {
            if (!(v > 0.0) || !std::isfinite(v))
              throw InputError("c_grid: every C must be a finite number > 0, got " +
                               std::to_string(v));
          }
        }
        if (folds < 2) throw InputError("folds: must be at least 2, got " + std::to_string(folds));
        const std::vector<Leg> trained = LegsArg(legs);
        const FeatureSet& set = features.is_none()
                                    ? CommonFeatureSet(groups.groups)
                                    : FeatureSet::ByName(features.cast<std::string>(), "features");
        const std::vector<LabelGroup> projected = ProjectGroups(groups.groups, set, groups.origin);
        CostWeights weights = CostWeights::Zero(set);
        if (trained.size() < kAllLegs.size()) {
          if (base.is_none()) {
            throw InputError(
                "legs: training a subset of the legs needs base= (CostWeights, 'paper' or a "
                "file) to supply the others; a weights set always holds all four legs");
          }
          weights = WeightsArg(base, "base");
          if (&weights.feature_set() != &set) {
            throw InputError("base: weights of the " + std::string(weights.feature_set().name()) +
                             " feature set; the legs trained here use the " +
                             std::string(set.name()) + " set");
          }
        } else if (!base.is_none()) {
          throw InputError("base: unused, every leg is trained");
        }
        if (groups.groups.empty())
          throw InputError("groups: '" + groups.origin + "' holds no groups");
        std::vector<LegTrainingResult> results;
        {
          py::gil_scoped_release release;
          for (Leg leg : trained)
            results.push_back(TrainLegWeights(projected, leg, options, groups.origin));
        }
        // The weights file `foothold train` writes: trained legs, source, units, report.
        nlohmann::json training = nlohmann::json::object();
        training["labels"] = groups.origin;
        training["folds"] = options.folds;
        training["seed"] = options.seed;
        training["c_grid"] = options.c_grid;
        nlohmann::json legs_json = nlohmann::json::object();
        for (const auto& r : results) {
          weights.ForLeg(r.leg) = r.fit.weights;
          legs_json[std::string(LegName(r.leg))] = LegTrainingResultToJson(r);
        }
        training["legs"] = legs_json;
        weights.source = "train:" + groups.origin;
        weights.units = set.needs_leg_features()
                            ? std::string(kRawFeatureUnits) + "; " + std::string(kLegFeatureUnits)
                            : std::string(kRawFeatureUnits);
        weights.training = training;
        py::dict report;  // in the order the legs were trained (LEGS order by default)
        for (const auto& r : results) {
          report[py::str(std::string(LegName(r.leg)))] =
              JsonToPython(LegTrainingResultToJson(r).dump());
        }
        return py::make_tuple(weights, report);
      },
      py::arg("groups"), py::kw_only(), py::arg("legs") = py::none(),
      py::arg("folds") = RankingSvmOptions{}.folds, py::arg("seed") = RankingSvmOptions{}.seed,
      py::arg("c_grid") = py::none(), py::arg("min_groups") = RankingSvmOptions{}.min_groups,
      py::arg("base") = py::none(), py::arg("features") = py::none(),
      "Learns the per-leg weights W (Eq. 21) with a linear ranking SVM, C chosen by K-fold "
      "cross-validation over whole groups (Section 5.2, docs/LEARNING.md), as `foothold train` "
      "does. legs: None (all four) or a subset (then base= supplies the others); folds: K "
      "(default 5); seed: fold shuffle seed; c_grid: C values (default 1e-3 ... 1e3 by "
      "decades); min_groups: fewest groups per leg (10); features: 'paper', 'extended' or 'rules' "
      "(default: the set every group carries). The GIL is released. Returns "
      "(CostWeights, report) where report[leg] has 'groups', 'C', 'cv_accuracy', 'cv_std', "
      "'train_accuracy', 'cv_grid' (accuracies are fractions). Raises InputError for too few "
      "groups or bad options.");
}

}  // namespace foothold::python
