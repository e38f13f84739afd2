// The Python module `foothold`: the library's API over NumPy arrays (docs/PYTHON.md). Each
// library area is bound in its own py_<area>.cc; this file holds the module, its exceptions and
// the core types.
#include <pybind11/pybind11.h>

#include <numbers>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/live_map.h"
#include "py_convert.h"

namespace foothold::python {

void BindCore(py::module_& m) {
  py::tuple legs(kAllLegs.size());
  for (std::size_t k = 0; k < kAllLegs.size(); ++k) legs[k] = std::string(LegName(kAllLegs[k]));
  m.attr("LEGS") = legs;

  py::class_<BodyPose2>(m, "BodyPose2",
                        "Planar pose of the robot body in the world (map) frame W: the centre O_c "
                        "[m] and the walking direction D from +x, counter-clockwise.")
      .def(py::init([](const py::object& center, std::optional<double> heading_deg,
                       std::optional<double> heading_rad) {
             return PoseArgs(center, heading_deg, heading_rad);
           }),
           py::arg("center"), py::kw_only(), py::arg("heading_deg") = py::none(),
           py::arg("heading_rad") = py::none(),
           "BodyPose2(center, *, heading_deg=None, heading_rad=None)\n\n"
           "center: (x, y) of the body centre O_c, world frame [m]; give exactly one of "
           "heading_deg [deg] and heading_rad [rad] (walking direction D from +x, "
           "counter-clockwise). Raises InputError otherwise.")
      .def_property_readonly(
          "center", [](const BodyPose2& p) { return ToArray(p.p_W_center); },
          "Body centre O_c, world frame, shape (2,) [m].")
      .def_readonly("heading_rad", &BodyPose2::heading_rad,
                    "Walking direction D from +x, counter-clockwise [rad].")
      .def_property_readonly(
          "heading_deg", [](const BodyPose2& p) { return RadToDeg(p.heading_rad); },
          "Walking direction D from +x, counter-clockwise [deg].")
      .def_readonly("pitch_rad", &BodyPose2::pitch_rad,
                    "Trunk pitch [rad], positive nose down (0: level; docs/SELECTION.md).")
      .def_readonly("roll_rad", &BodyPose2::roll_rad,
                    "Trunk roll [rad], positive right side down (0: level).")
      .def_property_readonly(
          "direction", [](const BodyPose2& p) { return ToArray(p.direction()); },
          "Unit walking direction D in the world frame, shape (2,).")
      .def_property_readonly(
          "left", [](const BodyPose2& p) { return ToArray(p.left()); },
          "Unit vector to the left of D, shape (2,).")
      .def("__repr__", [](const BodyPose2& p) {
        return "BodyPose2(center=(" + std::to_string(p.p_W_center.x()) + ", " +
               std::to_string(p.p_W_center.y()) +
               "), heading_deg=" + std::to_string(RadToDeg(p.heading_rad)) + ")";
      });
}

}  // namespace foothold::python

PYBIND11_MODULE(foothold, m) {
  namespace fp = foothold::python;
  namespace py = pybind11;
  m.doc() =
      "foothold: learned foothold selection for quadruped robots (Li et al., Sensors 2019).\n\n"
      "NumPy arrays in and out; metres, radians inside, degrees where a name ends in _deg.\n"
      "LEGS = ('LF', 'RF', 'LB', 'RB') is the order of every per-leg array (Table 4, Table 6).\n"
      "FEATURE_NAMES are the 11 entries of the feature vector xi (Eq. 20); FEATURE_SETS maps "
      "'paper' and 'extended' (the 11 and the leg and stance features) to their names, "
      "FEATURE_UNITS every feature to its unit.\n"
      "Bad input raises foothold.InputError (a ValueError) whose message is one sentence naming "
      "the input; a broken internal invariant raises foothold.InternalError (a RuntimeError).\n"
      "See docs/PYTHON.md.";
  m.attr("__version__") = FOOTHOLD_VERSION;

  // InputError is a ValueError: bad values from the caller or a file (the library's policy).
  auto& input_error =
      py::register_exception<foothold::InputError>(m, "InputError", PyExc_ValueError);
  auto& internal_error =
      py::register_exception<foothold::InternalError>(m, "InternalError", PyExc_RuntimeError);
  // LiveMapError, a subclass of InputError: a misuse of LiveMap (registered after InputError so
  // that its translator is tried first).
  py::register_exception<foothold::LiveMapError>(m, "LiveMapError", input_error.ptr());
  input_error.doc() =
      "Bad input from the caller or a file; the message is one sentence naming the input (file "
      "path, argument name) and the offending value. A subclass of ValueError.";
  internal_error.doc() =
      "A broken internal invariant of foothold (a bug). A subclass of RuntimeError.";

  fp::BindCore(m);
  fp::BindRobot(m);
  fp::BindMap(m);
  fp::BindFeatures(m);
  fp::BindCost(m);
  fp::BindSelect(m);
  fp::BindLearn(m);
  fp::BindLive(m);
}
