#pragma once
/// @file
/// Argument conversion shared by the bindings: NumPy arrays in (validated, converted to
/// C-contiguous float64, or an InputError naming the argument), NumPy arrays out, and the small
/// conventions of the Python API (legs as strings, headings as heading_deg / heading_rad).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/robot/robot_model.h"

namespace foothold::python {

namespace py = pybind11;

/// A C-contiguous float64 array (what every array argument is converted to).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Converts `obj` (any array-like of numbers) to a C-contiguous float64 array whose shape
/// matches `shape`, where -1 stands for any extent. Throws InputError naming `name` when the
/// conversion fails or the shape differs, e.g. "points: expected an array of shape (N, 3), got
/// shape (5, 2)". `shape_text` is the expected shape as written in that message.
DoubleArray RequireArray(const py::handle& obj, const char* name, std::initializer_list<long> shape,
                         const char* shape_text);

/// Like RequireArray, but the last dimension is fixed to `last` and the array may be 1-D (one
/// row) or 2-D (N rows). Sets `*single` when it was 1-D. Returns an (N, last) view.
DoubleArray RequireRows(const py::handle& obj, const char* name, long last, bool* single);

/// Throws InputError naming `name` unless every entry of `a` is finite.
void RequireFinite(const DoubleArray& a, const char* name);

/// A finite 2-vector (x, y) from any array-like of 2 numbers [m].
Eigen::Vector2d Vector2Arg(const py::handle& obj, const char* name);
/// A finite 3-vector from any array-like of 3 numbers.
Eigen::Vector3d Vector3Arg(const py::handle& obj, const char* name);

/// The two PCA radii (R1, R2) [m] of a `radii_m` argument, as FeatureOptions; InputError naming
/// `radii_m` unless both are finite numbers >= 0.
FeatureOptions RadiiArg(const py::handle& radii_m);

/// A leg from "LF", "RF", "LB" or "RB" (case-insensitive); InputError naming `name` otherwise.
Leg LegArg(const py::handle& obj, const char* name = "leg");

/// The body pose from `center` (x, y) [m] and exactly one of heading_deg / heading_rad.
BodyPose2 PoseArgs(const py::handle& center, const std::optional<double>& heading_deg,
                   const std::optional<double>& heading_rad);

/// A cell index from an (i, j) pair of integers; InputError naming `name` otherwise.
CellIndex CellArg(const py::handle& obj, const char* name = "cell");
/// As CellArg, and InputError unless the cell lies on `grid` (message gives the grid size).
CellIndex CellOnGrid(const py::handle& obj, const GridGeometry& grid, const char* name = "cell");

/// The robot of a `model` argument: None (the paper's), a foothold.RobotModel, or what
/// `foothold ... --robot` accepts (LoadRobotModel): a shipped robot's name ("paper", "go1",
/// "anymal_c"), a URDF, a stance file or a model file path (str or os.PathLike). InputError
/// naming `model` otherwise.
RobotModel ModelArg(const py::handle& model);

/// Joint angles from degrees (alpha, beta, gamma).
JointAngles JointsFromDeg(const double* deg);

/// A new float64 array of `shape`, uninitialised.
py::array_t<double> NewDoubleArray(std::vector<py::ssize_t> shape);
/// Copies of small Eigen vectors as 1-D float64 arrays.
py::array_t<double> ToArray(const Eigen::Vector2d& v);
py::array_t<double> ToArray(const Eigen::Vector3d& v);
/// Joint angles as a (3,) array of degrees (alpha, beta, gamma).
py::array_t<double> JointsToDegArray(const JointAngles& q);

/// Cost weights from a CostWeights, a preset or file name ('paper', 'default', a path, as the
/// CLI's --weights) or a (4, 11) array; InputError naming `name` otherwise.
CostWeights WeightsArg(const py::handle& obj, const char* name = "weights");

/// nlohmann JSON text -> Python object (through the json module).
py::object JsonToPython(const std::string& json_text);

/// Throws InputError naming `name` unless `a` and `b` are the same grid.
void RequireSameGrid(const GridGeometry& a, const GridGeometry& b, const char* name);

// Parts of the module, one per library area (py_<area>.cc).
void BindCore(py::module_& m);
void BindRobot(py::module_& m);
void BindMap(py::module_& m);
void BindFeatures(py::module_& m);
void BindCost(py::module_& m);
void BindSelect(py::module_& m);
void BindLearn(py::module_& m);
void BindLive(py::module_& m);

}  // namespace foothold::python
