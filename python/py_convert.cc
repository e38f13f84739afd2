#include "py_convert.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold::python {

namespace {

std::string ShapeText(const py::array& a) {
  std::ostringstream out;
  out << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) out << (k ? ", " : "") << a.shape(k);
  if (a.ndim() == 1) out << ",";
  out << ")";
  return out.str();
}

// Converts to float64, C order; InputError naming `name` when NumPy cannot.
DoubleArray ConvertToDouble(const py::handle& obj, const char* name) {
  if (obj.is_none())
    throw InputError(std::string(name) + ": expected an array of numbers, got None");
  py::object converted;
  try {
    converted = py::module_::import("numpy").attr("ascontiguousarray")(obj, "float64");
  } catch (py::error_already_set& e) {
    throw InputError(std::string(name) + ": cannot convert " +
                     std::string(py::str(py::type::handle_of(obj).attr("__name__"))) +
                     " to an array of float64 numbers (" + e.what() + ")");
  }
  return DoubleArray::ensure(converted);
}

}  // namespace

DoubleArray RequireArray(const py::handle& obj, const char* name, std::initializer_list<long> shape,
                         const char* shape_text) {
  DoubleArray a = ConvertToDouble(obj, name);
  bool ok = a && a.ndim() == static_cast<py::ssize_t>(shape.size());
  if (ok) {
    py::ssize_t k = 0;
    for (long extent : shape) {
      if (extent >= 0 && a.shape(k) != extent) ok = false;
      ++k;
    }
  }
  if (!ok) {
    throw InputError(std::string(name) + ": expected an array of shape " + shape_text +
                     ", got shape " + ShapeText(a));
  }
  return a;
}

DoubleArray RequireRows(const py::handle& obj, const char* name, long last, bool* single) {
  DoubleArray a = ConvertToDouble(obj, name);
  const std::string expected =
      "(" + std::to_string(last) + ",) or (N, " + std::to_string(last) + ")";
  if (a.ndim() == 1 && a.shape(0) == last) {
    *single = true;
    return a.reshape({py::ssize_t{1}, static_cast<py::ssize_t>(last)});
  }
  if (a.ndim() == 2 && a.shape(1) == last) {
    *single = false;
    return a;
  }
  throw InputError(std::string(name) + ": expected an array of shape " + expected + ", got shape " +
                   ShapeText(a));
}

void RequireFinite(const DoubleArray& a, const char* name) {
  const double* p = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(p[k])) {
      std::ostringstream out;
      out << name << ": entry " << k << " (flat index) is not finite (" << p[k] << ")";
      throw InputError(out.str());
    }
  }
}

Eigen::Vector2d Vector2Arg(const py::handle& obj, const char* name) {
  const DoubleArray a = RequireArray(obj, name, {2}, "(2,)");
  RequireFinite(a, name);
  return {a.at(0), a.at(1)};
}

Eigen::Vector3d Vector3Arg(const py::handle& obj, const char* name) {
  const DoubleArray a = RequireArray(obj, name, {3}, "(3,)");
  RequireFinite(a, name);
  return {a.at(0), a.at(1), a.at(2)};
}

Leg LegArg(const py::handle& obj, const char* name) {
  if (!py::isinstance<py::str>(obj)) {
    throw InputError(std::string(name) + ": expected a leg name 'LF', 'RF', 'LB' or 'RB', got " +
                     std::string(py::repr(obj)));
  }
  return ParseLegOrThrow(obj.cast<std::string>(), name);
}

BodyPose2 PoseArgs(const py::handle& center, const std::optional<double>& heading_deg,
                   const std::optional<double>& heading_rad) {
  if (heading_deg.has_value() == heading_rad.has_value()) {
    throw InputError(
        "heading: give exactly one of heading_deg (degrees) and heading_rad (radians), the "
        "walking direction from +x, counter-clockwise");
  }
  const double rad = heading_rad ? *heading_rad : DegToRad(*heading_deg);
  if (!std::isfinite(rad)) {
    std::ostringstream out;
    out << (heading_rad ? "heading_rad" : "heading_deg") << ": must be finite, got "
        << (heading_rad ? *heading_rad : *heading_deg);
    throw InputError(out.str());
  }
  BodyPose2 pose;
  pose.p_W_center = Vector2Arg(center, "center");
  pose.heading_rad = rad;
  return pose;
}

CellIndex CellArg(const py::handle& obj, const char* name) {
  const auto bad = [&]() {
    return InputError(std::string(name) + ": expected a cell index pair (i, j) of integers, got " +
                      std::string(py::repr(obj)));
  };
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj)) {
    if (!py::isinstance<py::array>(obj)) throw bad();
  }
  py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  if (py::len(s) != 2) throw bad();
  const py::object index = py::module_::import("operator").attr("index");
  CellIndex c;
  try {
    c.i = index(s[0]).cast<int>();
    c.j = index(s[1]).cast<int>();
  } catch (py::error_already_set&) {
    throw bad();
  } catch (py::cast_error&) {
    throw bad();
  }
  return c;
}

CellIndex CellOnGrid(const py::handle& obj, const GridGeometry& grid, const char* name) {
  const CellIndex c = CellArg(obj, name);
  if (!grid.Contains(c)) {
    throw InputError(std::string(name) + ": cell (" + std::to_string(c.i) + ", " +
                     std::to_string(c.j) + ") lies outside the map of " +
                     std::to_string(grid.cols) + " x " + std::to_string(grid.rows) +
                     " cells (i < cols, j < rows)");
  }
  return c;
}

namespace {
// "paper, anymal_c, go1": the names LoadRobotModel accepts.
std::string RobotNamesText() {
  std::string text = "paper";
  for (const std::string& name : ShippedRobotNames())
    if (name != "paper") text += ", " + name;
  return text;
}
}  // namespace

RobotModel ModelArg(const py::handle& model) {
  if (model.is_none()) return RobotModel::Paper();
  if (py::isinstance<RobotModel>(model)) return model.cast<RobotModel>();
  if (py::isinstance<py::str>(model) || py::hasattr(model, "__fspath__")) {
    const std::string spec = py::str(py::module_::import("os").attr("fspath")(model));
    if (spec.empty()) {
      throw InputError(
          "model: the robot is empty; give paper, go1, anymal_c, a URDF, a stance "
          "file or a model file");
    }
    return LoadRobotModel(spec);
  }
  throw InputError("model: expected a foothold.RobotModel, a robot name (" + RobotNamesText() +
                   "), a URDF, stance or model file path, or None, got " +
                   std::string(py::repr(model)));
}

FeatureOptions RadiiArg(const py::handle& radii_m) {
  const Eigen::Vector2d r = Vector2Arg(radii_m, "radii_m");
  FeatureOptions options;
  options.radii_m = {r.x(), r.y()};
  options.Validate("radii_m");
  return options;
}

JointAngles JointsFromDeg(const double* deg) {
  return JointAngles::FromDegrees(deg[0], deg[1], deg[2]);
}

py::array_t<double> NewDoubleArray(std::vector<py::ssize_t> shape) {
  return py::array_t<double>(shape);
}

py::array_t<double> ToArray(const Eigen::Vector2d& v) {
  py::array_t<double> a(2);
  a.mutable_at(0) = v.x();
  a.mutable_at(1) = v.y();
  return a;
}

py::array_t<double> ToArray(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_at(k) = v(k);
  return a;
}

py::array_t<double> JointsToDegArray(const JointAngles& q) {
  return ToArray(
      Eigen::Vector3d(RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad), RadToDeg(q.gamma_rad)));
}

py::object JsonToPython(const std::string& json_text) {
  return py::module_::import("json").attr("loads")(json_text);
}

void RequireSameGrid(const GridGeometry& a, const GridGeometry& b, const char* name) {
  if (a.cols == b.cols && a.rows == b.rows && a.resolution_m == b.resolution_m &&
      a.origin == b.origin)
    return;
  std::ostringstream out;
  out << name << ": computed on a grid of " << b.cols << " x " << b.rows << " cells at "
      << b.resolution_m << " m from (" << b.origin.x() << ", " << b.origin.y()
      << "), but the map has " << a.cols << " x " << a.rows << " cells at " << a.resolution_m
      << " m from (" << a.origin.x() << ", " << a.origin.y() << ")";
  throw InputError(out.str());
}

}  // namespace foothold::python
