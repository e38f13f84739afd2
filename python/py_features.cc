// features: the PCA normal and curvature of every cell for the two radii (Section 3.2, Eq. 12-18)
// and the 11-D feature vector xi (Eq. 20, docs/FEATURES.md). Definitions: docs/FEATURES.md.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "foothold/base/error.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/terrain_features.h"
#include "foothold/planning/feature_set.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/robot/default_footholds.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fills a (rows, cols, 2, ...) array from f(PcaResult, radius index, out pointer).
template <typename T, typename F>
py::array_t<T> PerCellRadius(const FeatureMap& fm, std::vector<py::ssize_t> trailing, F f) {
  std::vector<py::ssize_t> shape{fm.geometry().rows, fm.geometry().cols, kFeatureRadiusCount};
  py::ssize_t per = 1;
  for (py::ssize_t t : trailing) {
    shape.push_back(t);
    per *= t;
  }
  py::array_t<T> a(shape);
  T* out = a.mutable_data();
  const std::size_t cells = fm.geometry().cell_count();
  // Row-major linear cell index j * cols + i is also the (rows, cols) order of the array.
  for (std::size_t c = 0; c < cells; ++c) {
    for (int k = 0; k < kFeatureRadiusCount; ++k) {
      f(fm.at_linear(c, k), k, out + (c * kFeatureRadiusCount + static_cast<std::size_t>(k)) * per);
    }
  }
  return a;
}

struct FeatureRequest {
  CellIndex cell;
  Eigen::Vector2d p_W_default;
  double heading_rad;
  const FeatureMap* features;
};

FeatureRequest ParseRequest(const ElevationMap& map, const py::object& cell, const py::object& leg,
                            const py::object& center, std::optional<double> heading_deg,
                            std::optional<double> heading_rad, const py::object& model,
                            const py::object& feature_map) {
  FeatureRequest r;
  r.cell = CellOnGrid(cell, map.geometry());
  const BodyPose2 pose = PoseArgs(center, heading_deg, heading_rad);
  r.p_W_default = DefaultFoothold(ModelArg(model), pose, LegArg(leg));
  r.heading_rad = pose.heading_rad;
  r.features = nullptr;
  if (!feature_map.is_none()) {
    if (!py::isinstance<FeatureMap>(feature_map)) {
      throw InputError("feature_map: expected a foothold.FeatureMap or None, got " +
                       std::string(py::repr(feature_map)));
    }
    r.features = feature_map.cast<const FeatureMap*>();
    RequireSameGrid(map.geometry(), r.features->geometry(), "feature_map");
  }
  return r;
}

FeatureEvaluation Evaluate(const ElevationMap& map, const FeatureRequest& r) {
  if (r.features) return EvaluateFeatures(map, *r.features, r.cell, r.p_W_default, r.heading_rad);
  return EvaluateFeaturesOnDemand(map, r.cell, r.p_W_default, r.heading_rad);
}

constexpr const char* kRequestDoc =
    "cell: (i, j) on the map; leg: 'LF', 'RF', 'LB' or 'RB' (its default foothold p_d, Eq. 4, "
    "is computed from `center` (x, y) [m] and the heading, exactly one of heading_deg [deg] / "
    "heading_rad [rad], as `foothold probe --leg --center --heading` does); model: RobotModel or "
    "None (the paper's robot); feature_map: a FeatureMap of this map to take the PCA from, or "
    "None to compute the cell's PCA on demand (the same numbers). ";

}  // namespace

void BindFeatures(py::module_& m) {
  py::tuple names(kFeatureCount);
  for (int k = 0; k < kFeatureCount; ++k)
    names[static_cast<std::size_t>(k)] = std::string(kFeatureNames[static_cast<std::size_t>(k)]);
  m.attr("FEATURE_NAMES") = names;
  // Every feature set by name: the registry's lists (docs/FEATURES.md, "Feature sets").
  py::dict sets;
  for (const FeatureSet* set : FeatureSet::All()) {
    py::tuple t(static_cast<std::size_t>(set->size()));
    for (int k = 0; k < set->size(); ++k)
      t[static_cast<std::size_t>(k)] = std::string(set->at(k).name);
    sets[py::str(std::string(set->name()))] = t;
  }
  m.attr("FEATURE_SETS") = sets;
  py::dict units;
  for (const FeatureDefinition& f : FeatureRegistry()) {
    units[py::str(std::string(f.name))] = std::string(f.unit);
  }
  m.attr("FEATURE_UNITS") = units;
  py::tuple status_names(3);
  for (int s = 0; s < 3; ++s)
    status_names[static_cast<std::size_t>(s)] =
        std::string(PcaStatusName(static_cast<PcaStatus>(s)));
  m.attr("PCA_STATUS_NAMES") = status_names;

  py::class_<FeatureMap>(
      m, "FeatureMap",
      "PCA normal and curvature (Eq. 17-18) of every cell at two radii "
      "(Section 4.2: 2 cm and 5 cm). Arrays have shape (rows, cols, 2, ...): "
      "entry [j, i, k] is cell (i, j) at radius index k. Invalid entries "
      "(too few points or degenerate, docs/FEATURES.md, 'Validity') are NaN, never a "
      "default normal.")
      .def_property_readonly(
          "geometry", [](const FeatureMap& f) { return f.geometry(); },
          "The grid the features were computed on (GridGeometry).")
      .def_property_readonly(
          "radii_m",
          [](const FeatureMap& f) { return py::make_tuple(f.radius_m(0), f.radius_m(1)); },
          "The two PCA radii [m].")
      .def(
          "valid_count",
          [](const FeatureMap& f, int k) {
            if (k < 0 || k >= kFeatureRadiusCount)
              throw InputError("k: radius index must be 0 or 1, got " + std::to_string(k));
            return f.valid_count(k);
          },
          py::arg("k"), "Number of cells whose PCA at radius index k (0 or 1) is valid.")
      .def(
          "normals",
          [](const FeatureMap& f) {
            return PerCellRadius<double>(f, {3}, [](const PcaResult& r, int, double* o) {
              for (int d = 0; d < 3; ++d) o[d] = r.valid ? r.normal(d) : kNaN;
            });
          },
          "Unit normals (Eq. 17, n_z >= 0), shape (rows, cols, 2, 3), world frame; NaN where "
          "invalid.")
      .def(
          "curvature",
          [](const FeatureMap& f) {
            return PerCellRadius<double>(f, {}, [](const PcaResult& r, int, double* o) {
              *o = r.valid ? r.curvature : kNaN;
            });
          },
          "Curvature l1 / sqrt(l1^2 + l2^2 + l3^2) (Eq. 18), dimensionless, shape (rows, cols, "
          "2); NaN where invalid.")
      .def(
          "slope_deg",
          [](const FeatureMap& f) {
            return PerCellRadius<double>(f, {}, [](const PcaResult& r, int, double* o) {
              *o = r.valid ? SlopeDeg(r.normal) : kNaN;
            });
          },
          "Slope f2: angle between the normal and +z [deg], shape (rows, cols, 2); NaN where "
          "invalid.")
      .def(
          "valid",
          [](const FeatureMap& f) {
            return PerCellRadius<bool>(f, {},
                                       [](const PcaResult& r, int, bool* o) { *o = r.valid; });
          },
          "True where the PCA is valid, shape (rows, cols, 2) bool.")
      .def(
          "status",
          [](const FeatureMap& f) {
            return PerCellRadius<std::uint8_t>(f, {}, [](const PcaResult& r, int, std::uint8_t* o) {
              *o = static_cast<std::uint8_t>(r.status);
            });
          },
          "PCA status codes, shape (rows, cols, 2) uint8: 0 valid, 1 too few points (< 3), 2 "
          "degenerate; names in PCA_STATUS_NAMES.")
      .def(
          "point_counts",
          [](const FeatureMap& f) {
            return PerCellRadius<std::uint32_t>(
                f, {}, [](const PcaResult& r, int, std::uint32_t* o) { *o = r.points; });
          },
          "Points in each cell's neighbourhood (w of Eq. 12), shape (rows, cols, 2) uint32.")
      .def("__repr__", [](const FeatureMap& f) {
        return "FeatureMap(" + std::to_string(f.geometry().cols) + " x " +
               std::to_string(f.geometry().rows) + " cells, radii " +
               std::to_string(f.radius_m(0)) + ", " + std::to_string(f.radius_m(1)) + " m)";
      });

  m.def(
      "compute_feature_map",
      [](const ElevationMap& map, const py::object& radii_m, int threads) {
        const FeatureOptions options = RadiiArg(radii_m);
        if (threads < 0)
          throw InputError("threads: must be >= 0 (0 = all cores), got " + std::to_string(threads));
        py::gil_scoped_release release;
        return ComputeFeatureMapFast(map, options, threads);
      },
      py::arg("emap"), py::kw_only(), py::arg("radii_m") = py::make_tuple(0.02, 0.05),
      py::arg("threads") = 0,
      "PCA normal and curvature of every cell of `emap` for two radii [m] (default 2 cm and 5 "
      "cm, Section 4.2), from the map's point moments (the fast path; the GIL is released). "
      "threads: worker threads, 0 = all cores. Returns a FeatureMap.");

  m.def(
      "compute_feature_vector",
      [](const ElevationMap& map, const py::object& cell, const py::object& leg,
         const py::object& center, std::optional<double> heading_deg,
         std::optional<double> heading_rad, const py::object& model,
         const py::object& feature_map) -> py::object {
        const FeatureRequest r =
            ParseRequest(map, cell, leg, center, heading_deg, heading_rad, model, feature_map);
        std::optional<FeatureVector> xi;
        {
          py::gil_scoped_release release;
          xi = r.features
                   ? ComputeFeatureVector(map, *r.features, r.cell, r.p_W_default, r.heading_rad)
                   : ComputeFeatureVector(map, r.cell, r.p_W_default, r.heading_rad);
        }
        if (!xi) return py::none();
        py::array_t<double> a(kFeatureCount);
        for (int k = 0; k < kFeatureCount; ++k) a.mutable_at(k) = (*xi)(k);
        return a;
      },
      py::arg("emap"), py::arg("cell"), py::kw_only(), py::arg("leg"), py::arg("center"),
      py::arg("heading_deg") = py::none(), py::arg("heading_rad") = py::none(),
      py::arg("model") = py::none(), py::arg("feature_map") = py::none(),
      (std::string("The feature vector xi of Eq. 20 for candidate `cell` (p_c = its centre), "
                   "shape (11,) in FEATURE_NAMES order: curvature (dimensionless), slope, "
                   "concavity, uphill [deg] at 2 cm then 5 cm, distance, lateral, forward [m]; "
                   "None when any entry is invalid. ") +
       kRequestDoc)
          .c_str());

  m.def(
      "evaluate_features",
      [](const ElevationMap& map, const py::object& cell, const py::object& leg,
         const py::object& center, std::optional<double> heading_deg,
         std::optional<double> heading_rad, const py::object& model,
         const py::object& feature_map) {
        const FeatureRequest r =
            ParseRequest(map, cell, leg, center, heading_deg, heading_rad, model, feature_map);
        FeatureEvaluation e;
        {
          py::gil_scoped_release release;
          e = Evaluate(map, r);
        }
        py::array_t<double> values(kFeatureCount);
        py::array_t<bool> valid(kFeatureCount);
        for (int k = 0; k < kFeatureCount; ++k) {
          values.mutable_at(k) = e.values(k);
          valid.mutable_at(k) = e.valid[static_cast<std::size_t>(k)];
        }
        return py::make_tuple(values, valid);
      },
      py::arg("emap"), py::arg("cell"), py::kw_only(), py::arg("leg"), py::arg("center"),
      py::arg("heading_deg") = py::none(), py::arg("heading_rad") = py::none(),
      py::arg("model") = py::none(), py::arg("feature_map") = py::none(),
      (std::string("Like compute_feature_vector, but returns (values, valid): values (11,) "
                   "float64 with NaN where an entry is invalid, valid (11,) bool (the numbers "
                   "`foothold probe --json` prints as \"features\", null where invalid). ") +
       kRequestDoc)
          .c_str());
}

}  // namespace foothold::python
