#pragma once
/// @file
/// Several TOF frames from a sequence of trunk poses fused into one point cloud in the world
/// frame, as the paper builds its map from registered TOF frames (Section 3, refs. [4-6]), with
/// an optional per-frame pose error that models the registration error.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "foothold/base/progress.h"
#include "foothold/io/point_cloud.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/terrain/terrain.h"

namespace foothold {

class World;

/// Most rays one scan may cast (frames x pixels per frame): 1,000 frames of the 176 x 144 SR4000,
/// 11 times the 90 frames (2 lanes of 45) of the default scan of a 3 m x 3 m scene. The fused
/// cloud reserves one point (24 bytes) per ray before the scan: 0.6 GB at the limit.
inline constexpr long long kMaxScanRays = 1000LL * 176 * 144;

/// Throws UsageError naming `what` when `frames` frames of `pixel_count` pixels each exceed
/// kMaxScanRays; the check DefaultScanPath and ScanWithTof make before they allocate.
void RequireScanWithinLimit(double frames, int pixel_count, std::string_view what);

/// Options of a multi-frame scan.
struct TofScanOptions {
  TofCameraParams camera;
  TofNoiseOptions noise;
  /// Seed of every random draw of the scan (frame k uses its own stream derived from it).
  std::uint64_t seed{1};
  /// Registration error: each frame's points are mapped to W with the camera pose perturbed by a
  /// translation with N(0, sigma^2) per axis [m] and a rotation by a vector with N(0, sigma^2)
  /// per axis [deg]. 0 disables it.
  double pose_sigma_m{0.0};
  double pose_sigma_deg{0.0};
  /// Progress of ScanWithTof: stage "scanning", one item per frame. Empty: no reports.
  ProgressCallback progress;
};

/// The fused cloud and what was dropped.
struct TofScanResult {
  PointCloud cloud;       ///< Points in the world frame W [m].
  int frames{0};          ///< Frames captured.
  std::size_t rays{0};    ///< Rays cast (frames x pixels).
  TofDropCounts dropped;  ///< Pixels without a measurement, summed over frames.
  std::size_t mixed{0};   ///< Mixed pixels among the points.
};

/// The default scan path over `terrain`: the level trunk at height floor + robot.body_height_m,
/// heading +x, walking `lanes` parallel lanes evenly spaced across the extent's y range (lane k
/// along y = ymin + (k + 1/2) (ymax - ymin) / lanes), one after the other. On each lane,
/// `frames` poses are evenly spaced (pose k at x_start + (k + 1/2) L / frames) over a run as long
/// as the extent's x size L. The run is shifted back so that every ground point of the extent is
/// seen where the image (for `camera` on flat ground) is wider than a lane: x_start is the
/// extent's xmin minus the distance ahead of the body centre at which the image's ground strip
/// is 10 % wider than the lane (or 95 % as wide as it gets, if narrower). `frames` <= 0
/// means one frame every 0.1 m (DefaultScanFrames); `lanes` <= 0 means DefaultScanLanes. Throws
/// InputError when no image row sees the ground within the camera's range, and UsageError when
/// frames x lanes x camera.pixel_count() exceeds kMaxScanRays (checked before allocating).
std::vector<Eigen::Isometry3d> DefaultScanPath(const Terrain& terrain, const RobotModel& robot,
                                               const TofCameraParams& camera, int frames = 0,
                                               int lanes = 1);

/// The number of lanes DefaultScanPath uses for `lanes` <= 0: as many as it takes to cover the
/// extent's y range with the image's widest ground strip (10 % overlap); 2 for the 3 m wide
/// default scenes with the default camera.
int DefaultScanLanes(const Terrain& terrain, const RobotModel& robot,
                     const TofCameraParams& camera);

/// The frames per lane DefaultScanPath uses for `frames` <= 0 with `lanes` lanes (<= 0:
/// DefaultScanLanes): one every 0.1 m of the run, at least 1. Throws as DefaultScanPath.
int DefaultScanFrames(const Terrain& terrain, const RobotModel& robot,
                      const TofCameraParams& camera, int lanes);

/// Receives frame k of ScanFrames: the frame (points in the camera frame), the camera's true pose
/// X_W_C and the pose with the registration error of TofScanOptions (equal when it is off).
using TofFrameSink =
    std::function<void(std::size_t k, const TofFrame& frame, const Eigen::Isometry3d& X_W_C,
                       const Eigen::Isometry3d& X_W_C_perturbed)>;

/// Captures one frame per trunk pose X_W_B in `path` (legs in the default stance) and hands each
/// to `sink`, frame by frame; the result's cloud stays empty. Throws as ScanWithTof.
TofScanResult ScanFrames(World& world, const std::vector<Eigen::Isometry3d>& path,
                         const TofScanOptions& options, const TofFrameSink& sink);

/// Captures one frame per trunk pose X_W_B in `path` (the trunk is moved there, legs in the
/// default stance) and fuses the points in W. Throws InputError for bad options or an empty
/// path, UsageError when path.size() x options.camera.pixel_count() exceeds kMaxScanRays. The same
/// world, path and options give a bit-identical cloud.
TofScanResult ScanWithTof(World& world, const std::vector<Eigen::Isometry3d>& path,
                          const TofScanOptions& options);

}  // namespace foothold
