#include "foothold/simulation/tof_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/random.h"
#include "foothold/simulation/world.h"

namespace foothold {

namespace {

// Direction of the ray through image point (tan_x, tan_y) in the body frame B.
Eigen::Vector3d RayInBody(const TofCameraParams& camera, double tan_x, double tan_y) {
  return camera.X_B_C().rotation() * Eigen::Vector3d(tan_x, tan_y, 1.0).normalized();
}

// Where one image row meets flat ground: distance ahead of the body centre and the half-width
// of the ground strip it sees (the nearer of its two end columns to the body's centre line).
struct RowFootprint {
  double ahead_m;
  double half_width_m;
};

// The footprints of the image rows that meet the ground within the camera's range, from the
// bottom row (nearest) upwards.
std::vector<RowFootprint> GroundFootprints(const RobotModel& robot, const TofCameraParams& camera) {
  const double tx = std::tan(0.5 * DegToRad(camera.hfov_deg));
  const double ty = std::tan(0.5 * DegToRad(camera.vfov_deg));
  const double height = robot.body_height_m + camera.p_B_camera.z();
  std::vector<RowFootprint> rows;
  constexpr int kRows = 200;
  for (int k = 0; k <= kRows; ++k) {
    const double tan_y = ty * (1.0 - 2.0 * k / kRows);  // +ty is the bottom edge (y_C down)
    double half_width = std::numeric_limits<double>::infinity();
    double ahead = 0.0;
    bool hits = true;
    for (const double sx : {-1.0, 1.0}) {
      const Eigen::Vector3d d_B = RayInBody(camera, sx * tx, tan_y);
      const double t = d_B.z() < 0.0 ? height / -d_B.z() : -1.0;
      if (!(t > 0.0) || t > camera.max_range_m) {
        hits = false;
        break;
      }
      half_width = std::min(half_width, std::abs(camera.p_B_camera.y() + t * d_B.y()));
      ahead = std::max(ahead, camera.p_B_camera.x() + t * d_B.x());
    }
    if (!hits) break;
    rows.push_back({ahead, half_width});
  }
  return rows;
}

}  // namespace

int DefaultScanLanes(const Terrain& terrain, const RobotModel& robot,
                     const TofCameraParams& camera) {
  camera.Validate();
  const std::vector<RowFootprint> rows = GroundFootprints(robot, camera);
  double reach = 0.0;
  for (const RowFootprint& r : rows) reach = std::max(reach, r.half_width_m);
  if (!(reach > 0.0)) return 1;
  const Eigen::Vector4d extent = terrain.extent();
  return std::max(
      1, static_cast<int>(std::ceil((extent[3] - extent[2]) / (2.0 * 0.9 * reach) - 1e-9)));
}

namespace {

// The run of every lane of DefaultScanPath: it starts at x_start and is `length` long [m].
struct ScanRun {
  double x_start{0.0};
  double length{0.0};
};

ScanRun DefaultScanRun(const Terrain& terrain, const RobotModel& robot,
                       const TofCameraParams& camera, int lanes) {
  camera.Validate();
  const std::vector<RowFootprint> rows = GroundFootprints(robot, camera);
  if (rows.empty()) {
    std::ostringstream out;
    out << "TOF camera: the lower image edge (pitch_down_deg = " << camera.pitch_down_deg
        << ", vfov_deg = " << camera.vfov_deg << ", max_range_m = " << camera.max_range_m
        << ") does not see the ground";
    throw InputError(out.str());
  }
  const Eigen::Vector4d extent = terrain.extent();
  // Every ground point is seen at the distance ahead where the image's ground strip is 10 %
  // wider than a lane (or 95 % as wide as it gets): the run is shifted back by it.
  double reach = 0.0;
  for (const RowFootprint& r : rows) reach = std::max(reach, r.half_width_m);
  const double lane_half_width = 0.5 * (extent[3] - extent[2]) / lanes;
  const double wanted = std::min(1.1 * lane_half_width, 0.95 * reach);
  double cover_ahead = rows.back().ahead_m;
  for (const RowFootprint& r : rows) {
    if (r.half_width_m >= wanted) {
      cover_ahead = r.ahead_m;
      break;
    }
  }
  // The run starts when the extent's xmin is that far ahead and ends when its xmax is at the
  // image's nearest ground row, so every point is seen from the full width down to close up.
  ScanRun run;
  run.x_start = extent[0] - cover_ahead;
  run.length = extent[1] - rows.front().ahead_m - run.x_start;
  FOOTHOLD_CHECK(run.length > 0.0, "scan run length " << run.length);
  return run;
}

}  // namespace

int DefaultScanFrames(const Terrain& terrain, const RobotModel& robot,
                      const TofCameraParams& camera, int lanes) {
  if (lanes <= 0) lanes = DefaultScanLanes(terrain, robot, camera);
  const ScanRun run = DefaultScanRun(terrain, robot, camera, lanes);
  return std::max(1, static_cast<int>(std::lround(run.length / 0.1)));
}

void RequireScanWithinLimit(double frames, int pixel_count, std::string_view what) {
  if (frames * pixel_count <= static_cast<double>(kMaxScanRays)) return;
  std::ostringstream out;
  out << what << ": " << frames << " frames of " << pixel_count << " pixels are more than the "
      << "limit of " << kMaxScanRays << " rays per scan (" << kMaxScanRays / (176 * 144)
      << " frames of the 176 x 144 SR4000, " << kMaxScanRays * sizeof(Eigen::Vector3d) / 1000000
      << " MB of points)";
  throw UsageError(out.str());
}

std::vector<Eigen::Isometry3d> DefaultScanPath(const Terrain& terrain, const RobotModel& robot,
                                               const TofCameraParams& camera, int frames,
                                               int lanes) {
  if (lanes <= 0) lanes = DefaultScanLanes(terrain, robot, camera);
  const ScanRun run = DefaultScanRun(terrain, robot, camera, lanes);
  if (frames <= 0) frames = std::max(1, static_cast<int>(std::lround(run.length / 0.1)));
  RequireScanWithinLimit(static_cast<double>(frames) * lanes, camera.pixel_count(),
                         "TOF scan path (frames per lane x lanes)");
  const double z = terrain.floor_height() + robot.body_height_m;
  std::vector<Eigen::Isometry3d> path;
  path.reserve(static_cast<std::size_t>(frames) * static_cast<std::size_t>(lanes));
  for (int lane = 0; lane < lanes; ++lane) {
    const Eigen::Vector4d extent = terrain.extent();
    const double y = extent[2] + (lane + 0.5) * (extent[3] - extent[2]) / lanes;
    for (int k = 0; k < frames; ++k) {
      const double x = run.x_start + (k + 0.5) * run.length / frames;
      path.push_back(LevelBasePose(BodyPose2{{x, y}, 0.0}, z));
    }
  }
  return path;
}

namespace {

void ValidateScan(const std::vector<Eigen::Isometry3d>& path, const TofScanOptions& options) {
  if (path.empty()) throw InputError("TOF scan: the path has no poses");
  RequireScanWithinLimit(static_cast<double>(path.size()), options.camera.pixel_count(),
                         "TOF scan");
  if (!(std::isfinite(options.pose_sigma_m) && options.pose_sigma_m >= 0.0) ||
      !(std::isfinite(options.pose_sigma_deg) && options.pose_sigma_deg >= 0.0)) {
    std::ostringstream out;
    out << "TOF scan: pose errors (" << options.pose_sigma_m << " m, " << options.pose_sigma_deg
        << " deg) must be finite and >= 0";
    throw InputError(out.str());
  }
  options.noise.Validate();
}

// Frame k's camera pose with the registration error of TofScanOptions (its own random stream).
Eigen::Isometry3d PerturbedPose(const Eigen::Isometry3d& X_W_C, const TofScanOptions& options,
                                std::size_t k) {
  if (options.pose_sigma_m == 0.0 && options.pose_sigma_deg == 0.0) return X_W_C;
  DeterministicRandom rng(MixSeed(options.seed, 2 * k + 1));
  Eigen::Vector3d dt, dtheta;
  for (int i = 0; i < 3; ++i) dt[i] = options.pose_sigma_m * rng.Normal();
  for (int i = 0; i < 3; ++i) dtheta[i] = DegToRad(options.pose_sigma_deg) * rng.Normal();
  const double angle = dtheta.norm();
  const Eigen::Matrix3d dR = angle > 0.0
                                 ? Eigen::AngleAxisd(angle, dtheta / angle).toRotationMatrix()
                                 : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d out = X_W_C;
  out.linear() = dR * X_W_C.rotation();
  out.translation() = X_W_C.translation() + dt;
  return out;
}

}  // namespace

TofScanResult ScanFrames(World& world, const std::vector<Eigen::Isometry3d>& path,
                         const TofScanOptions& options, const TofFrameSink& sink) {
  ValidateScan(path, options);
  const TofCamera camera(options.camera);
  const Eigen::Isometry3d X_B_C = options.camera.X_B_C();
  world.SetJointPositions(world.stance_joints());
  TofScanResult result;
  TofFrame frame;
  ProgressCounter progress(options.progress, "scanning", path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    world.SetBasePose(path[k]);
    const Eigen::Isometry3d X_W_C = world.BasePose() * X_B_C;
    camera.Capture(world, X_W_C, options.noise, MixSeed(options.seed, 2 * k), &frame);
    sink(k, frame, X_W_C, PerturbedPose(X_W_C, options, k));
    result.dropped += frame.dropped;
    result.mixed += frame.mixed;
    result.rays += static_cast<std::size_t>(options.camera.pixel_count());
    ++result.frames;
    progress.Advance();
  }
  return result;
}

TofScanResult ScanWithTof(World& world, const std::vector<Eigen::Isometry3d>& path,
                          const TofScanOptions& options) {
  ValidateScan(path, options);  // before the allocation
  std::vector<Eigen::Vector3d> points;
  points.reserve(path.size() * static_cast<std::size_t>(options.camera.pixel_count()));
  TofScanResult result =
      ScanFrames(world, path, options,
                 [&](std::size_t, const TofFrame& frame, const Eigen::Isometry3d&,
                     const Eigen::Isometry3d& X_W_C_estimated) {
                   for (const Eigen::Vector3d& p_C : frame.points_C) {
                     points.push_back(X_W_C_estimated * p_C);
                   }
                 });
  result.cloud.points = std::move(points);
  return result;
}

}  // namespace foothold
