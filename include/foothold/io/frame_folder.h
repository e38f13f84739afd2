#pragma once
/// @file
/// A folder of camera frames opened for reading (docs/LOCALISATION.md, "A folder of frames"): its
/// pose list and each frame's points in the camera frame C, whether the frame is a point cloud
/// file or a 16-bit depth image (FramePose::depth). The loader behind `foothold map
/// --frames-dir`.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "foothold/io/frame_poses.h"

namespace foothold {

/// One frame's points and what its file held.
struct FramePoints {
  /// The frame's points in the camera frame C [m]: the finite points of a cloud, or one point per
  /// pixel of a depth image with a measurement.
  std::vector<Eigen::Vector3d> points_C;
  /// Points in the cloud file (finite or not), or pixels of the depth image.
  std::size_t points_read{0};
  std::size_t dropped_nonfinite{0};  ///< Cloud files: NaN or infinite points left out.
  std::size_t no_measurement{0};     ///< Depth images: pixels of value 0 (no point).
  int width{0};                      ///< Depth images: columns [px]; 0 for a cloud.
  int height{0};                     ///< Depth images: rows [px]; 0 for a cloud.
};

/// A frame folder: its pose list, the checked paths of its frames, and a loader of each frame.
class FrameFolder {
 public:
  /// Reads `dir`/poses.json (ReadFramePoses) and checks the frames' files (FrameFolderFiles).
  explicit FrameFolder(const std::string& dir);
  /// The frames `poses` of the folder `dir` (e.g. built in memory from another dataset's pose
  /// files), checked as the pose list's would be (ParseFramePoses' checks of the whole list and
  /// FrameFolderFiles); `what` names the list in messages.
  FrameFolder(const std::string& dir, std::vector<FramePose> poses, const std::string& what);

  const std::string& dir() const { return dir_; }
  /// How messages name the list: "pose list '`dir`/poses.json'", or the `what` given.
  const std::string& what() const { return what_; }
  const std::vector<FramePose>& poses() const { return poses_; }
  /// `dir`/file of every frame, in the order of poses().
  const std::vector<std::string>& frame_paths() const { return paths_; }

  /// Frame `k`'s points: ReadPointCloud of a cloud file; DecodeGrayPng and DepthImageToPoints
  /// of a depth image, whose size must be frame 0's (frame 0's image is read for it when frame
  /// `k` is loaded first). Throws InputError naming the file for a file that cannot be read or
  /// holds no point; for a depth image, naming the pose list, the frame and its file when it is
  /// not a 16-bit grey PNG, has another size than frame 0's or no pixel with a measurement.
  FramePoints Load(std::size_t k);

 private:
  FramePoints LoadDepth(std::size_t k);
  std::string dir_;
  std::string what_;
  std::vector<FramePose> poses_;
  std::vector<std::string> paths_;
  std::optional<std::pair<int, int>> size_;  // frame 0's depth image: width, height [px]
};

}  // namespace foothold
