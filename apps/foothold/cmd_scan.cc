// foothold scan: a simulated TOF point cloud of a terrain scene. The robot walks its trunk along
// +x over the scene at the default body height, one SR4000-like frame every 0.1 m, and the frames
// are fused in the world frame (docs/SIMULATION.md).
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/parse.h"
#include "foothold/io/frame_poses.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"
#include "progress_bar.h"
#include "signal_cleanup.h"

namespace foothold::cli {
namespace {

struct ScanCommandOptions {
  std::string scene;
  std::string output;
  std::string frames_dir;
  int frames{0};
  int lanes{0};
  std::uint64_t seed{1};
  std::uint64_t scene_seed{7};
  std::string noise{"all"};
  std::string step_x;
  std::string pose_sigma_m{"0"};
  std::string pose_sigma_deg{"0"};
  bool ascii{false};
  bool json{false};
  bool quiet{false};
};

std::unique_ptr<Terrain> MakeScene(const ScanCommandOptions& o) {
  if (o.scene != "flat" && o.scene != "step" && o.scene != "steps" && o.scene != "rough") {
    throw UsageError("--scene: unknown scene '" + o.scene +
                     "'; expected flat, step, steps or rough");
  }
  if (!o.step_x.empty()) {
    if (o.scene != "step") {
      throw UsageError("--step-x: applies only to --scene step, not to '" + o.scene + "'");
    }
    StepSpec spec;
    spec.center_W.x() = ParseNumber(o.step_x, "--step-x");
    const double half = 0.5 * spec.depth_m;
    if (spec.center_W.x() - half < spec.extent[0] || spec.center_W.x() + half > spec.extent[1]) {
      throw UsageError("--step-x: the step centred at x = " + o.step_x +
                       " m does not fit in the scene's x range [" + std::to_string(spec.extent[0]) +
                       ", " + std::to_string(spec.extent[1]) + "] m");
    }
    return MakeStepTerrain(spec);
  }
  return MakeTerrainByName(o.scene, o.scene_seed);
}

double NonNegative(const std::string& text, const char* option) {
  const double v = ParseNumber(text, option);
  if (v < 0.0) throw UsageError(std::string(option) + ": must be >= 0, got '" + text + "'");
  return v;
}

// Writes every frame of the scan as DIR/frame_KKKK.pcd (points in the camera frame) and
// DIR/poses.json, into a temporary folder renamed to DIR at the end (no partial output). The
// first frame's initial pose is exact: it defines the map frame.
TofScanResult WriteFrames(World& world, const std::vector<Eigen::Isometry3d>& path,
                          const TofScanOptions& options, StagedFolder& staged, bool ascii) {
  namespace fs = std::filesystem;
  const fs::path temp(staged.path());
  std::vector<FramePose> poses;
  const TofScanResult scan = ScanFrames(
      world, path, options,
      [&](std::size_t k, const TofFrame& frame, const Eigen::Isometry3d& X_W_C,
          const Eigen::Isometry3d& X_W_C_perturbed) {
        std::ostringstream name;
        name << "frame_" << std::setw(4) << std::setfill('0') << k << ".pcd";
        PointCloud cloud;
        cloud.points = frame.points_C;
        WritePointCloud((temp / name.str()).string(), cloud, ascii);
        poses.push_back({name.str(), options.camera.Name(), PoseToArray(X_W_C),
                         PoseToArray(k == 0 ? X_W_C : X_W_C_perturbed), std::nullopt, ""});
      });
  WriteFramePoses((temp / "poses.json").string(), poses);
  staged.Commit();
  return scan;
}

std::function<int()> SetupScan(CLI::App& app) {
  auto o = std::make_shared<ScanCommandOptions>();
  app.add_option("--scene", o->scene, "terrain scene: flat, step, steps or rough")->required();
  auto* output = app.add_option("-o,--output", o->output,
                                "point cloud to write: .pcd or .ply (no default: -o or "
                                "--frames-dir is required)");
  auto* frames_dir =
      app.add_option("--frames-dir", o->frames_dir,
                     "write each frame as a cloud in the camera frame plus poses.json into this "
                     "new or empty folder (docs/LOCALISATION.md) instead of one fused cloud; "
                     "default: none, -o is written");
  output->excludes(frames_dir);
  app.add_option("--frames", o->frames,
                 "frames per lane (default: one every 0.1 m of the scene); frames x lanes at "
                 "most 1000")
      ->check(IntRange(1, kMaxScanRays / TofCameraParams{}.pixel_count()))
      ->default_str("auto");  // 0 inside means "from the scene", not a value one may give
  app.add_option("--lanes", o->lanes,
                 "parallel passes along +x (default: enough to cover the scene's width)")
      ->check(IntRange(1, kMaxScanRays / TofCameraParams{}.pixel_count()))
      ->default_str("auto");
  AddSeedOption(app, o->seed, "seed of the sensor noise");
  AddSeedOption(app, o->scene_seed, "seed of the steps and rough scenes", "--scene-seed");
  app.add_option("--noise", o->noise,
                 "comma list of noise models: none, range, mixed, dropout, all");
  app.add_option("--step-x", o->step_x, "x of the step's centre [m] (scene step; default 2.0)");
  app.add_option("--pose-sigma", o->pose_sigma_m,
                 "per-frame pose error, translation sigma per axis [m]: of the fused cloud's "
                 "frames, or of the initial poses in --frames-dir (the first frame's is exact)");
  app.add_option("--pose-sigma-deg", o->pose_sigma_deg,
                 "per-frame pose error, rotation sigma per axis [deg]; as --pose-sigma");
  app.add_flag("--ascii", o->ascii, "write ASCII PCD/PLY instead of binary");
  app.add_flag("--json", o->json, "print one JSON object");
  AddQuietFlag(app, o->quiet);
  app.footer(
      "The camera is a SwissRanger SR4000 (176 x 144 pixels, 43.6 x 34.6 deg, 0.1-5 m) at the "
      "front of the trunk, pitched 33 deg down; the trunk moves along +x at 0.62 m in parallel "
      "lanes over the scene. Nothing is written when an error occurs.");
  return [o]() {
    if (o->output.empty() && o->frames_dir.empty()) {
      throw UsageError("scan: give -o CLOUD (one fused cloud) or --frames-dir DIR (the frames)");
    }
    std::optional<StagedFolder> staged;  // --frames-dir: new or empty, built beside it
    if (!o->frames_dir.empty()) {
      RemoveStagedFoldersOnSignal();
      staged.emplace(o->frames_dir, "--frames-dir");
    }
    const std::string extension = LowerExtension(o->output);
    if (o->frames_dir.empty() && extension != ".pcd" && extension != ".ply") {
      throw UsageError("-o: the output '" + o->output +
                       "' must end in .pcd or .ply (the format is chosen by the extension)");
    }
    const std::unique_ptr<Terrain> terrain = MakeScene(*o);
    TofScanOptions options;
    options.noise = ParseOptionValue([&] { return TofNoiseOptions::Parse(o->noise, "--noise"); });
    options.seed = o->seed;
    options.pose_sigma_m = NonNegative(o->pose_sigma_m, "--pose-sigma");
    options.pose_sigma_deg = NonNegative(o->pose_sigma_deg, "--pose-sigma-deg");
    const RobotModel robot = RobotModel::Paper();
    World world(robot, *terrain);
    const int lane_count =
        o->lanes > 0 ? o->lanes : DefaultScanLanes(*terrain, robot, options.camera);
    const int frame_count =
        o->frames > 0 ? o->frames : DefaultScanFrames(*terrain, robot, options.camera, lane_count);
    RequireScanWithinLimit(
        static_cast<double>(frame_count) * lane_count, options.camera.pixel_count(),
        "--frames " + std::to_string(frame_count) + " x --lanes " + std::to_string(lane_count));
    const auto path = DefaultScanPath(*terrain, robot, options.camera, frame_count, lane_count);
    ProgressBar bar(o->quiet);
    options.progress = bar.Callback();
    const bool frames = !o->frames_dir.empty();
    const TofScanResult scan = frames ? WriteFrames(world, path, options, *staged, o->ascii)
                                      : ScanWithTof(world, path, options);
    const std::size_t points = frames ? scan.rays - scan.dropped.total() : scan.cloud.size();
    if (!frames && scan.cloud.empty()) {
      throw InputError("--scene " + o->scene + ": the scan measured no point; nothing written");
    }
    if (!frames) WritePointCloud(o->output, scan.cloud, o->ascii);
    const std::string written = frames ? o->frames_dir : o->output;

    const TofNoiseOptions& n = options.noise;
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    if (n.range_noise) models.push_back("range");
    if (n.mixed_pixels) models.push_back("mixed");
    if (n.grazing_dropout) models.push_back("dropout");
    if (o->json) {
      const nlohmann::ordered_json out = {{"scene", terrain->name()},
                                          {"output", written},
                                          {"points", points},
                                          {"frames", scan.frames},
                                          {"lanes", lane_count},
                                          {"rays", scan.rays},
                                          {"mixed", scan.mixed},
                                          {"dropped",
                                           {{"total", scan.dropped.total()},
                                            {"no_return", scan.dropped.no_return},
                                            {"out_of_range", scan.dropped.out_of_range},
                                            {"grazing", scan.dropped.grazing}}},
                                          {"noise",
                                           {{"models", models},
                                            {"seed", o->seed},
                                            {"range_sigma0_m", n.range_sigma0_m},
                                            {"range_sigma2_per_m", n.range_sigma2_per_m},
                                            {"mixed_jump_m", n.mixed_jump_m},
                                            {"mixed_probability", n.mixed_probability},
                                            {"max_incidence_deg", n.max_incidence_deg},
                                            {"pose_sigma_m", options.pose_sigma_m},
                                            {"pose_sigma_deg", options.pose_sigma_deg}}}};
      PrintJson(out);
      return 0;
    }
    std::cout << "scene " << terrain->name() << " (" << world.terrain_mjcf().kind << "), "
              << scan.frames << " frames in " << lane_count << " lane(s), " << scan.rays
              << " rays\n";
    std::cout << "points " << points << ", mixed " << scan.mixed << "\n";
    std::cout << "dropped " << scan.dropped.total() << " (no return " << scan.dropped.no_return
              << ", out of range " << scan.dropped.out_of_range << ", grazing "
              << scan.dropped.grazing << ")\n";
    std::cout << "noise " << n.EnabledList() << " (seed " << o->seed;
    if (n.range_noise) {
      std::cout << "; range sigma " << n.range_sigma0_m << " m + " << n.range_sigma2_per_m
                << " m^-1 r^2";
    }
    if (n.mixed_pixels) {
      std::cout << "; mixed jump " << n.mixed_jump_m << " m, probability " << n.mixed_probability;
    }
    if (n.grazing_dropout) std::cout << "; dropout above " << n.max_incidence_deg << " deg";
    std::cout << "; pose sigma " << options.pose_sigma_m << " m, " << options.pose_sigma_deg
              << " deg)\n";
    std::cout << "wrote " << written << (frames ? " (one cloud per frame and poses.json)" : "")
              << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("scan", "simulated TOF point cloud of a terrain scene", 30, SetupScan);

}  // namespace foothold::cli
