// cost: the per-leg weight vectors W (Eq. 21), the cost W^T xi (Eq. 22), the paper's Table 4
// preset and the weights JSON file (docs/LEARNING.md).
#include <string>

#include "foothold/core/error.h"
#include "foothold/cost/cost_weights.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

py::array_t<double> WeightsToArray(const CostWeights& w) {
  py::array_t<double> a({py::ssize_t{4}, py::ssize_t{kFeatureCount}});
  auto o = a.mutable_unchecked<2>();
  for (int l = 0; l < 4; ++l) {
    for (int k = 0; k < kFeatureCount; ++k) o(l, k) = w.legs[static_cast<std::size_t>(l)](k);
  }
  return a;
}

void SetWeightsFromArray(CostWeights& w, const py::object& array, const char* name) {
  const DoubleArray a = RequireArray(array, name, {4, kFeatureCount}, "(4, 11)");
  RequireFinite(a, name);
  auto in = a.unchecked<2>();
  for (int l = 0; l < 4; ++l) {
    for (int k = 0; k < kFeatureCount; ++k) w.legs[static_cast<std::size_t>(l)](k) = in(l, k);
  }
}

}  // namespace

CostWeights WeightsArg(const py::handle& obj, const char* name) {
  if (py::isinstance<CostWeights>(obj)) return obj.cast<CostWeights>();
  if (py::isinstance<py::str>(obj)) return LoadWeightsOrPreset(obj.cast<std::string>());
  CostWeights w;
  SetWeightsFromArray(w, py::reinterpret_borrow<py::object>(obj), name);
  return w;
}

void BindCost(py::module_& m) {
  py::class_<CostWeights>(m, "CostWeights",
                          "The cost-function weights W of the four legs (Eq. 21) in the raw "
                          "feature units of FEATURE_NAMES (curvature dimensionless, angles in "
                          "degrees, positions in metres), plus the metadata of a weights file.")
      .def(py::init(
               [](const py::object& weights, const std::string& source, const std::string& units) {
                 CostWeights w;
                 SetWeightsFromArray(w, weights, "weights");
                 w.source = source;
                 w.units = units;
                 return w;
               }),
           py::arg("weights"), py::arg("source") = "", py::arg("units") = "",
           "CostWeights(weights, source='', units=''): weights of shape (4, 11), rows in LEGS "
           "order (LF, RF, LB, RB), columns in FEATURE_NAMES order.")
      .def_static("paper", &PaperWeights,
                  "The paper's Table 4, applied as published (its feature units are not stated "
                  "in the paper; read here as the raw units).")
      .def_static("load", &LoadWeights, py::arg("path"),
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
          "W as a (4, 11) float64 array (a copy): rows LF, RF, LB, RB; columns FEATURE_NAMES.")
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
            const WeightVector& v = w.ForLeg(LegArg(leg));
            py::array_t<double> a(kFeatureCount);
            for (int k = 0; k < kFeatureCount; ++k) a.mutable_at(k) = v(k);
            return a;
          },
          py::arg("leg"), "W of `leg`, shape (11,).")
      .def(
          "cost",
          [](const CostWeights& w, const py::object& leg, const py::object& xi) -> py::object {
            const Leg l = LegArg(leg);
            bool single = false;
            const DoubleArray a = RequireRows(xi, "xi", kFeatureCount, &single);
            py::array_t<double> out(a.shape(0));
            for (py::ssize_t r = 0; r < a.shape(0); ++r) {
              const FeatureVector v = Eigen::Map<const FeatureVector>(a.data(r, 0));
              out.mutable_at(r) = w.Cost(l, v);
            }
            if (single) return py::float_(out.at(0));
            return out;
          },
          py::arg("leg"), py::arg("xi"),
          "C_foot = W_leg^T xi (Eq. 22), lower is better, for xi of shape (11,) -> float or "
          "(N, 11) -> (N,), in raw feature units. NaN entries give NaN.")
      .def("__repr__",
           [](const CostWeights& w) { return "CostWeights(source='" + w.source + "')"; });
}

}  // namespace foothold::python
