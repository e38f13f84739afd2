// io + map: point cloud files as (N, 3) arrays, the elevation map of Section 3.1 (Eq. 6-11),
// its file format (docs/MAP_FORMAT.md) and the grid's cell index <-> world conversions
// (docs/MAP_FORMAT.md, "The grid"). Grids are returned as (rows, cols) arrays: entry [j, i] is cell
// (i, j).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "foothold/base/error.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_coverage.h"
#include "foothold/perception/map_io.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

py::array_t<double> PointsToArray(const PointCloud& cloud) {
  const py::ssize_t n = static_cast<py::ssize_t>(cloud.size());
  py::array_t<double> a({n, py::ssize_t{3}});
  auto o = a.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < n; ++r) {
    const Eigen::Vector3d& p = cloud.points[static_cast<std::size_t>(r)];
    o(r, 0) = p.x();
    o(r, 1) = p.y();
    o(r, 2) = p.z();
  }
  return a;
}

// (N, 3) float64 -> PointCloud, without a finiteness check (the library checks and names the
// index); `name` is the argument's name.
PointCloud ArrayToPoints(const py::object& points, const char* name) {
  const DoubleArray a = RequireArray(points, name, {-1, 3}, "(N, 3)");
  PointCloud cloud;
  cloud.points.resize(static_cast<std::size_t>(a.shape(0)));
  auto in = a.unchecked<2>();
  for (py::ssize_t r = 0; r < a.shape(0); ++r) {
    cloud.points[static_cast<std::size_t>(r)] = Eigen::Vector3d(in(r, 0), in(r, 1), in(r, 2));
  }
  return cloud;
}

// An integer array of shape (N, 2); InputError naming `name` for another dtype or shape (a float
// array is not truncated silently).
py::array_t<std::int64_t> RequireIntArray(const py::object& obj, const char* name) {
  const py::array a = py::module_::import("numpy").attr("asarray")(obj);
  const char kind = a.dtype().kind();
  if ((kind != 'i' && kind != 'u') || a.ndim() != 2 || a.shape(1) != 2) {
    throw InputError(std::string(name) + ": expected an integer array of shape (N, 2), got dtype " +
                     std::string(py::str(a.dtype())) + " and " + std::to_string(a.ndim()) +
                     " dimension(s)");
  }
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

py::object CellOrNone(const std::optional<CellIndex>& c) {
  if (!c) return py::none();
  return py::make_tuple(c->i, c->j);
}

// The grid conversions, bound on GridGeometry and (forwarding to geometry()) on ElevationMap.
template <typename Class, typename Get>
void BindGridMethods(Class& cls, Get grid) {
  cls.def_property_readonly(
         "origin", [grid](const typename Class::type& s) { return ToArray(grid(s).origin); },
         "Grid origin (x0, y0): the minimum corner of cell (0, 0), world frame [m] (Eq. 7).")
      .def_property_readonly(
          "resolution", [grid](const typename Class::type& s) { return grid(s).resolution_m; },
          "Cell side [m].")
      .def_property_readonly(
          "cols", [grid](const typename Class::type& s) { return grid(s).cols; },
          "Number of cells along x (index i).")
      .def_property_readonly(
          "rows", [grid](const typename Class::type& s) { return grid(s).rows; },
          "Number of cells along y (index j).")
      .def_property_readonly(
          "shape",
          [grid](const typename Class::type& s) {
            return py::make_tuple(grid(s).rows, grid(s).cols);
          },
          "(rows, cols): the shape of every grid array; entry [j, i] is cell (i, j).")
      .def_property_readonly(
          "extent",
          [grid](const typename Class::type& s) {
            const GridGeometry& g = grid(s);
            return py::make_tuple(g.origin.x(), g.origin.x() + g.cols * g.resolution_m,
                                  g.origin.y(), g.origin.y() + g.rows * g.resolution_m);
          },
          "(xmin, xmax, ymin, ymax) covered by the grid [m] (matplotlib's imshow extent with "
          "origin='lower').")
      .def(
          "cell_at",
          [grid](const typename Class::type& s, const py::object& xy) {
            return CellOrNone(grid(s).CellAt(Vector2Arg(xy, "xy")));
          },
          py::arg("xy"),
          "Cell (i, j) containing the world point xy = (x, y) [m] (docs/MAP_FORMAT.md, 'The grid': "
          "i = "
          "floor((x - x0) / res + 1e-9)), or None outside the grid.")
      .def(
          "cell_indices",
          [grid](const typename Class::type& s, const py::object& xy) {
            const DoubleArray a = RequireArray(xy, "xy", {-1, 2}, "(N, 2)");
            RequireFinite(a, "xy");
            const GridGeometry& g = grid(s);
            py::array_t<std::int64_t> out({a.shape(0), py::ssize_t{2}});
            auto in = a.unchecked<2>();
            auto o = out.mutable_unchecked<2>();
            for (py::ssize_t r = 0; r < a.shape(0); ++r) {
              const Eigen::Vector2d p(in(r, 0), in(r, 1));
              const Eigen::Vector2d cells = (p - g.origin) / g.resolution_m;
              if (!(std::abs(cells.x()) < 1e9 && std::abs(cells.y()) < 1e9)) {
                throw InputError("xy: row " + std::to_string(r) +
                                 " lies more than 1e9 cells from the grid origin");
              }
              const CellIndex c = g.UncheckedCellAt(p);
              o(r, 0) = c.i;
              o(r, 1) = c.j;
            }
            return out;
          },
          py::arg("xy"),
          "Cell indices (i, j) of world points xy, shape (N, 2) [m] -> (N, 2) int64, without a "
          "bounds check (may be negative or beyond cols/rows; see contains).")
      .def(
          "cell_center",
          [grid](const typename Class::type& s, const py::object& cell) {
            return ToArray(grid(s).CellCenter(CellArg(cell)));
          },
          py::arg("cell"),
          "Centre (x0 + (i + 0.5) res, y0 + (j + 0.5) res) of cell (i, j), shape (2,) [m].")
      .def(
          "cell_centers",
          [grid](const typename Class::type& s, const py::object& cells_arg) {
            const py::array_t<std::int64_t> cells = RequireIntArray(cells_arg, "cells");
            const GridGeometry& g = grid(s);
            py::array_t<double> out({cells.shape(0), py::ssize_t{2}});
            auto in = cells.unchecked<2>();
            auto o = out.mutable_unchecked<2>();
            for (py::ssize_t r = 0; r < cells.shape(0); ++r) {
              const Eigen::Vector2d p =
                  g.CellCenter(CellIndex{static_cast<int>(in(r, 0)), static_cast<int>(in(r, 1))});
              o(r, 0) = p.x();
              o(r, 1) = p.y();
            }
            return out;
          },
          py::arg("cells"), "Centres of cells (i, j), shape (N, 2) integers -> (N, 2) [m].")
      .def(
          "contains",
          [grid](const typename Class::type& s, const py::object& cell) {
            return grid(s).Contains(CellArg(cell));
          },
          py::arg("cell"), "True when 0 <= i < cols and 0 <= j < rows.");
}

}  // namespace

namespace {

// "[j, i]": the (rows, cols) array entry of cell (i, j), for messages.
std::string EntryText(int i, int j) {
  std::string text(1, '[');
  return text.append(std::to_string(j)).append(", ").append(std::to_string(i)).append(1, ']');
}

// Throws InputError naming `variance` unless it has the shape of `heights` and every entry at a
// finite height is a finite number >= 0.
void RequireVariance(const DoubleArray& variance, const DoubleArray& heights) {
  if (variance.ndim() != 2 || variance.shape(0) != heights.shape(0) ||
      variance.shape(1) != heights.shape(1)) {
    std::string shape;
    for (py::ssize_t d = 0; d < variance.ndim(); ++d)
      shape.append(d == 0 ? "" : ", ").append(std::to_string(variance.shape(d)));
    throw InputError("variance: expected the shape of heights (" +
                     std::to_string(heights.shape(0)) + ", " + std::to_string(heights.shape(1)) +
                     "), got shape (" + shape + ")");
  }
  const auto v = variance.unchecked<2>();
  const auto z = heights.unchecked<2>();
  for (py::ssize_t j = 0; j < z.shape(0); ++j) {
    for (py::ssize_t i = 0; i < z.shape(1); ++i) {
      if (std::isnan(z(j, i))) continue;
      if (!std::isfinite(v(j, i)) || v(j, i) < 0.0) {
        throw InputError("variance: entry " + EntryText(static_cast<int>(i), static_cast<int>(j)) +
                         " must be a finite number >= 0 [m^2] where the height is known, got " +
                         std::to_string(v(j, i)));
      }
    }
  }
}

// ElevationMap.from_heights: one point at the centre of every cell with a known height, as a map
// from an elevation image (ElevationMapFromImage); `max_variance_m2` leaves cells whose variance
// exceeds it unknown.
ElevationMap MapFromHeights(const py::object& heights_obj, double resolution_m,
                            const py::object& origin, const py::object& variance_obj,
                            std::optional<double> max_variance_m2) {
  const DoubleArray heights = RequireArray(heights_obj, "heights", {-1, -1}, "(rows, cols)");
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw InputError("resolution_m: the cell side must be a finite number of metres > 0, got " +
                     std::to_string(resolution_m));
  }
  if (variance_obj.is_none() != !max_variance_m2.has_value()) {
    throw InputError(
        "variance and max_variance_m2 go together: cells whose variance exceeds "
        "max_variance_m2 [m^2] are left unknown; give both or neither");
  }
  if (max_variance_m2 && (!std::isfinite(*max_variance_m2) || *max_variance_m2 < 0.0)) {
    throw InputError("max_variance_m2 must be a finite number >= 0 [m^2], got " +
                     std::to_string(*max_variance_m2));
  }
  GridGeometry g;
  g.origin = origin.is_none() ? Eigen::Vector2d::Zero() : Vector2Arg(origin, "origin");
  g.cols = static_cast<int>(heights.shape(1));
  g.rows = static_cast<int>(heights.shape(0));
  if (g.cols == 0 || g.rows == 0) throw InputError("heights: the array has no entry");
  RequireGridWithinLimit(g.cols, g.rows, g.cols * resolution_m, g.rows * resolution_m, resolution_m,
                         "heights");
  g.resolution_m = resolution_m;
  std::optional<DoubleArray> variance;
  if (!variance_obj.is_none()) {
    variance = RequireArray(variance_obj, "variance", {-1, -1}, "(rows, cols)");
    RequireVariance(*variance, heights);
  }
  const auto z = heights.unchecked<2>();
  double z_min = std::numeric_limits<double>::infinity();
  for (py::ssize_t j = 0; j < z.shape(0); ++j) {
    for (py::ssize_t i = 0; i < z.shape(1); ++i) {
      if (std::isnan(z(j, i))) continue;
      if (!std::isfinite(z(j, i))) {
        throw InputError("heights: entry " + EntryText(static_cast<int>(i), static_cast<int>(j)) +
                         " is infinite; mark an unknown cell with NaN");
      }
      z_min = std::min(z_min, z(j, i));
    }
  }
  if (!std::isfinite(z_min)) throw InputError("heights: every entry is NaN (no known cell)");
  ElevationMap map(g, std::floor(z_min));
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      if (std::isnan(z(j, i))) continue;
      if (variance && variance->at(j, i) > *max_variance_m2) continue;
      const Eigen::Vector2d c = g.CellCenter({i, j});
      map.AddPoint({c.x(), c.y(), z(j, i)});
    }
  }
  return map;
}

}  // namespace

void BindMap(py::module_& m) {
  // ------------------------------------------------------------------------------- point clouds
  py::class_<CloudReadResult>(m, "PointCloudFile",
                              "What read_point_cloud found in a file: the finite points and the "
                              "counts of what was read and dropped.")
      .def_property_readonly(
          "points", [](const CloudReadResult& r) { return PointsToArray(r.cloud); },
          "The finite points in file order, shape (N, 3) float64 [m] (the file's frame).")
      .def_readonly("points_read", &CloudReadResult::points_read,
                    "Points the file holds, finite or not.")
      .def_readonly("dropped_nonfinite", &CloudReadResult::dropped_nonfinite,
                    "Points with a NaN or infinite coordinate, dropped and counted here.")
      .def_readonly("format", &CloudReadResult::format,
                    "'pcd-ascii', 'pcd-binary', 'pcd-binary_compressed', 'ply-ascii', "
                    "'ply-binary', 'xyz' or 'csv'.")
      .def("__len__", [](const CloudReadResult& r) { return r.cloud.size(); })
      .def("__repr__", [](const CloudReadResult& r) {
        return "PointCloudFile(" + std::to_string(r.cloud.size()) + " points, format " + r.format +
               ", dropped_nonfinite " + std::to_string(r.dropped_nonfinite) + ")";
      });

  m.def("read_point_cloud", &ReadPointCloud, py::arg("path"),
        py::call_guard<py::gil_scoped_release>(),
        "Reads a point cloud file chosen by its extension: .pcd (ascii, binary, "
        "binary_compressed), .ply (ascii, binary), .xyz/.txt/.csv text. Returns a PointCloudFile "
        "(points (N, 3) float64 [m], points_read, dropped_nonfinite, format). Non-finite points "
        "are dropped and counted. Raises InputError naming the file for a missing, malformed, "
        "truncated or empty file.");
  m.def(
      "write_point_cloud",
      [](const std::string& path, const py::object& points, bool ascii) {
        const PointCloud cloud = ArrayToPoints(points, "points");
        py::gil_scoped_release release;
        WritePointCloud(path, cloud, ascii);
      },
      py::arg("path"), py::arg("points"), py::arg("ascii") = false,
      "Writes points, shape (N, 3) [m], to `path` (.pcd, .ply, .xyz, .txt, .csv by extension; "
      "PCD/PLY binary unless ascii=True), atomically. Raises InputError for a non-finite point "
      "(the message gives its index) or an unknown extension.");

  // ------------------------------------------------------------------------------ grid geometry
  py::class_<GridGeometry> geometry(
      m, "GridGeometry",
      "Geometry of a regular grid: cell (i, j) covers [x0 + i res, x0 + (i+1) res) x [y0 + j res, "
      "y0 + (j+1) res) [m] (Eq. 9, 0-based, docs/MAP_FORMAT.md, 'The grid').");
  geometry.def(py::init([](const py::object& origin, double resolution, int cols, int rows) {
                 if (!(resolution > 0.0) || !std::isfinite(resolution)) {
                   throw InputError("resolution: must be a positive cell size in metres, got " +
                                    std::to_string(resolution));
                 }
                 if (cols < 0 || rows < 0) {
                   throw InputError("cols, rows: must not be negative, got " +
                                    std::to_string(cols) + ", " + std::to_string(rows));
                 }
                 GridGeometry g;
                 g.origin = Vector2Arg(origin, "origin");
                 g.resolution_m = resolution;
                 g.cols = cols;
                 g.rows = rows;
                 return g;
               }),
               py::arg("origin") = py::make_tuple(0.0, 0.0), py::arg("resolution") = 0.01,
               py::arg("cols") = 0, py::arg("rows") = 0,
               "GridGeometry(origin=(0, 0) [m], resolution=0.01 [m], cols=0, rows=0).");
  BindGridMethods(geometry, [](const GridGeometry& g) -> const GridGeometry& { return g; });
  geometry.def("__repr__", [](const GridGeometry& g) {
    return "GridGeometry(origin=(" + std::to_string(g.origin.x()) + ", " +
           std::to_string(g.origin.y()) + "), resolution=" + std::to_string(g.resolution_m) +
           ", cols=" + std::to_string(g.cols) + ", rows=" + std::to_string(g.rows) + ")";
  });

  // ------------------------------------------------------------------------------ elevation map
  py::class_<MapBuildStats>(m, "MapBuildStats", "What happened to the points while mapping.")
      .def_readonly("points_in", &MapBuildStats::points_in, "Points given.")
      .def_readonly("points_used", &MapBuildStats::points_used, "Points that went into a cell.")
      .def_readonly("dropped_crop", &MapBuildStats::dropped_crop, "Points outside the crop box.")
      .def_readonly("dropped_outside", &MapBuildStats::dropped_outside,
                    "Points below a user-given origin (outside the grid).")
      .def_readonly("lattice_origin", &MapBuildStats::lattice_origin,
                    "The default origin moved half a cell below the minimum: the points lie on "
                    "the grid's lattice.")
      .def_readonly("filled_cells", &MapBuildStats::filled_cells, "Cells the hole filling filled.")
      .def_readonly("unknown_cells", &MapBuildStats::unknown_cells,
                    "Cells neither measured nor filled.")
      .def("__repr__", [](const MapBuildStats& s) {
        return "MapBuildStats(points_in=" + std::to_string(s.points_in) +
               ", points_used=" + std::to_string(s.points_used) +
               ", dropped_crop=" + std::to_string(s.dropped_crop) +
               ", dropped_outside=" + std::to_string(s.dropped_outside) + ")";
      });

  py::class_<ElevationMap> emap(
      m, "ElevationMap",
      "The 2.5D elevation map of Section 3.1: per cell the point count, mean elevation G(i, j) "
      "(Eq. 10), valid flag (Eq. 11) and point moments. Grid arrays have shape (rows, cols); "
      "entry [j, i] is cell (i, j), i along x, j along y.");
  emap.def_static("from_heights", &MapFromHeights, py::arg("heights"), py::kw_only(),
                  py::arg("resolution_m"), py::arg("origin") = py::none(),
                  py::arg("variance") = py::none(), py::arg("max_variance_m2") = py::none(),
                  "The map of a height grid held in memory (docs/PYTHON.md, \"Maps from height "
                  "arrays\"): heights of shape (rows, cols) [m], entry [j, i] the height of cell "
                  "(i, j), i along +x and j along +y (row 0 the smallest y, as elevation() "
                  "returns; an image or a grid_map layer needs flipping), NaN where unknown. "
                  "resolution_m: cell side [m]; origin: the grid's minimum corner (x0, y0) [m], "
                  "default (0, 0). Every known cell gets one point at its centre, as a map from "
                  "an elevation image. variance (same shape) [m^2] with max_variance_m2: cells "
                  "whose variance exceeds it are left unknown. Raises InputError naming the "
                  "argument for a bad shape, resolution, origin, an infinite height, no known "
                  "cell or a negative or non-finite variance.")
      .def_static("load", &LoadElevationMap, py::arg("path"),
                  py::call_guard<py::gil_scoped_release>(),
                  "Reads a map file written by save() or `foothold map` (docs/MAP_FORMAT.md); "
                  "raises InputError naming the file if it is missing or invalid.")
      .def(
          "save",
          [](const ElevationMap& map, const std::string& path) {
            py::gil_scoped_release release;
            SaveElevationMap(path, map);
          },
          py::arg("path"), "Writes the map to `path` atomically (docs/MAP_FORMAT.md).")
      .def_property_readonly(
          "geometry", [](const ElevationMap& map) { return map.geometry(); },
          "The grid (a GridGeometry copy).")
      .def_property_readonly("z_ref", &ElevationMap::z_ref,
                             "Reference height of the moments' local z [m].")
      .def_property_readonly("valid_cell_count", &ElevationMap::valid_cell_count,
                             "Number of cells with at least one point.")
      .def_property_readonly(
          "elevation_range",
          [](const ElevationMap& map) -> py::object {
            const auto r = map.ElevationRange();
            if (!r) return py::none();
            return py::make_tuple(r->first, r->second);
          },
          "(min, max) elevation over the valid cells [m], or None when no cell is valid.")
      .def(
          "elevation",
          [](const ElevationMap& map) {
            py::array_t<double> a({map.rows(), map.cols()});
            auto o = a.mutable_unchecked<2>();
            for (int j = 0; j < map.rows(); ++j) {
              for (int i = 0; i < map.cols(); ++i) {
                const auto z = map.elevation(CellIndex{i, j});
                o(j, i) = z ? *z : std::numeric_limits<double>::quiet_NaN();
              }
            }
            return a;
          },
          "G(i, j) of Eq. 10 as a (rows, cols) float64 array [m]; NaN where no point fell "
          "(V_G = 0, Eq. 11).")
      .def(
          "point_counts",
          [](const ElevationMap& map) {
            py::array_t<std::uint32_t> a({map.rows(), map.cols()});
            auto o = a.mutable_unchecked<2>();
            const auto& cells = map.all_moments();
            for (int j = 0; j < map.rows(); ++j) {
              for (int i = 0; i < map.cols(); ++i)
                o(j, i) = cells[map.geometry().Linear(CellIndex{i, j})].count;
            }
            return a;
          },
          "Points per cell, (rows, cols) uint32 (Eq. 8).")
      .def(
          "valid",
          [](const ElevationMap& map) {
            py::array_t<bool> a({map.rows(), map.cols()});
            auto o = a.mutable_unchecked<2>();
            for (int j = 0; j < map.rows(); ++j) {
              for (int i = 0; i < map.cols(); ++i) o(j, i) = map.valid(CellIndex{i, j});
            }
            return a;
          },
          "V_G of Eq. 11, (rows, cols) bool: True where at least one point fell.")
      .def(
          "source",
          [](const ElevationMap& map) {
            py::array_t<std::uint8_t> a({map.rows(), map.cols()});
            auto o = a.mutable_unchecked<2>();
            for (int j = 0; j < map.rows(); ++j) {
              for (int i = 0; i < map.cols(); ++i) {
                o(j, i) = static_cast<std::uint8_t>(map.source(CellIndex{i, j}));
              }
            }
            return a;
          },
          "Where each cell's height comes from, (rows, cols) uint8: 0 unknown, 1 measured, 2 "
          "hole-filled (docs/MAP_FORMAT.md).")
      .def(
          "filled",
          [](const ElevationMap& map) {
            py::array_t<double> a({map.rows(), map.cols()});
            auto o = a.mutable_unchecked<2>();
            for (int j = 0; j < map.rows(); ++j) {
              for (int i = 0; i < map.cols(); ++i) {
                const auto z = map.filled_elevation(CellIndex{i, j});
                o(j, i) = z ? *z : std::numeric_limits<double>::quiet_NaN();
              }
            }
            return a;
          },
          "The filled layer as a (rows, cols) float64 array [m]: the inpainted height of each "
          "hole-filled cell, NaN elsewhere (measured or unknown).")
      .def_property_readonly("filled_cell_count", &ElevationMap::filled_cell_count,
                             "Number of hole-filled cells.")
      .def_property_readonly("fill_holes_m", &ElevationMap::fill_holes_m,
                             "The largest hole width filled [m]; 0 without a filled layer.")
      .def(
          "coverage",
          [](const ElevationMap& map) {
            const CoverageReport c = MeasureCoverage(map);
            py::dict d;
            d["block"] = c.block_m;
            d["ground_area"] = c.ground_m2;
            d["measured_share"] = c.at_map.measured_share;
            d["median_points_per_cell"] = c.median_points_per_cell;
            d["sparse"] = c.sparse();
            d["suggested_resolution"] =
                c.suggested ? py::object(py::float_(c.suggested->resolution_m)) : py::none();
            d["suggested_measured_share"] =
                c.suggested ? py::object(py::float_(c.suggested->measured_share)) : py::none();
            d["warning"] = SparseMapWarning(c, map);
            return d;
          },
          "How densely the points cover the ground they reach (docs/MAP_FORMAT.md, \"Coverage\"): "
          "a dict with the keys of `foothold map --json`'s \"coverage\" (block [m], ground_area "
          "[m^2], measured_share, median_points_per_cell, sparse, suggested_resolution [m] or "
          "None, suggested_measured_share or None) and \"warning\", the sentence `foothold map` "
          "prints for a sparse map (empty otherwise). Needs a measured cell.")
      .def(
          "elevation_at",
          [](const ElevationMap& map, const py::object& xy) -> py::object {
            const auto z = map.ElevationAt(Vector2Arg(xy, "xy"));
            if (!z) return py::none();
            return py::float_(*z);
          },
          py::arg("xy"),
          "Elevation of the cell under world point xy = (x, y) [m], or None outside the map or "
          "on an unmapped cell.")
      .def("__repr__", [](const ElevationMap& map) {
        return "ElevationMap(" + std::to_string(map.cols()) + " x " + std::to_string(map.rows()) +
               " cells at " + std::to_string(map.resolution_m()) + " m, " +
               std::to_string(map.valid_cell_count()) + " valid)";
      });
  BindGridMethods(emap,
                  [](const ElevationMap& map) -> const GridGeometry& { return map.geometry(); });

  m.def(
      "build_elevation_map",
      [](const py::object& points, double resolution_m, const py::object& origin,
         const py::object& crop, double fill_holes_m) {
        MapOptions options;
        options.resolution_m = resolution_m;
        options.fill_holes_m = fill_holes_m;
        if (!origin.is_none()) options.origin = Vector2Arg(origin, "origin");
        if (!crop.is_none()) {
          const DoubleArray c = RequireArray(crop, "crop", {6}, "(6,)");
          std::array<double, 6> box;
          for (int k = 0; k < 6; ++k) box[static_cast<std::size_t>(k)] = c.at(k);
          options.crop = box;
        }
        const PointCloud cloud = ArrayToPoints(points, "points");
        MapBuildResult result;
        {
          py::gil_scoped_release release;
          result = BuildElevationMap(cloud, options, "points");
        }
        return py::make_tuple(std::move(result.map), result.stats);
      },
      py::arg("points"), py::kw_only(), py::arg("resolution_m") = 0.01,
      py::arg("origin") = py::none(), py::arg("crop") = py::none(),
      py::arg("fill_holes_m") = kDefaultFillHolesM,
      "Builds the elevation map (Section 3.1) of points, shape (N, 3) [m] (z up). "
      "resolution_m: cell side [m] (1 cm as Table 6); origin: grid origin (x0, y0) [m], default "
      "the cloud's min x, y (Eq. 7), half a cell lower for points on the grid's lattice; crop: "
      "(xmin, xmax, ymin, ymax, zmin, zmax) [m], -inf or inf for a side left open; fill_holes_m: "
      "holes up to this width are "
      "filled into the filled layer (0.1 m; 0: none; docs/MAP_FORMAT.md). Returns "
      "(ElevationMap, MapBuildStats). Raises InputError for a non-finite point (naming its "
      "index; drop NaN rows first), an empty cloud or a bad option.");
}

}  // namespace foothold::python
