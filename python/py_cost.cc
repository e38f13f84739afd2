// cost: the per-leg weight vectors W (Eq. 21), the cost W^T xi (Eq. 22), the paper's Table 4
// preset and the weights JSON file (docs/LEARNING.md).
#include <string>

#include "foothold/base/error.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/feature_set.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

// A boosted model has trees, not weight vectors: InputError naming `what`.
void RequireLinear(const CostWeights& w, const char* what) {
  if (w.is_boosted()) {
    throw InputError(std::string(what) +
                     ": a boosted model (docs/LEARNING.md, \"The boosted "
                     "ranker\") has no weight vectors; its cost is cost(leg, xi)");
  }
}

py::array_t<double> WeightsToArray(const CostWeights& w) {
  RequireLinear(w, "weights");
  const int n = w.feature_set().size();
  py::array_t<double> a({py::ssize_t{4}, py::ssize_t{n}});
  auto o = a.mutable_unchecked<2>();
  for (const Leg leg : kAllLegs) {
    for (int k = 0; k < n; ++k) o(LegIndex(leg), k) = w.legs[leg](k);
  }
  return a;
}

// Sets W from an array of shape (4, n), n the size of the weights' feature set.
void SetWeightsFromArray(CostWeights& w, const py::object& array, const char* name) {
  const int n = w.feature_set().size();
  const std::string shape = "(4, " + std::to_string(n) + ") for the " +
                            std::string(w.feature_set().name()) + " feature set";
  const DoubleArray a = RequireArray(array, name, {4, n}, shape.c_str());
  RequireFinite(a, name);
  auto in = a.unchecked<2>();
  for (const Leg leg : kAllLegs) {
    w.legs[leg].resize(n);
    for (int k = 0; k < n; ++k) w.legs[leg](k) = in(LegIndex(leg), k);
  }
  w.boosted.reset();  // weight vectors set: the cost is W^T xi again
}

}  // namespace

CostWeights WeightsArg(const py::handle& obj, const char* name) {
  if (py::isinstance<CostWeights>(obj)) return obj.cast<CostWeights>();
  if (py::isinstance<py::str>(obj)) return LoadWeightsOrPreset(obj.cast<std::string>());
  CostWeights w;  // an array: the paper set's (4, 11)
  SetWeightsFromArray(w, py::reinterpret_borrow<py::object>(obj), name);
  return w;
}

void BindCost(py::module_& m) {
  py::class_<CostWeights>(m, "CostWeights",
                          "The cost-function weights W of the four legs (Eq. 21) over a feature "
                          "set (`features`, `feature_names`) in raw feature units (curvature "
                          "dimensionless, angles in degrees, lengths in metres, areas in square "
                          "metres), plus the metadata of a weights file.")
      .def(py::init([](const py::object& weights, const std::string& source,
                       const std::string& units, const std::string& features) {
             CostWeights w = CostWeights::Zero(FeatureSet::ByName(features, "features"));
             SetWeightsFromArray(w, weights, "weights");
             w.source = source;
             w.units = units;
             return w;
           }),
           py::arg("weights"), py::arg("source") = "", py::arg("units") = "",
           py::arg("features") = "paper",
           "CostWeights(weights, source='', units='', features='paper'): weights of shape "
           "(4, n), rows in LEGS order (LF, RF, LB, RB), columns the names of the feature set "
           "`features` (FEATURE_SETS; 'paper': n = 11, FEATURE_NAMES; 'extended': n = 16; 'rules': "
           "n = 20).")
      .def_static("paper", &PaperWeights,
                  "The paper's Table 4, applied as published (its feature units are not stated "
                  "in the paper; read here as the raw units).")
      .def_static(
          "load", &LoadWeights, py::arg("path"),
          "Reads a weights JSON file (docs/LEARNING.md); InputError naming the file if it is "
          "missing or invalid.")
      .def_static(
          "preset", [](const std::string& spec) { return LoadWeightsOrPreset(spec); },
          py::arg("spec"),
          "Resolves a --weights value: 'paper' (Table 4), 'default' (the shipped weights file) "
          "or a weights file path.")
      .def(
          "save", [](const CostWeights& w, const std::string& path) { SaveWeights(path, w); },
          py::arg("path"),
          "Writes the weights JSON file atomically; numbers round-trip bit for bit.")
      .def(
          "to_json", [](const CostWeights& w) { return WeightsToJson(w).dump(2); },
          "The weights file's JSON text.")
      .def_property(
          "weights", &WeightsToArray,
          [](CostWeights& w, const py::object& a) { SetWeightsFromArray(w, a, "weights"); },
          "W as a (4, n) float64 array (a copy): rows LF, RF, LB, RB; columns feature_names.")
      .def_property_readonly(
          "model", [](const CostWeights& w) { return std::string(w.model_name()); },
          "'linear' (W^T xi, Eq. 22) or 'boosted' (a tree ensemble per leg, cost = -score; "
          "docs/LEARNING.md, \"The boosted ranker\").")
      .def_property_readonly(
          "features", [](const CostWeights& w) { return std::string(w.feature_set().name()); },
          "The feature set the weights multiply: 'paper', 'extended' or 'rules'.")
      .def_property_readonly(
          "feature_names",
          [](const CostWeights& w) {
            py::tuple t(static_cast<std::size_t>(w.feature_set().size()));
            for (int k = 0; k < w.feature_set().size(); ++k)
              t[static_cast<std::size_t>(k)] = std::string(w.feature_set().at(k).name);
            return t;
          },
          "The names of the weights' columns (docs/FEATURES.md, \"Feature sets\").")
      .def_readwrite("source", &CostWeights::source,
                     "Where the weights come from, e.g. 'paper:Table 4 ...' or 'train:FILE'.")
      .def_readwrite("units", &CostWeights::units, "Free text on the feature units expected.")
      .def_property_readonly(
          "training",
          [](const CostWeights& w) -> py::object {
            if (w.training.is_null()) return py::none();
            return JsonToPython(w.training.dump());
          },
          "The training report of a trained weights file (a dict), or None.")
      .def(
          "for_leg",
          [](const CostWeights& w, const py::object& leg) {
            RequireLinear(w, "for_leg");
            const WeightVector& v = w.ForLeg(LegArg(leg));
            py::array_t<double> a(v.size());
            for (Eigen::Index k = 0; k < v.size(); ++k) a.mutable_at(k) = v(k);
            return a;
          },
          py::arg("leg"), "W of `leg`, shape (n,), n = len(feature_names).")
      .def(
          "cost",
          [](const CostWeights& w, const py::object& leg, const py::object& xi) -> py::object {
            const Leg l = LegArg(leg);
            bool single = false;
            const int n = w.feature_set().size();
            const DoubleArray a = RequireRows(xi, "xi", n, &single);
            py::array_t<double> out(a.shape(0));
            for (py::ssize_t r = 0; r < a.shape(0); ++r) {
              const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(r, 0), n);
              out.mutable_at(r) = w.Cost(l, v);
            }
            if (single) return py::float_(out.at(0));
            return out;
          },
          py::arg("leg"), py::arg("xi"),
          "C_foot = W_leg^T xi (Eq. 22), lower is better, for xi of shape (n,) -> float or "
          "(N, n) -> (N,), n = len(feature_names), in raw feature units. NaN entries give NaN. "
          "For a boosted model (model == 'boosted') the negated score of the leg's trees, "
          "also lower is better; a NaN entry takes each split's missing side.")
      .def("__repr__",
           [](const CostWeights& w) { return "CostWeights(source='" + w.source + "')"; });
}

}  // namespace foothold::python
