#pragma once
/// @file
/// The pose list of a folder of camera frames (`poses.json`, docs/LOCALISATION.md): one entry per
/// frame, the frame's cloud file (points in the camera frame C) or depth image (with the
/// camera's intrinsics and depth scale), the camera that took it, its time, its true pose when
/// known (simulated frames), the initial guess the mapping starts from and its covariance, and,
/// once mapped, the estimated pose, its covariance and the frame's status. Poses are X_W_C, the
/// camera in the world (map) frame, as [x, y, z, roll_deg, pitch_deg, yaw_deg]:
/// R = Rz(yaw) Ry(pitch) Rx(roll).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/io/depth_image.h"

namespace foothold {

/// [x, y, z] [m] and [roll, pitch, yaw] [deg].
using PoseArray = std::array<double, 6>;

/// X from [x, y, z, roll_deg, pitch_deg, yaw_deg] (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d PoseFromArray(const PoseArray& a);
/// The inverse of PoseFromArray: pitch in [-90, 90] deg, roll and yaw in (-180, 180].
PoseArray PoseToArray(const Eigen::Isometry3d& X);

/// The covariance of a camera pose: row-major 6 x 6 over (x, y, z, rotation about the world x,
/// y and z axes) [m^2, m rad, rad^2], the convention of ROS's geometry_msgs/PoseWithCovariance.
/// The perturbation is applied on the left, the rotation about the camera centre: delta =
/// [dt; dw] moves X = (R, t) to (Exp(dw) R, t + dt).
using PoseCovariance = Eigen::Matrix<double, 6, 6>;

/// Throws InputError "`what`: ..." unless `covariance` is a covariance: every element finite,
/// symmetric (|a_ij - a_ji| <= 1e-9 max |a|) and positive definite (its Cholesky factorisation
/// succeeds and its smallest eigenvalue is above 0).
void RequireCovariance(const PoseCovariance& covariance, const std::string& what);

/// One frame of a frame folder.
struct FramePose {
  /// The frame's file, relative to the folder (no "..", not absolute): a point cloud in C, or,
  /// with `depth`, a 16-bit depth image.
  std::string file;
  /// "camera": the camera that took it, e.g. "sr4000 176x144"; optional (empty), but every frame
  /// of a list names the same one.
  std::string camera;
  std::optional<PoseArray> truth;      ///< "true": the exact pose (simulated frames only).
  PoseArray initial{};                 ///< "initial": the guess the mapping starts from.
  std::optional<PoseArray> estimated;  ///< "estimated": written by the mapping.
  std::string status;                  ///< "status": written by the mapping; empty before.
  /// "intrinsics" [fx, fy, cx, cy] [px] and "depth_scale" [m per unit], both or neither: the file
  /// is a depth image (DepthImageToPoints). Every frame of a list has the same intrinsics, or
  /// none has any.
  std::optional<DepthCamera> depth{};
  /// "time" [s]: when the frame was taken; every frame of a list has one, strictly increasing
  /// along the list, or none has.
  std::optional<double> time{};
  /// "covariance": of the initial pose (PoseCovariance, RequireCovariance).
  std::optional<PoseCovariance> covariance{};
  /// "estimated_covariance": of the estimated pose, written by the mapping for a registered
  /// frame that has a covariance.
  std::optional<PoseCovariance> estimated_covariance{};
};

/// Largest number of frames a pose list may hold: 100,000 (an hour at the camera's 20 ms period
/// is 180,000 frames; a folder of more is split by the user).
inline constexpr std::size_t kMaxFramePoses = 100000;

/// Parses a pose list; `what` names it in messages (e.g. the file's path). Throws InputError
/// naming `what`, the entry (its index) and the key for a malformed document: not a JSON array,
/// an entry that is not an object, a missing ("file", "initial") or mistyped key, a pose that is
/// not 6 finite numbers, a file name that is empty, absolute or leaves the folder, two entries
/// naming one file, frames of different cameras (the "camera" key or the intrinsics differ),
/// "intrinsics" without "depth_scale" or the reverse, intrinsics or a depth scale that cannot be
/// used (DepthIntrinsicsProblem, DepthScaleProblem), a covariance that is not 36 numbers or fails
/// RequireCovariance, a time that is not finite, missing on some frames only or not increasing,
/// an empty list, more than kMaxFramePoses entries, an unknown key.
std::vector<FramePose> ParseFramePoses(std::string_view text, const std::string& what);

/// The paths of the frames of the folder `dir` listed in `poses` (`dir`/file, in order), each
/// checked on the file system: throws InputError naming the pose list, the entry and its file
/// when the file does not exist, is a loop of symbolic links, leads out of the folder through a
/// link, or is the same file as an earlier entry's (through a link). `what` names the pose list
/// in messages; empty: "pose list '`dir`/poses.json'".
std::vector<std::string> FrameFolderFiles(const std::string& dir,
                                          const std::vector<FramePose>& poses,
                                          const std::string& what = "");

/// Reads and parses `path` (ReadWholeFile, then ParseFramePoses).
std::vector<FramePose> ReadFramePoses(const std::string& path);

/// The JSON text of a pose list (one frame per line; keys file, camera, intrinsics, depth_scale,
/// time, true, initial, covariance, estimated, estimated_covariance, status, optional ones only
/// when set), which ParseFramePoses reads back exactly (numbers in their shortest exact form; a
/// covariance as its 36 elements row by row).
std::string FramePosesToJson(const std::vector<FramePose>& poses);

/// Writes FramePosesToJson to `path` atomically (no partial file).
void WriteFramePoses(const std::string& path, const std::vector<FramePose>& poses);

}  // namespace foothold
