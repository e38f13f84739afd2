#pragma once
/// @file
/// The pose list of a folder of camera frames (`poses.json`, docs/LOCALISATION.md): one entry per
/// frame, the frame's cloud file (points in the camera frame C), the camera that took it, its
/// true pose when known (simulated frames), the initial guess the mapping starts from, and, once
/// mapped, the estimated pose and the frame's status. Poses are X_W_C, the camera in the world
/// (map) frame, as [x, y, z, roll_deg, pitch_deg, yaw_deg]: R = Rz(yaw) Ry(pitch) Rx(roll).

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace foothold {

/// [x, y, z] [m] and [roll, pitch, yaw] [deg].
using PoseArray = std::array<double, 6>;

/// X from [x, y, z, roll_deg, pitch_deg, yaw_deg] (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d PoseFromArray(const PoseArray& a);
/// The inverse of PoseFromArray: pitch in [-90, 90] deg, roll and yaw in (-180, 180].
PoseArray PoseToArray(const Eigen::Isometry3d& X);

/// One frame of a frame folder.
struct FramePose {
  std::string file;  ///< The frame's cloud, relative to the folder (no "..", not absolute).
  /// "camera": the camera that took it, e.g. "sr4000 176x144"; optional (empty), but every frame
  /// of a list names the same one.
  std::string camera;
  std::optional<PoseArray> truth;      ///< "true": the exact pose (simulated frames only).
  PoseArray initial{};                 ///< "initial": the guess the mapping starts from.
  std::optional<PoseArray> estimated;  ///< "estimated": written by the mapping.
  std::string status;                  ///< "status": written by the mapping; empty before.
};

/// Largest number of frames a pose list may hold: 100,000 (an hour at the camera's 20 ms period
/// is 180,000 frames; a folder of more is split by the user).
inline constexpr std::size_t kMaxFramePoses = 100000;

/// Parses a pose list; `what` names it in messages (e.g. the file's path). Throws InputError
/// naming `what`, the entry (its index) and the key for a malformed document: not a JSON array,
/// an entry that is not an object, a missing ("file", "initial") or mistyped key, a pose that is
/// not 6 finite numbers, a file name that is empty, absolute or leaves the folder, two entries
/// naming one file, frames of different cameras, an empty list, more than kMaxFramePoses entries,
/// an unknown key.
std::vector<FramePose> ParseFramePoses(std::string_view text, const std::string& what);

/// The paths of the frames of the folder `dir` listed in `poses` (`dir`/file, in order), each
/// checked on the file system: throws InputError naming the pose list, the entry and its file
/// when the file does not exist, is a loop of symbolic links, leads out of the folder through a
/// link, or is the same file as an earlier entry's (through a link).
std::vector<std::string> FrameFolderFiles(const std::string& dir,
                                          const std::vector<FramePose>& poses);

/// Reads and parses `path` (ReadWholeFile, then ParseFramePoses).
std::vector<FramePose> ReadFramePoses(const std::string& path);

/// The JSON text of a pose list (one frame per line, keys in the order above, optional keys only
/// when set), which ParseFramePoses reads back exactly (numbers in their shortest exact form).
std::string FramePosesToJson(const std::vector<FramePose>& poses);

/// Writes FramePosesToJson to `path` atomically (no partial file).
void WriteFramePoses(const std::string& path, const std::vector<FramePose>& poses);

}  // namespace foothold
