#pragma once
/// @file
/// The transform tree of a recording (docs/ROS.md, "TF"), as tf2 keeps it: each frame has one
/// parent; a static transform (from /tf_static) holds at every time; a dynamic one (from /tf) is
/// interpolated between the two samples around the time asked for (translation linearly, rotation
/// by slerp) and is unknown outside the first and last sample, as tf2 refuses to extrapolate.

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "foothold/io/recording/ros_messages.h"

namespace foothold {

/// What TfBuffer::Lookup found.
struct TfLookup {
  enum class Status {
    kOk,
    kUnknownFrame,  ///< A frame no transform names.
    kNotConnected,  ///< Both known, in two trees.
    kOutOfRange,  ///< Connected, but a dynamic transform on the way has no sample around the time.
  };
  Status status{Status::kOk};
  Eigen::Isometry3d target_from_source{Eigen::Isometry3d::Identity()};
  std::string problem;  ///< Why not, completing "cannot transform A to B: ..."; empty when kOk.
  bool ok() const { return status == Status::kOk; }
};

class TfBuffer {
 public:
  /// Adds `t` (frames normalised by DecodeTfMessage); a later sample at the same stamp replaces
  /// the earlier one, a static transform replaces the frame's earlier static transform.
  /// @throws InputError "<where>: ..." when `t` gives its child another parent than an earlier
  ///   transform did, or makes the child its own ancestor, or mixes static and dynamic
  ///   transforms for one child.
  void Add(const StampedTransform& t, bool is_static, const std::string& where);

  /// The pose of frame `source` in frame `target` at `stamp_ns` (both normalised first).
  TfLookup Lookup(const std::string& target, const std::string& source,
                  std::int64_t stamp_ns) const;

  bool HasFrame(const std::string& frame) const;
  /// Every frame, sorted.
  std::vector<std::string> Frames() const;
  std::size_t transforms() const { return transforms_; }

 private:
  struct Edge {
    std::string parent;
    bool is_static{false};
    std::vector<std::pair<std::int64_t, Eigen::Isometry3d>> samples;  // sorted by stamp
  };
  // The chain of frames from `frame` up to its root, `frame` first.
  std::vector<std::string> PathToRoot(const std::string& frame) const;
  // The pose of `child` in its parent at `stamp_ns`, or a problem.
  bool EdgeAt(const std::string& child, std::int64_t stamp_ns, Eigen::Isometry3d* out,
              std::string* problem) const;
  std::map<std::string, Edge> edges_;  // by child frame
  std::map<std::string, int> frames_;  // every frame named
  std::size_t transforms_{0};
};

/// A time [ns since the epoch] as seconds with 9 decimals, for messages.
std::string FormatStamp(std::int64_t stamp_ns);

}  // namespace foothold
