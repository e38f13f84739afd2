// Python bindings of the live interface (docs/LIVE.md): LiveMap, fed frames and odometry
// increments as they arrive.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "foothold/perception/live_map.h"
#include "py_convert.h"

namespace foothold::python {
namespace {

// A 4 x 4 homogeneous transform from any array-like of shape (4, 4).
Eigen::Isometry3d TransformArg(const py::handle& obj, const char* name) {
  const DoubleArray a = RequireArray(obj, name, {4, 4}, "(4, 4)");
  RequireFinite(a, name);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = a.at(r, c);
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = M.topLeftCorner<3, 3>();
  X.translation() = M.topRightCorner<3, 1>();
  return X;
}

PoseCovariance CovarianceArg(const py::handle& obj, const char* name) {
  const DoubleArray a = RequireArray(obj, name, {6, 6}, "(6, 6)");
  PoseCovariance P;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) P(r, c) = a.at(r, c);
  }
  return P;
}

py::array_t<double> TransformToArray(const Eigen::Isometry3d& X) {
  py::array_t<double> out = NewDoubleArray({4, 4});
  auto v = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v(r, c) = X.matrix()(r, c);
  }
  return out;
}

py::array_t<double> CovarianceToArray(const PoseCovariance& P) {
  py::array_t<double> out = NewDoubleArray({6, 6});
  auto v = out.mutable_unchecked<2>();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) v(r, c) = P(r, c);
  }
  return out;
}

std::vector<Eigen::Vector3d> PointsArg(const py::handle& obj) {
  bool single = false;
  const DoubleArray a = RequireRows(obj, "points_c", 3, &single);
  std::vector<Eigen::Vector3d> points(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t k = 0; k < points.size(); ++k) {
    points[k] = Eigen::Vector3d(a.at(k, 0), a.at(k, 1), a.at(k, 2));
  }
  return points;
}

GridGeometry GridArgs(const py::handle& origin, double resolution, int cols, int rows) {
  GridGeometry g;
  g.origin = Vector2Arg(origin, "grid_origin");
  g.resolution_m = resolution;
  g.cols = cols;
  g.rows = rows;
  return g;
}

py::dict ReportToDict(const LiveFrameReport& r) {
  py::dict d;
  d["index"] = r.index;
  d["registered"] = r.registered;
  d["accepted"] = r.registered && r.registration.accepted && r.fusion.accepted;
  d["reason"] = r.registered ? r.fusion.reason : std::string();
  d["constrained_directions"] = r.registered ? r.fusion.directions : 0;
  d["mahalanobis2"] = r.fusion.mahalanobis2;
  d["pose"] = TransformToArray(r.X_M_B);
  d["covariance"] = CovarianceToArray(r.covariance);
  d["points_added"] = r.points.added;
  d["points_off_grid"] = r.points.off_grid;
  d["points_non_finite"] = r.points.non_finite;
  return d;
}

LiveMap MakeLiveMap(const py::object& x_b_c, const py::object& grid_origin, double resolution,
                    int cols, int rows, bool register_frames, double odometry_scale_sigma,
                    double odometry_yaw_drift_sigma_deg_per_m, double gravity_sigma_deg) {
  LiveMapOptions o;
  if (!x_b_c.is_none()) o.X_B_C = TransformArg(x_b_c, "x_b_c");
  o.grid = GridArgs(grid_origin, resolution, cols, rows);
  o.register_frames = register_frames;
  o.filter.odometry_scale_sigma = odometry_scale_sigma;
  o.filter.odometry_yaw_drift_sigma_rad_per_m = DegToRad(odometry_yaw_drift_sigma_deg_per_m);
  o.gravity_sigma_deg = gravity_sigma_deg;
  return LiveMap(o);
}

LiveFrameReport AddFrame(LiveMap& live, double time_s, const py::object& points_c,
                         const std::string& camera, const py::object& guess,
                         const py::object& guess_covariance, const py::object& gravity_up_b) {
  LiveFrame f;
  f.time_s = time_s;
  f.points_C = PointsArg(points_c);
  f.camera = camera;
  if (!guess.is_none()) f.X_M_B_guess = TransformArg(guess, "guess");
  if (!guess_covariance.is_none()) {
    f.guess_covariance = CovarianceArg(guess_covariance, "guess_covariance");
  }
  if (!gravity_up_b.is_none()) f.gravity_up_B = Vector3Arg(gravity_up_b, "gravity_up_b");
  return live.AddFrame(f);
}

}  // namespace

void BindLive(py::module_& m) {
  py::class_<LiveMap>(m, "LiveMap",
                      "The live map (docs/LIVE.md): frames and odometry in as they arrive, the "
                      "belief of the trunk's pose X_M_B, its covariance and the map out. M is "
                      "the first frame's trunk pose.")
      .def(py::init(&MakeLiveMap), py::kw_only(), py::arg("x_b_c") = py::none(),
           py::arg("grid_origin"), py::arg("resolution"), py::arg("cols"), py::arg("rows"),
           py::arg("register_frames") = true, py::arg("odometry_scale_sigma") = 0.0,
           py::arg("odometry_yaw_drift_sigma_deg_per_m") = 0.0, py::arg("gravity_sigma_deg") = 0.05,
           "LiveMap(*, x_b_c=None, grid_origin, resolution, cols, rows, register_frames=True, "
           "odometry_scale_sigma=0, odometry_yaw_drift_sigma_deg_per_m=0, "
           "gravity_sigma_deg=0.05)\n\n"
           "x_b_c: the camera in the trunk, (4, 4) (default identity); the map's grid in M: "
           "origin (x, y) [m], resolution [m], cols, rows; the odometry biases' priors (0: not "
           "estimated).")
      .def(
          "add_odometry",
          [](LiveMap& live, double time_s, const py::object& increment,
             const py::object& covariance) {
            live.AddOdometry(time_s, TransformArg(increment, "increment"),
                             CovarianceArg(covariance, "covariance"));
          },
          py::arg("time_s"), py::arg("increment"), py::arg("covariance"),
          "add_odometry(time_s, increment, covariance): the trunk's measured increment "
          "X_Bold_Bnew, (4, 4), and its (6, 6) covariance (x, y, z, rotations; B's axes).")
      .def(
          "add_frame",
          [](LiveMap& live, double time_s, const py::object& points_c, const std::string& camera,
             const py::object& guess, const py::object& guess_covariance,
             const py::object& gravity_up_b) {
            return ReportToDict(
                AddFrame(live, time_s, points_c, camera, guess, guess_covariance, gravity_up_b));
          },
          py::arg("time_s"), py::arg("points_c"), py::kw_only(), py::arg("camera") = "",
          py::arg("guess") = py::none(), py::arg("guess_covariance") = py::none(),
          py::arg("gravity_up_b") = py::none(),
          "add_frame(time_s, points_c, *, camera='', guess=None, guess_covariance=None, "
          "gravity_up_b=None) -> dict\n\n"
          "points_c: (N, 3) in the camera frame [m]. Returns index, registered, accepted, "
          "reason, constrained_directions, mahalanobis2, pose (4, 4), covariance (6, 6), "
          "points_added, points_off_grid, points_non_finite.")
      .def_property_readonly(
          "pose", [](const LiveMap& live) { return TransformToArray(live.pose()); },
          "The belief X_M_B, (4, 4); LiveMapError before the first frame.")
      .def_property_readonly(
          "covariance", [](const LiveMap& live) { return CovarianceToArray(live.covariance()); },
          "The belief's covariance, (6, 6).")
      .def_property_readonly(
          "odometry_scale", [](const LiveMap& live) { return live.filter().odometry_scale(); },
          "The estimated scale error of the odometry.")
      .def_property_readonly("frames", &LiveMap::frames)
      .def_property_readonly("rejected_frames", &LiveMap::rejected_frames)
      .def_property_readonly("gated_frames", &LiveMap::gated_frames)
      .def(
          "map_seen_from",
          [](const LiveMap& live, const py::object& grid_origin, double resolution, int cols,
             int rows) {
            const GridGeometry grid = GridArgs(grid_origin, resolution, cols, rows);
            std::vector<int> last_frame;
            ElevationMap map = live.MapSeenFrom(Eigen::Isometry3d::Identity(), grid, &last_frame);
            py::array_t<double> s = NewDoubleArray({rows, cols});
            double* out = s.mutable_data();
            for (std::size_t c = 0; c < last_frame.size(); ++c) {
              out[c] = 0.0;
              if (last_frame[c] < 0) continue;
              const CellIndex cell{static_cast<int>(c % grid.cols),
                                   static_cast<int>(c / grid.cols)};
              const Eigen::Vector2d xy = grid.CellCenter(cell);
              out[c] =
                  live.RelativeSigma(static_cast<std::size_t>(last_frame[c]),
                                     Eigen::Vector3d(xy.x(), xy.y(), map.GroundElevationLinear(c)));
            }
            return py::make_tuple(std::move(map), s);
          },
          py::kw_only(), py::arg("grid_origin"), py::arg("resolution"), py::arg("cols"),
          py::arg("rows"),
          "map_seen_from(*, grid_origin, resolution, cols, rows) -> (ElevationMap, sigma): the "
          "kept frames on that grid in M, and per cell (rows, cols) the horizontal uncertainty "
          "relative to the robot now [m] (docs/LIVE.md).");
}

}  // namespace foothold::python
