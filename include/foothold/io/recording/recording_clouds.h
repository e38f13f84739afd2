#pragma once
/// @file
/// The point clouds of one topic of a recording, each placed in one frame through the
/// recording's TF (docs/ROS.md): the input `foothold map RECORDING --topic T` builds its map from,
/// a sequence of frames with poses like a frame folder's (frame_folder.h).

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/io/recording/recording.h"
#include "foothold/io/recording/tf_buffer.h"

namespace foothold {

/// Which messages of the topic to read, by their index on the topic (from 0): all of them, one,
/// or an inclusive range.
struct MessageSelection {
  std::size_t first{0};
  std::optional<std::size_t> last;  ///< Inclusive; nullopt: to the last message.
  bool last_only{false};            ///< "last": the last message alone (`first` unused).
  std::string text{"all"};          ///< As given, for messages.
};

/// Parses --messages: "all", "first", "last", "N", "A:B" (A to B inclusive) or "A:" (A to the
/// last). @throws UsageError naming --messages and the text otherwise (or for B < A).
MessageSelection ParseMessageSelection(std::string_view text);

/// The topics whose messages are transforms, and which of them are static.
bool IsTfTopic(std::string_view topic);
bool IsStaticTfTopic(std::string_view topic);
/// Whether `type` is sensor_msgs/PointCloud2 (ROS 1's name or ROS 2's sensor_msgs/msg/...).
bool IsPointCloud2Type(std::string_view type);
/// Whether `type` is tf2_msgs/TFMessage or tf/tfMessage (ROS 1) or tf2_msgs/msg/TFMessage.
bool IsTfMessageType(std::string_view type);

struct RecordingCloudOptions {
  std::string topic;
  std::string frame;  ///< The frame to place the clouds in; empty: the first cloud's frame.
  MessageSelection messages;
};

/// One cloud message placed in the target frame.
struct RecordingFrame {
  std::size_t index{0};                   ///< On its topic.
  std::int64_t stamp_ns{0};               ///< Its header's stamp, the time of its TF lookup.
  std::string frame_id;                   ///< Its header's frame, normalised.
  std::vector<Eigen::Vector3d> points_C;  ///< Finite points, in the cloud's frame.
  std::size_t points_total{0}, nonfinite{0};
  Eigen::Isometry3d target_from_cloud{Eigen::Isometry3d::Identity()};
};

/// What ReadRecordingClouds found.
struct RecordingClouds {
  std::string frame;                   ///< The target frame, normalised.
  std::size_t topic_messages{0};       ///< Messages on the topic.
  std::size_t selected{0};             ///< Of them, selected by MessageSelection.
  std::vector<RecordingFrame> frames;  ///< The selected messages placed (with a transform).
  /// Selected messages without a transform at their stamp (TfLookup kOutOfRange): counted, the
  /// first one's index and why.
  std::size_t skipped_no_transform{0};
  std::size_t first_skipped{0};
  std::string first_skip_problem;
  std::size_t tf_transforms{0};      ///< Transforms read from /tf and /tf_static.
  std::size_t points_total() const;  ///< Of the placed frames, finite or not.
  std::size_t nonfinite() const;     ///< Of the placed frames.
  /// Every placed frame's finite points in the target frame.
  std::vector<Eigen::Vector3d> PointsInFrame() const;
};

/// The clouds of `options.topic` in `recording`, read with the topic and the TF topics kept.
/// @throws InputError, one sentence naming the recording (and the topic and message index where
///   they apply), when the topic is missing (listing the topics the recording has) or not a
///   PointCloud2, a selected message or a TF message does not decode (ros_messages.h), TF never
///   reaches the target frame from a cloud's frame (naming both), no selected message could be
///   placed, or the placed clouds hold no finite point; UsageError naming --messages when the
///   selection lies beyond the topic's messages.
RecordingClouds CloudsFromRecording(const Recording& recording,
                                    const RecordingCloudOptions& options);

/// ReadRecording of `path` keeping `options.topic` and the TF topics, then CloudsFromRecording.
RecordingClouds ReadRecordingClouds(const std::string& path, const RecordingCloudOptions& options);

}  // namespace foothold
