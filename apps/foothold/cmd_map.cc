// foothold map: builds the 2.5D elevation map of Section 3.1 (Eq. 6-11) from a point cloud file
// and saves it in the FOOTHOLDMAP format (docs/MAP_FORMAT.md).
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/core/parse.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/map/elevation_map.h"
#include "foothold/map/map_io.h"

namespace foothold::cli {
namespace {

struct MapCommandOptions {
  std::string cloud, output;
  std::string resolution{"0.01"};  // Table 6: 1 cm cells
  std::string origin, crop;
  std::string fill_holes{"0.1"};  // kDefaultFillHolesM
  bool json = false;
};

// ParseMapOptions without the conversion of InputError.
MapOptions ParseMapOptionValues(const MapCommandOptions& o) {
  MapOptions options;
  options.resolution_m = ParseNumber(o.resolution, "--resolution");
  if (!(options.resolution_m > 0.0)) {
    throw InputError("--resolution: the cell side must be a positive number of metres, got '" +
                     o.resolution + "'");
  }
  if (o.origin == "min") {
    options.origin_rule = OriginRule::kMinimum;
  } else if (!o.origin.empty()) {
    const auto v = ParseNumberList(o.origin, 2, "--origin");
    options.origin = Eigen::Vector2d(v[0], v[1]);
  }
  options.fill_holes_m = ParseNumber(o.fill_holes, "--fill-holes");
  if (!std::isfinite(options.fill_holes_m) || options.fill_holes_m < 0.0) {
    throw InputError("--fill-holes: the largest hole width to fill must be a finite number of "
                     "metres >= 0 (0 fills nothing), got '" + o.fill_holes + "'");
  }
  if (!o.crop.empty()) {
    const auto v = ParseNumberList(o.crop, 6, "--crop");
    const char* axes[3] = {"X", "Y", "Z"};
    for (int a = 0; a < 3; ++a) {
      if (v[2 * a] > v[2 * a + 1]) {
        throw InputError(std::string("--crop: ") + axes[a] + "MIN must not exceed " + axes[a] +
                         "MAX, got '" + o.crop + "'");
      }
    }
    options.crop = std::array<double, 6>{v[0], v[1], v[2], v[3], v[4], v[5]};
  }
  return options;
}

// Parses the options into MapOptions; CLI::ValidationError (exit 2) naming the option on a bad
// value.
MapOptions ParseMapOptions(const MapCommandOptions& o) {
  return ParseOptionValue([&] { return ParseMapOptionValues(o); });
}

// A --origin that leaves no point of the cloud in the grid is a bad option value (exit 2).
void RequireOriginMapsPoints(const MapCommandOptions& o, const MapOptions& options,
                             const PointCloud& cloud) {
  const std::string what = "point cloud '" + o.cloud + "'";
  const auto extent = ComputeCroppedExtent(cloud, options.crop, options.origin, what);
  if (!extent) return;  // BuildElevationMap names the empty crop
  if (const auto problem =
          MapOriginProblem(*options.origin, extent->bounds, extent->at_or_above_origin)) {
    throw CLI::ValidationError("--origin " + o.origin + " for " + what + " " + *problem);
  }
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::function<int()> SetupMap(CLI::App& app) {
  auto o = std::make_shared<MapCommandOptions>();
  app.add_option("CLOUD", o->cloud, "point cloud file: .pcd, .ply, .xyz, .txt or .csv")->required();
  app.add_option("-o,--output", o->output, "map file to write (docs/MAP_FORMAT.md)")->required();
  app.add_option("--resolution", o->resolution, "cell side R [m] (Table 6)");
  app.add_option("--origin", o->origin,
                 "grid origin X,Y [m], or 'min' for the cloud's min x, y (Eq. 7); default: the "
                 "min x, y, or half a cell below it when the points lie on the grid's lattice "
                 "(voxel-filtered clouds); points below the origin are dropped as outside");
  app.add_option("--fill-holes", o->fill_holes,
                 "fill holes up to this width [m] into the filled layer, 0 for none (default 0.1)");
  app.add_option(
      "--crop", o->crop,
      "keep only points in XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX [m] (closed box); default: keep all");
  app.add_flag("--json", o->json, "print one JSON object");
  app.footer(
      "Cell (i, j) covers [x0 + i R, x0 + (i+1) R) x [y0 + j R, y0 + (j+1) R); its elevation is "
      "the mean z of its points (Eq. 10) and it is valid when it has one (Eq. 11). Nothing is "
      "written when an error occurs.");
  return [o]() {
    const MapOptions options = ParseMapOptions(*o);
    static_assert(kDefaultFillHolesM == 0.10, "--fill-holes default text");
    ParseOptionValue([&] { RequireDistinctPaths(o->output, "-o/--output", o->cloud, "CLOUD"); });
    const CloudReadResult read = ReadPointCloud(o->cloud);
    if (options.origin) RequireOriginMapsPoints(*o, options, read.cloud);
    const MapBuildResult built =
        BuildElevationMap(read.cloud, options, "point cloud '" + o->cloud + "'");
    const MapBuildStats& s = built.stats;
    FOOTHOLD_CHECK(read.points_read ==
                       s.points_used + read.dropped_nonfinite + s.dropped_crop + s.dropped_outside,
                   "point accounting of " << o->cloud);
    const ElevationMap& map = built.map;
    const auto range = map.ElevationRange();
    FOOTHOLD_CHECK(range.has_value(),
                   "a map with " << s.points_used << " points has no valid cell");
    SaveElevationMap(o->output, map);

    const GridGeometry& g = map.geometry();
    const std::size_t valid = map.valid_cell_count();
    if (o->json) {
      // Keys in the order a reader meets them: points, grid, elevations.
      const nlohmann::ordered_json j = {{"points_read", read.points_read},
                                        {"points_used", s.points_used},
                                        {"points_dropped",
                                         {{"nonfinite", read.dropped_nonfinite},
                                          {"crop", s.dropped_crop},
                                          {"outside", s.dropped_outside}}},
                                        {"cols", map.cols()},
                                        {"rows", map.rows()},
                                        {"valid_cells", valid},
                                        {"filled_cells", s.filled_cells},
                                        {"unknown_cells", s.unknown_cells},
                                        {"fill_holes", options.fill_holes_m},
                                        {"lattice_origin", s.lattice_origin},
                                        {"origin", {g.origin.x(), g.origin.y()}},
                                        {"resolution", g.resolution},
                                        {"z_min", range->first},
                                        {"z_max", range->second}};
      PrintJson(j);
      return 0;
    }
    const std::size_t dropped = read.dropped_nonfinite + s.dropped_crop + s.dropped_outside;
    std::cout << "read " << read.points_read << " points from " << o->cloud << " (" << read.format
              << ")\n";
    std::cout << "used " << s.points_used << ", dropped " << dropped << " (non-finite "
              << read.dropped_nonfinite << ", outside the crop box " << s.dropped_crop
              << ", below the origin " << s.dropped_outside << ")\n";
    std::cout << "grid " << map.cols() << " x " << map.rows() << " cells of " << g.resolution
              << " m, " << valid << " valid (" << Fixed(100.0 * valid / g.cell_count(), 1)
              << " %), " << s.filled_cells << " filled (holes up to " << options.fill_holes_m
              << " m), " << s.unknown_cells << " unknown\n";
    if (s.lattice_origin) {
      std::cout << "the points lie on a " << g.resolution
                << " m lattice: origin half a cell below their minimum, so each lies at a cell "
                   "centre (--origin min for Eq. 7)\n";
    }
    std::cout << "extent x [" << Fixed(g.origin.x(), 4) << ", "
              << Fixed(g.origin.x() + map.cols() * g.resolution, 4) << "] y ["
              << Fixed(g.origin.y(), 4) << ", "
              << Fixed(g.origin.y() + map.rows() * g.resolution, 4) << "] m\n";
    std::cout << "elevation [" << Fixed(range->first, 4) << ", " << Fixed(range->second, 4)
              << "] m\n";
    std::cout << "wrote " << o->output << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("map", "elevation map from a point cloud file", 20, SetupMap);

}  // namespace foothold::cli
