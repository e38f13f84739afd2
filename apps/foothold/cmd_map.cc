// foothold map: builds the 2.5D elevation map of Section 3.1 (Eq. 6-11) from a point cloud file,
// or from a greyscale elevation image (IMAGE.png, docs/RASTER.md), and saves it in the
// FOOTHOLDMAP format (docs/MAP_FORMAT.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/parse.h"
#include "foothold/io/frame_folder.h"
#include "foothold/io/frame_poses.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/io/recording/recording_clouds.h"
#include "foothold/output/image.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/elevation_image.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/graph_registration.h"
#include "foothold/perception/hole_filling.h"
#include "foothold/perception/map_coverage.h"
#include "foothold/perception/map_io.h"
#include "foothold/perception/pca.h"
#include "foothold/perception/pose_fusion.h"

namespace foothold::cli {
namespace {

struct MapCommandOptions {
  std::string cloud, output;
  std::string frames_dir, poses_out;  // --frames-dir mode
  bool register_frames = false;
  std::string register_method;     // --register: "graph" or "chain"; empty without --register
  std::string resolution{"0.01"};  // Table 6: 1 cm cells
  std::string origin, crop;
  std::string height_range, empty_value;      // elevation images only
  std::string fill_holes{"0.1"};              // kDefaultFillHolesM
  std::string topic, frame, messages{"all"};  // recordings only (docs/ROS.md)
  bool list_topics = false;
  bool json = false;
  // Whether the user gave --resolution and --crop (an image needs the one and refuses the other).
  const CLI::Option* resolution_option = nullptr;
  const CLI::Option* crop_option = nullptr;
};

// True when INPUT is an elevation image rather than a point cloud: its name ends in .png, in
// any case.
bool IsElevationImage(const std::string& path) {
  return LowerExtension(path) == ".png";
}

// --fill-holes [m]: a finite number >= 0.
double ParseFillHoles(const MapCommandOptions& o) {
  static_assert(kDefaultFillHolesM == 0.10, "the --fill-holes default text");
  const double w = ParseNumber(o.fill_holes, "--fill-holes");
  if (!std::isfinite(w) || w < 0.0) {
    throw InputError(
        "--fill-holes: the largest hole width to fill must be a finite number of metres >= 0 "
        "(0 fills nothing), got '" +
        o.fill_holes + "'");
  }
  return w;
}

// --crop: six bounds XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX of which any may be left empty, or named
// bounds such as "zmax=0.8" or "xmin=-1,xmax=1"; a bound not given is unbounded.
std::array<double, 6> ParseCropBox(const std::string& text) {
  static constexpr const char* kNames[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 6> box{-kInf, kInf, -kInf, kInf, -kInf, kInf};
  const std::vector<std::string> items = SplitCommaList(text);
  const bool named = text.find('=') != std::string::npos;
  if (!named && items.size() != 6) {
    throw UsageError(
        "--crop: expected six comma-separated bounds XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX "
        "(any may be empty) or named bounds such as zmax=0.8, got '" +
        text + "'");
  }
  std::array<bool, 6> given{};
  for (std::size_t k = 0; k < items.size(); ++k) {
    std::string value = items[k];
    std::size_t slot = k;
    if (named) {
      const std::size_t eq = value.find('=');
      const std::string key = value.substr(0, eq == std::string::npos ? 0 : eq);
      const auto* it = std::find(std::begin(kNames), std::end(kNames), key);
      if (eq == std::string::npos || it == std::end(kNames)) {
        throw UsageError("--crop: '" + items[k] +
                         "' is not a named bound (xmin, xmax, ymin, ymax, zmin or zmax =VALUE)");
      }
      slot = static_cast<std::size_t>(it - std::begin(kNames));
      if (given[slot]) throw UsageError("--crop: " + key + " is given twice in '" + text + "'");
      value = value.substr(eq + 1);
    } else if (value.find_first_not_of(' ') == std::string::npos) {
      continue;  // an empty bound: unbounded
    }
    given[slot] = true;
    box[slot] = ParseNumber(value, "--crop");
  }
  const char* axes[3] = {"X", "Y", "Z"};
  for (int a = 0; a < 3; ++a) {
    if (box[2 * a] > box[2 * a + 1]) {
      throw InputError(std::string("--crop: ") + axes[a] + "MIN must not exceed " + axes[a] +
                       "MAX, got '" + text + "'");
    }
  }
  return box;
}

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
  options.fill_holes_m = ParseFillHoles(o);
  if (!o.crop.empty()) options.crop = ParseCropBox(o.crop);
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

// The options of an elevation image as ElevationImageOptions; UsageError (exit 2) naming the
// option for a missing or bad value.
ElevationImageOptions ParseImageOptions(const MapCommandOptions& o) {
  const std::string what = "the elevation image '" + o.cloud + "'";
  if (o.resolution_option->count() == 0) {
    throw UsageError("--resolution is required for " + what +
                     ": an image does not store its cell size, so give the side of one pixel in "
                     "metres");
  }
  if (o.height_range.empty()) {
    throw UsageError("--height-range ZMIN,ZMAX is required for " + what +
                     ": the heights [m] of grey value 0 and of the largest grey value");
  }
  if (o.crop_option->count() > 0) {
    throw UsageError("--crop applies to point clouds only, not to " + what);
  }
  ElevationImageOptions options;
  options.resolution_m = ParseMapOptions(o).resolution_m;
  const auto range = ParseNumberList(o.height_range, 2, "--height-range");
  if (!(range[0] < range[1])) {
    throw UsageError("--height-range: ZMIN must be below ZMAX, got '" + o.height_range + "'");
  }
  options.z_min_m = range[0];
  options.z_max_m = range[1];
  if (o.empty_value == "none") {
    options.empty_value = std::nullopt;
  } else if (!o.empty_value.empty()) {
    try {
      options.empty_value =
          static_cast<std::uint32_t>(ParseWholeNumber(o.empty_value, "--empty-value", 0, 65535));
    } catch (const UsageError&) {
      throw UsageError("--empty-value: '" + o.empty_value +
                       "' is neither 'none' nor a whole number from 0 to 65535");
    }
  }
  if (!o.origin.empty()) {
    const auto v = ParseNumberList(o.origin, 2, "--origin");
    options.origin = Eigen::Vector2d(v[0], v[1]);
  }
  return options;
}

// --height-range and --empty-value describe images; given with a point cloud they are a usage
// error (exit 2).
void RequireNoImageOptions(const MapCommandOptions& o) {
  for (const auto& [name, value] :
       {std::pair<const char*, const std::string&>{"--height-range", o.height_range},
        {"--empty-value", o.empty_value}}) {
    if (!value.empty()) {
      throw UsageError(std::string(name) +
                       " applies to elevation images (.png) only, not to the "
                       "point cloud '" +
                       o.cloud + "'");
    }
  }
}

// The PCA radii of the features (Section 4.2) and how many cells each covers at the map's cell
// size. A map from an image has one point per cell, so a radius whose disk holds fewer than
// kPcaMinPoints cells leaves every feature at that radius invalid.
struct RadiusCover {
  double radius_m;
  std::size_t disk_cells;
  bool usable;
};
std::vector<RadiusCover> RadiusCovers(double resolution_m) {
  std::vector<RadiusCover> covers;
  for (const double r : FeatureOptions{}.radii_m) {
    const std::size_t cells = CellDisk(r, resolution_m).size();
    covers.push_back({r, cells, cells >= kPcaMinPoints});
  }
  return covers;
}

// Prints the grid lines shared by clouds and images.
void PrintGrid(const ElevationMap& map) {
  const GridGeometry& g = map.geometry();
  const std::size_t valid = map.valid_cell_count();
  const std::size_t filled = map.filled_cell_count();
  const auto range = map.ElevationRange();
  FOOTHOLD_CHECK(range.has_value(), "a map without a valid cell");
  std::cout << "grid " << map.cols() << " x " << map.rows() << " cells of " << g.resolution_m
            << " m, " << valid << " valid (" << FormatFixed(100.0 * valid / g.cell_count(), 1)
            << " %), " << filled << " filled (holes up to " << map.fill_holes_m() << " m), "
            << g.cell_count() - valid - filled << " unknown\n";
  std::cout << "extent x [" << FormatFixed(g.origin.x(), 4) << ", "
            << FormatFixed(g.origin.x() + map.cols() * g.resolution_m, 4) << "] y ["
            << FormatFixed(g.origin.y(), 4) << ", "
            << FormatFixed(g.origin.y() + map.rows() * g.resolution_m, 4) << "] m\n";
  std::cout << "elevation [" << FormatFixed(range->first, 4) << ", "
            << FormatFixed(range->second, 4) << "] m\n";
}

// The coverage of a map built from points (clouds, frames, recordings); a sparse map is warned
// about on stderr, naming `input`.
CoverageReport MeasureAndWarn(const ElevationMap& map, const std::string& input) {
  const CoverageReport c = MeasureCoverage(map);
  const std::string warning = SparseMapWarning(c, map);
  if (!warning.empty()) std::cerr << "foothold: warning: " << input << ": " << warning << "\n";
  return c;
}

// The coverage line printed after PrintGrid.
void PrintCoverage(const ElevationMap& map, const std::string& input) {
  const CoverageReport c = MeasureAndWarn(map, input);
  std::cout << "coverage: the measured cells cover "
            << FormatFixed(100.0 * c.at_map.measured_share, 1) << " % of the "
            << FormatFixed(c.ground_m2, 3) << " m^2 the points reach (blocks of "
            << FormatSignificant(c.block_m, 6) << " m), a median " << c.median_points_per_cell
            << " point" << (c.median_points_per_cell == 1 ? "" : "s") << " a measured cell\n";
}

// The coverage as the JSON key "coverage" (docs/JSON.md).
void AppendCoverageJson(const ElevationMap& map, const std::string& input,
                        nlohmann::ordered_json& j) {
  const CoverageReport c = MeasureAndWarn(map, input);
  const auto or_null = [&](double v) {
    return c.suggested ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  j["coverage"] = {
      {"block", c.block_m},
      {"ground_area", c.ground_m2},
      {"measured_share", c.at_map.measured_share},
      {"median_points_per_cell", c.median_points_per_cell},
      {"sparse", c.sparse()},
      {"suggested_resolution", or_null(c.suggested ? c.suggested->resolution_m : 0.0)},
      {"suggested_measured_share", or_null(c.suggested ? c.suggested->measured_share : 0.0)}};
}

// The grid keys shared by clouds and images, appended to `j`.
void AppendGridJson(const ElevationMap& map, nlohmann::ordered_json& j) {
  const GridGeometry& g = map.geometry();
  const auto range = map.ElevationRange();
  FOOTHOLD_CHECK(range.has_value(), "a map without a valid cell");
  j["cols"] = map.cols();
  j["rows"] = map.rows();
  j["valid_cells"] = map.valid_cell_count();
  j["filled_cells"] = map.filled_cell_count();
  j["unknown_cells"] = g.cell_count() - map.valid_cell_count() - map.filled_cell_count();
  j["fill_holes"] = map.fill_holes_m();
  j["origin"] = {g.origin.x(), g.origin.y()};
  j["resolution"] = g.resolution_m;
  j["z_min"] = range->first;
  j["z_max"] = range->second;
}

int RunCloud(const MapCommandOptions& o) {
  RequireNoImageOptions(o);
  const MapOptions options = ParseMapOptions(o);
  ParseOptionValue([&] { RequireDistinctPaths(o.output, "-o/--output", o.cloud, "CLOUD"); });
  const CloudReadResult read = ReadPointCloud(o.cloud);
  if (options.origin) RequireOriginMapsPoints(o, options, read.cloud);
  const MapBuildResult built =
      BuildElevationMap(read.cloud, options, "point cloud '" + o.cloud + "'");
  const MapBuildStats& s = built.stats;
  FOOTHOLD_CHECK(read.points_read ==
                     s.points_used + read.dropped_nonfinite + s.dropped_crop + s.dropped_outside,
                 "point accounting of " << o.cloud);
  const ElevationMap& map = built.map;
  FOOTHOLD_CHECK(map.valid_cell_count() > 0,
                 "a map with " << s.points_used << " points has no valid cell");
  SaveElevationMap(o.output, map);

  if (o.json) {
    // Keys in the order a reader meets them: points, grid, elevations.
    nlohmann::ordered_json j = {{"points_read", read.points_read},
                                {"points_used", s.points_used},
                                {"points_dropped",
                                 {{"nonfinite", read.dropped_nonfinite},
                                  {"crop", s.dropped_crop},
                                  {"outside", s.dropped_outside}}}};
    AppendGridJson(map, j);
    j["lattice_origin"] = s.lattice_origin;
    AppendCoverageJson(map, "point cloud '" + o.cloud + "'", j);
    PrintJson(j);
    return 0;
  }
  const std::size_t dropped = read.dropped_nonfinite + s.dropped_crop + s.dropped_outside;
  std::cout << "read " << read.points_read << " points from " << o.cloud << " (" << read.format
            << ")\n";
  std::cout << "used " << s.points_used << ", dropped " << dropped << " (non-finite "
            << read.dropped_nonfinite << ", outside the crop box " << s.dropped_crop
            << ", below the origin " << s.dropped_outside << ")\n";
  PrintGrid(map);
  PrintCoverage(map, "point cloud '" + o.cloud + "'");
  if (s.lattice_origin) {
    std::cout << "the points lie on a " << map.resolution_m()
              << " m lattice: origin half a cell below their minimum, so each lies at a cell "
                 "centre (--origin min for Eq. 7)\n";
  }
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

// The frames of a --frames-dir folder placed in the map, at their initial or registered poses.
struct PlacedFrames {
  std::string poses_path;                // the folder's poses.json
  std::vector<std::string> frame_paths;  // of every frame, in the order of `poses`
  std::vector<FramePose> poses;          // with "estimated" and "status"
  PointCloud cloud;                      // the accepted frames' points in the map frame
  int accepted{0}, rejected{0};
  int isolated{0};      // of the rejected: linked only to frames not linked to the map frame
  std::string summary;  // how the graph registered them (--register graph), else empty
  std::size_t points_read{0}, dropped_nonfinite{0};
  std::size_t no_measurement{0};  // depth-image pixels of value 0
  bool depth_images{false};       // the frames are depth images
};

// A registered frame's "status" (docs/LOCALISATION.md).
std::string Status(const RegistrationResult& r, bool first) {
  std::string status = !r.accepted ? "rejected: " + r.reason
                       : first     ? "defines the map frame"
                                   : "registered";
  if (r.accepted && r.free_directions > 0) {
    status += " (" + std::to_string(6 - r.free_directions) + " of 6 directions constrained)";
  }
  return status;
}

// The registration of each frame to the map of the frames accepted before it (the first defines
// the map frame); a frame with a covariance is fused with it (FusePoseWithPrior) and enters the
// map at the fused pose.
class FrameMapper {
 public:
  // Registers frame `f` from its initial pose; sets its status and estimated pose (and
  // covariance) and returns the pose its points enter the map at, or nullopt when rejected.
  std::optional<Eigen::Isometry3d> Place(FramePose& f, const std::vector<Eigen::Vector3d>& points) {
    const Eigen::Isometry3d initial = PoseFromArray(f.initial);
    const bool first = !placed_any_;
    RegistrationResult r;
    if (first) {
      r.X_W_C = initial;
      r.accepted = true;
    } else {
      r = RegisterFrame(target_, points, initial, options_);
    }
    f.status = Status(r, first);
    if (!r.accepted) {
      f.estimated = f.initial;
      return std::nullopt;
    }
    Eigen::Isometry3d X = r.X_W_C;
    if (!first && f.covariance) {
      PoseCovariance P;
      X = FusePoseWithPrior(r, initial, *f.covariance, options_, &P);
      f.estimated_covariance = P;
    }
    f.estimated = PoseToArray(X);
    std::vector<Eigen::Vector3d> points_W;
    points_W.reserve(points.size());
    for (const Eigen::Vector3d& p : points) points_W.push_back(X * p);
    target_.Add(points_W);
    placed_any_ = true;
    return X;
  }

 private:
  bool placed_any_{false};
  RegistrationOptions options_;
  RegistrationTarget target_{options_};
};

// The status of frame k in the graph's result.
std::string GraphStatus(const GraphFrame& g) {
  switch (g.status) {
    case GraphFrameStatus::kMapFrame: return "defines the map frame";
    case GraphFrameStatus::kRegistered:
      return "registered (graph, " + std::to_string(g.edges) + " edge" + (g.edges == 1 ? "" : "s") +
             (g.edges_left_out > 0 ? ", " + std::to_string(g.edges_left_out) + " left out" : "") +
             ")";
    case GraphFrameStatus::kIsolated: return "isolated: " + g.reason;
    case GraphFrameStatus::kRejected: break;
  }
  return "rejected: " + g.reason;
}

// Every frame registered to the keyframes it overlaps and all poses optimised together
// (RegisterFramesAsGraph); a frame with a covariance in the pose list gets a prior at its
// initial pose. Sets each frame's status and estimated pose; returns the pose its points enter
// the map at, nullopt for a rejected or isolated frame.
std::vector<std::optional<Eigen::Isometry3d>> PlaceByGraph(
    const std::vector<std::vector<Eigen::Vector3d>>& points, PlacedFrames* out) {
  std::vector<Eigen::Isometry3d> initial;
  std::vector<std::optional<PoseMatrix6>> priors;
  for (const FramePose& f : out->poses) {
    initial.push_back(PoseFromArray(f.initial));
    priors.push_back(f.covariance);
  }
  const GraphRegistrationResult g = RegisterFramesAsGraph(points, initial, priors);
  std::vector<std::optional<Eigen::Isometry3d>> placed(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const GraphFrame& frame = g.frames[k];
    FramePose& f = out->poses[k];
    f.status = GraphStatus(frame);
    const bool left_out =
        frame.status == GraphFrameStatus::kRejected || frame.status == GraphFrameStatus::kIsolated;
    f.estimated = left_out ? f.initial : PoseToArray(frame.X_W_C);
    if (!left_out) placed[k] = frame.X_W_C;
  }
  out->isolated = g.isolated;
  std::ostringstream summary;
  summary << "graph of " << g.keyframes << " keyframes and " << g.edges << " edges ("
          << g.edges_rejected << " registrations rejected, " << g.edges_inconsistent
          << " edges left out as inconsistent); " << g.isolated
          << " frames isolated from the map frame";
  out->summary = summary.str();
  return placed;
}

// Frames one by one: at their initial poses, or (`chain`) each registered to the map of the
// frames accepted before it (FrameMapper).
std::vector<std::optional<Eigen::Isometry3d>> PlaceOneByOne(
    const std::vector<std::vector<Eigen::Vector3d>>& points, bool chain, PlacedFrames* out) {
  FrameMapper mapper;
  std::vector<std::optional<Eigen::Isometry3d>> placed(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    FramePose& f = out->poses[k];
    if (chain) {
      placed[k] = mapper.Place(f, points[k]);
      continue;
    }
    f.status = "initial pose";
    f.estimated = f.initial;
    placed[k] = PoseFromArray(f.initial);
  }
  return placed;
}

PlacedFrames PlaceFrames(const MapCommandOptions& o) {
  FrameFolder folder(o.frames_dir);
  PlacedFrames out;
  out.poses_path = (std::filesystem::path(o.frames_dir) / "poses.json").string();
  out.poses = folder.poses();
  out.frame_paths = folder.frame_paths();
  out.depth_images = out.poses.front().depth.has_value();
  std::vector<std::vector<Eigen::Vector3d>> points;
  for (std::size_t k = 0; k < out.poses.size(); ++k) {
    FramePoints read = folder.Load(k);
    out.points_read += read.points_read;
    out.dropped_nonfinite += read.dropped_nonfinite;
    out.no_measurement += read.no_measurement;
    points.push_back(std::move(read.points_C));
  }
  const std::vector<std::optional<Eigen::Isometry3d>> placed =
      o.register_method == "graph" ? PlaceByGraph(points, &out)
                                   : PlaceOneByOne(points, o.register_method == "chain", &out);
  for (std::size_t k = 0; k < points.size(); ++k) {
    (placed[k] ? out.accepted : out.rejected) += 1;
    if (!placed[k]) continue;
    for (const Eigen::Vector3d& p : points[k]) out.cloud.points.push_back(*placed[k] * p);
  }
  return out;
}

// Mean and largest distance [m] and angle [deg] of the poses `which` picks from the truth, over
// the frames that have one.
struct PoseErrorStats {
  int frames{0};
  double mean_m{0}, max_m{0}, mean_deg{0}, max_deg{0};
};

PoseErrorStats ErrorStats(const std::vector<FramePose>& poses, bool estimated) {
  PoseErrorStats s;
  for (const FramePose& f : poses) {
    if (!f.truth) continue;
    const Eigen::Isometry3d T = PoseFromArray(*f.truth);
    const Eigen::Isometry3d X = PoseFromArray(estimated ? *f.estimated : f.initial);
    const double m = (X.translation() - T.translation()).norm();
    const double deg =
        Eigen::AngleAxisd(T.linear().transpose() * X.linear()).angle() * 180.0 / 3.14159265358979;
    ++s.frames;
    s.mean_m += m;
    s.mean_deg += deg;
    s.max_m = std::max(s.max_m, m);
    s.max_deg = std::max(s.max_deg, deg);
  }
  if (s.frames > 0) {
    s.mean_m /= s.frames;
    s.mean_deg /= s.frames;
  }
  return s;
}

nlohmann::ordered_json ErrorJson(const PoseErrorStats& s) {
  return {{"frames", s.frames},
          {"mean_m", s.mean_m},
          {"max_m", s.max_m},
          {"mean_deg", s.mean_deg},
          {"max_deg", s.max_deg}};
}

// Neither output may replace an input of the folder (its pose list or a frame, also through a
// link): UsageError naming both.
void RequireOutputsOutsideFrames(const MapCommandOptions& o, const PlacedFrames& placed) {
  for (const auto& [path, option] :
       {std::pair{o.output, "-o/--output"}, {o.poses_out, "--poses-out"}}) {
    RequireDistinctPaths(path, option, placed.poses_path, "the folder's pose list");
    for (const std::string& frame : placed.frame_paths) {
      RequireDistinctPaths(path, option, frame, "the frame");
    }
  }
}

int RunFrames(const MapCommandOptions& o) {
  if (o.poses_out.empty()) throw UsageError("--frames-dir: --poses-out FILE is required");
  RequireDistinctOutputs(o.output, "-o/--output", o.poses_out, "--poses-out");
  const MapOptions options = ParseMapOptions(o);
  PlacedFrames placed = PlaceFrames(o);
  RequireOutputsOutsideFrames(o, placed);
  if (placed.cloud.empty()) throw InputError("--frames-dir " + o.frames_dir + ": no frame placed");
  const MapBuildResult built =
      BuildElevationMap(placed.cloud, options, "frames of '" + o.frames_dir + "'");
  const std::string poses_text = FramePosesToJson(placed.poses);
  // Both or neither: a poses file that cannot be written leaves no map either.
  WriteFilesAtomically(
      {ElevationMapOutput(o.output, built.map),
       OutputFile{o.poses_out, [&](std::ostream& out) { out << poses_text; }, false}});
  const PoseErrorStats initial = ErrorStats(placed.poses, false);
  const PoseErrorStats estimated = ErrorStats(placed.poses, true);
  if (o.json) {
    nlohmann::ordered_json j = {{"frames", placed.poses.size()},
                                {"accepted", placed.accepted},
                                {"rejected", placed.rejected},
                                {"registered", o.register_frames},
                                {"registration", o.register_frames ? o.register_method : "none"},
                                {"isolated", placed.isolated},
                                {"points_read", placed.points_read},
                                {"points_dropped_nonfinite", placed.dropped_nonfinite}};
    if (placed.depth_images) j["points_dropped_no_depth"] = placed.no_measurement;
    j["points_used"] = built.stats.points_used;
    if (initial.frames > 0) {
      j["pose_error_initial"] = ErrorJson(initial);
      j["pose_error_estimated"] = ErrorJson(estimated);
    }
    AppendGridJson(built.map, j);
    AppendCoverageJson(built.map, "frames of '" + o.frames_dir + "'", j);
    PrintJson(j);
    return 0;
  }
  std::cout << "placed " << placed.accepted << " of " << placed.poses.size() << " frames ("
            << placed.rejected << " rejected) "
            << (o.register_frames ? "registered (" + o.register_method + ")"
                                  : std::string("at their initial poses"))
            << ", " << built.stats.points_used << " points (" << placed.dropped_nonfinite
            << " non-finite dropped"
            << (placed.depth_images ? ", " + std::to_string(placed.no_measurement) +
                                          " depth pixels without a measurement"
                                    : std::string())
            << ")\n";
  if (!placed.summary.empty()) std::cout << placed.summary << "\n";
  if (initial.frames > 0) {
    std::cout << "pose error against the truth: initial mean " << initial.mean_m << " m / "
              << initial.mean_deg << " deg (max " << initial.max_m << " m / " << initial.max_deg
              << " deg), estimated mean " << estimated.mean_m << " m / " << estimated.mean_deg
              << " deg (max " << estimated.max_m << " m / " << estimated.max_deg << " deg)\n";
  }
  PrintGrid(built.map);
  PrintCoverage(built.map, "frames of '" + o.frames_dir + "'");
  std::cout << "wrote " << o.output << " and " << o.poses_out << "\n";
  return 0;
}

// True when INPUT is a recording: told by its content (or a rosbag2 folder), or named so.
bool IsRecording(const MapCommandOptions& o) {
  const std::string ext = LowerExtension(o.cloud);
  return DetectRecordingFormat(o.cloud).has_value() || ext == ".bag" || ext == ".mcap" ||
         ext == ".db3";
}

// --topic, --frame, --messages and --list-topics describe recordings; with another input they
// are a usage error (exit 2).
void RequireNoRecordingOptions(const MapCommandOptions& o) {
  const bool given = !o.topic.empty() || !o.frame.empty() || o.messages != "all" || o.list_topics;
  if (given) {
    throw UsageError(
        "--topic, --frame, --messages and --list-topics apply to recordings (ROS 1 "
        "or ROS 2 bags, docs/ROS.md) only, not to '" +
        o.cloud + "'");
  }
}

// --list-topics: every topic with its types and message count.
int ListTopics(const MapCommandOptions& o) {
  const Recording r = ReadRecording(o.cloud, {});
  if (o.json) {
    nlohmann::ordered_json topics = nlohmann::ordered_json::array();
    for (const RecordingTopic& t : r.topics) {
      topics.push_back({{"name", t.name}, {"types", t.types}, {"messages", t.messages}});
    }
    PrintJson(nlohmann::ordered_json{{"recording", o.cloud},
                                     {"format", r.format_name},
                                     {"chunks", r.chunks},
                                     {"topics", topics}});
    return 0;
  }
  std::cout << "recording " << o.cloud << " (" << r.format_name << ", " << r.chunks
            << " chunks): " << r.topics.size() << " topics\n";
  for (const RecordingTopic& t : r.topics) {
    std::cout << "  " << t.name << "  ";
    for (std::size_t k = 0; k < t.types.size(); ++k) std::cout << (k ? " and " : "") << t.types[k];
    std::cout << "  " << t.messages << (t.messages == 1 ? " message\n" : " messages\n");
  }
  return 0;
}

// Without --topic: a usage error listing the topics the recording has.
[[noreturn]] void ThrowTopicRequired(const MapCommandOptions& o) {
  const Recording r = ReadRecording(o.cloud, {});
  throw UsageError("--topic is required for the recording '" + o.cloud +
                   "' (a PointCloud2 topic); its topics: " + r.TopicList());
}

void PrintRecordingText(const MapCommandOptions& o, const RecordingClouds& c,
                        const MapBuildStats& s) {
  std::cout << "read " << c.selected << " of " << c.topic_messages << " messages of " << o.topic
            << " (--messages " << o.messages << ") from " << o.cloud << "\n";
  std::cout << "placed " << c.frames.size() << " in frame '" << c.frame << "' (" << c.tf_transforms
            << " TF transforms read); " << c.skipped_no_transform
            << " skipped without a transform at their stamp";
  if (c.skipped_no_transform > 0) {
    std::cout << " (the first, message " << c.first_skipped << ": " << c.first_skip_problem << ")";
  }
  std::cout << "\n";
  const std::size_t dropped = c.nonfinite() + s.dropped_crop + s.dropped_outside;
  std::cout << "points " << c.points_total() << ", used " << s.points_used << ", dropped "
            << dropped << " (non-finite " << c.nonfinite() << ", outside the crop box "
            << s.dropped_crop << ", below the origin " << s.dropped_outside << ")\n";
}

nlohmann::ordered_json RecordingJson(const MapCommandOptions& o, const RecordingClouds& c,
                                     const MapBuildStats& s) {
  return {
      {"recording", o.cloud},
      {"topic", o.topic},
      {"frame", c.frame},
      {"messages_on_topic", c.topic_messages},
      {"messages_selected", c.selected},
      {"messages_placed", c.frames.size()},
      {"messages_skipped_no_transform", c.skipped_no_transform},
      {"tf_transforms", c.tf_transforms},
      {"points_read", c.points_total()},
      {"points_used", s.points_used},
      {"points_dropped",
       {{"nonfinite", c.nonfinite()}, {"crop", s.dropped_crop}, {"outside", s.dropped_outside}}}};
}

int RunRecording(const MapCommandOptions& o) {
  RequireNoImageOptions(o);
  if (o.list_topics) return ListTopics(o);
  if (o.output.empty()) throw UsageError("map: -o/--output is required");
  const MapOptions options = ParseMapOptions(o);
  RecordingCloudOptions ro;
  ro.topic = o.topic;
  ro.frame = o.frame;
  ro.messages = ParseMessageSelection(o.messages);
  ParseOptionValue([&] { RequireDistinctPaths(o.output, "-o/--output", o.cloud, "RECORDING"); });
  if (o.topic.empty()) ThrowTopicRequired(o);
  const RecordingClouds clouds = ReadRecordingClouds(o.cloud, ro);
  PointCloud cloud;
  cloud.points = clouds.PointsInFrame();
  if (options.origin) RequireOriginMapsPoints(o, options, cloud);
  const std::string what = "recording '" + o.cloud + "', topic '" + o.topic + "'";
  const MapBuildResult built = BuildElevationMap(cloud, options, what);
  const MapBuildStats& s = built.stats;
  FOOTHOLD_CHECK(cloud.size() == s.points_used + s.dropped_crop + s.dropped_outside,
                 "point accounting of " << o.cloud);
  SaveElevationMap(o.output, built.map);
  if (o.json) {
    nlohmann::ordered_json j = RecordingJson(o, clouds, s);
    AppendGridJson(built.map, j);
    j["lattice_origin"] = s.lattice_origin;
    AppendCoverageJson(built.map, what, j);
    PrintJson(j);
    return 0;
  }
  PrintRecordingText(o, clouds, s);
  PrintGrid(built.map);
  PrintCoverage(built.map, what);
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

int RunImage(const MapCommandOptions& o) {
  const ElevationImageOptions options = ParseOptionValue([&] { return ParseImageOptions(o); });
  ParseOptionValue([&] { RequireDistinctPaths(o.output, "-o/--output", o.cloud, "IMAGE"); });
  const GrayImage image = LoadGrayPng(o.cloud);
  const std::string what = "elevation image '" + o.cloud + "'";
  if (options.empty_value) {
    if (const auto problem = EmptyValueProblem(*options.empty_value, image.bit_depth)) {
      throw UsageError("--empty-value " + o.empty_value + " for the " + what + " " + *problem);
    }
  }
  const double fill_holes = ParseOptionValue([&] { return ParseFillHoles(o); });
  ElevationImageResult built = ElevationMapFromImage(image, options, what);
  FillHoles(built.map, fill_holes);
  const ElevationMap& map = built.map;
  SaveElevationMap(o.output, map);
  const ElevationImageStats& s = built.stats;
  const std::vector<RadiusCover> covers = RadiusCovers(map.resolution_m());
  if (o.json) {
    nlohmann::ordered_json j = {
        {"image", o.cloud},
        {"bit_depth", s.bit_depth},
        {"pixels", s.pixels},
        {"empty_pixels", s.empty_pixels},
        {"empty_value_pixels", s.empty_value_pixels},
        {"transparent_pixels", s.transparent_pixels},
        {"empty_value", options.empty_value ? nlohmann::ordered_json(*options.empty_value)
                                            : nlohmann::ordered_json(nullptr)},
        {"height_range", {options.z_min_m, options.z_max_m}}};
    AppendGridJson(map, j);
    nlohmann::ordered_json radii = nlohmann::ordered_json::array();
    for (const RadiusCover& c : covers) {
      radii.push_back({{"radius", c.radius_m}, {"disk_cells", c.disk_cells}, {"usable", c.usable}});
    }
    j["pca_radii"] = radii;
    PrintJson(j);
    return 0;
  }
  std::cout << "read " << s.pixels << " pixels (" << image.width << " x " << image.height << ", "
            << s.bit_depth << "-bit) from " << o.cloud << "\n";
  std::cout << "empty " << s.empty_pixels << " pixels ("
            << (options.empty_value ? "grey value " + std::to_string(*options.empty_value) + ": " +
                                          std::to_string(s.empty_value_pixels)
                                    : std::string("no empty grey value"))
            << ", transparent: " << s.transparent_pixels << "); grey 0 .. " << image.max_value()
            << " spans heights [" << o.height_range << "] m\n";
  PrintGrid(map);
  for (const RadiusCover& c : covers) {
    std::cout << "PCA radius " << c.radius_m << " m covers " << c.disk_cells << " cell"
              << (c.disk_cells == 1 ? "" : "s")
              << (c.usable ? ""
                           : ": fewer than the 3 points a PCA needs (one point per cell), "
                             "so every feature at this radius is invalid")
              << "\n";
  }
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

std::function<int()> SetupMap(CLI::App& app) {
  auto o = std::make_shared<MapCommandOptions>();
  auto* input = app.add_option("INPUT", o->cloud,
                               "point cloud file (.pcd, .ply, .xyz, .txt or .csv), greyscale "
                               "elevation image (.png, docs/RASTER.md), or recording (a ROS 1 bag, "
                               "an MCAP file, a rosbag2 folder or .db3, told by its content; "
                               "docs/ROS.md)");
  auto* frames_dir = app.add_option(
      "--frames-dir", o->frames_dir,
      "instead of INPUT: a folder of camera frames and their poses.json (foothold scan "
      "--frames-dir, docs/LOCALISATION.md); default: none, INPUT is read");
  input->excludes(frames_dir);
  app.add_option("--register", o->register_method,
                 "with --frames-dir: register the frames instead of placing each at its initial "
                 "pose (without --register): 'graph' (given alone) registers every frame to the "
                 "keyframes it overlaps and optimises all poses together; 'chain' registers each "
                 "frame to the map of the frames before it (docs/LOCALISATION.md)")
      ->expected(0, 1)
      ->default_str("graph")
      ->check(CLI::IsMember({"graph", "chain"}))
      ->needs(frames_dir);
  app.add_option("--poses-out", o->poses_out,
                 "with --frames-dir (required, no default): the pose list with each frame's "
                 "estimated pose and status")
      ->needs(frames_dir);
  app.add_option("-o,--output", o->output,
                 "map file to write (docs/MAP_FORMAT.md); required (no default) but with "
                 "--list-topics");
  app.add_option("--topic", o->topic,
                 "recording only (required, no default): the sensor_msgs/PointCloud2 topic to map "
                 "(docs/ROS.md)");
  app.add_option("--frame", o->frame,
                 "recording only: the frame to map in, each cloud placed through the recording's "
                 "TF at its stamp; default: the first cloud's own frame");
  app.add_option("--messages", o->messages,
                 "recording only: which messages of the topic, by index from 0: all (default), "
                 "first, last, N, A:B (inclusive) or A: (to the last)");
  app.add_flag("--list-topics", o->list_topics,
               "recording only: list its topics (types, message counts) and write nothing");
  o->resolution_option = app.add_option(
      "--resolution", o->resolution,
      "cell side R [m] (default 0.01, as Table 6; required for an image: one pixel's side)");
  app.add_option("--origin", o->origin,
                 "grid origin X,Y [m], or 'min' for the cloud's min x, y (Eq. 7); default: the "
                 "min x, y, or half a cell below it when the points lie on the grid's lattice "
                 "(voxel-filtered clouds); 0,0 for an image; points below the origin are dropped "
                 "as outside");
  app.add_option("--fill-holes", o->fill_holes,
                 "fill holes up to this width [m] into the filled layer, 0 for none "
                 "(docs/MAP_FORMAT.md)");
  o->crop_option = app.add_option(
      "--crop", o->crop,
      "keep only points in XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX [m] (closed box; an empty bound is "
      "unbounded: ,,,,,0.8), or in named bounds such as zmax=0.8 or xmin=-1,xmax=1; default: keep "
      "all");
  app.add_option(
      "--height-range", o->height_range,
      "image only (required, no default): heights ZMIN,ZMAX [m] of grey 0 and of the largest grey "
      "value (255 or 65535)");
  app.add_option("--empty-value", o->empty_value,
                 "image only: grey value V (0 .. 65535) of empty cells, or 'none' (default 0)");
  app.add_flag("--json", o->json, "print one JSON object");
  app.footer(
      "Cell (i, j) covers [x0 + i R, x0 + (i+1) R) x [y0 + j R, y0 + (j+1) R); its elevation is "
      "the mean z of its points (Eq. 10) and it is valid when it has one (Eq. 11). An image "
      "pixel is one cell, image column i, image row 0 the largest y (docs/RASTER.md). Nothing is "
      "written when an error occurs.");
  return [o]() {
    o->register_frames = !o->register_method.empty();
    if (o->cloud.empty() && o->frames_dir.empty()) {
      throw UsageError("map: give INPUT or --frames-dir DIR");
    }
    if (!o->cloud.empty() && IsRecording(*o)) return RunRecording(*o);
    RequireNoRecordingOptions(*o);
    if (o->output.empty()) throw UsageError("map: -o/--output is required");
    if (!o->frames_dir.empty()) return RunFrames(*o);
    return IsElevationImage(o->cloud) ? RunImage(*o) : RunCloud(*o);
  };
}

}  // namespace

FOOTHOLD_COMMAND("map", "elevation map from a point cloud file, an elevation image or a recording",
                 20, SetupMap);

}  // namespace foothold::cli
