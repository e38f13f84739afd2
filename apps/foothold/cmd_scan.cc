// foothold scan: a simulated TOF point cloud of a terrain scene. The robot walks its trunk along
// +x over the scene at the default body height, one SR4000-like frame every 0.1 m, and the frames
// are fused in the world frame (docs/SIMULATION.md).
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "command.h"
#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/core/parse.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/robot/robot_model.h"
#include "foothold/sim/tof_scan.h"
#include "foothold/sim/world.h"
#include "foothold/terrain/terrain.h"
#include "progress_bar.h"

namespace foothold::cli {
namespace {

struct ScanCommandOptions {
  std::string scene;
  std::string output;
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

std::function<int()> SetupScan(CLI::App& app) {
  auto o = std::make_shared<ScanCommandOptions>();
  app.add_option("--scene", o->scene, "terrain scene: flat, step, steps or rough")->required();
  app.add_option("-o,--output", o->output, "point cloud to write: .pcd or .ply")->required();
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
                 "per-frame registration error, translation sigma per axis [m]");
  app.add_option("--pose-sigma-deg", o->pose_sigma_deg,
                 "per-frame registration error, rotation sigma per axis [deg]");
  app.add_flag("--ascii", o->ascii, "write ASCII PCD/PLY instead of binary");
  app.add_flag("--json", o->json, "print one JSON object");
  AddQuietFlag(app, o->quiet);
  app.footer(
      "The camera is a SwissRanger SR4000 (176 x 144 pixels, 43.6 x 34.6 deg, 0.1-5 m) at the "
      "front of the trunk, pitched 33 deg down; the trunk moves along +x at 0.62 m in parallel "
      "lanes over the scene. Nothing is written when an error occurs.");
  return [o]() {
    const std::string extension = LowerExtension(o->output);
    if (extension != ".pcd" && extension != ".ply") {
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
    const TofScanResult scan = ScanWithTof(world, path, options);
    if (scan.cloud.empty()) {
      throw InputError("--scene " + o->scene + ": the scan measured no point; nothing written");
    }
    WritePointCloud(o->output, scan.cloud, o->ascii);

    const TofNoiseOptions& n = options.noise;
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    if (n.range_noise) models.push_back("range");
    if (n.mixed_pixels) models.push_back("mixed");
    if (n.grazing_dropout) models.push_back("dropout");
    if (o->json) {
      const nlohmann::ordered_json out = {{"scene", terrain->name()},
                                          {"output", o->output},
                                          {"points", scan.cloud.size()},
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
    std::cout << "points " << scan.cloud.size() << ", mixed " << scan.mixed << "\n";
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
    std::cout << "wrote " << o->output << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("scan", "simulated TOF point cloud of a terrain scene", 30, SetupScan);

}  // namespace foothold::cli
