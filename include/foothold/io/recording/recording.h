#pragma once
/// @file
/// Robot recordings read without ROS (docs/ROS.md): ROS 1 bags (format 2.0; chunks uncompressed,
/// bz2 or lz4) and ROS 2 bags (MCAP files with chunks uncompressed, lz4 or zstd; the sqlite3
/// storage, a .db3 file or a rosbag2 folder with its metadata.yaml). A recording is read whole:
/// every record is checked (lengths, the index against the chunks, counts against the metadata),
/// every topic is listed with its message count, and the messages of the topics asked for are
/// kept, in the recording's order, as their serialised bytes (decode them with ros_messages.h).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace foothold {

/// What kind of recording a file is, told by its first bytes (not its name), or a rosbag2 folder.
enum class RecordingFormat { kRos1Bag, kMcap, kRosbag2Sqlite, kRosbag2Folder };

/// How the messages of a topic are serialised: ROS 1's own little-endian layout, or CDR (ROS 2).
enum class MessageEncoding { kRos1, kCdr };

/// One topic of a recording. A ROS 1 topic may carry messages of more than one type (a `/tf` of
/// tf2_msgs/TFMessage and tf/tfMessage); each type it carries is listed once, in order of first
/// appearance.
struct RecordingTopic {
  std::string name;
  std::vector<std::string> types;
  MessageEncoding encoding{MessageEncoding::kRos1};
  std::size_t messages{0};
};

/// One kept message.
struct RecordedMessage {
  std::size_t topic{0};         ///< Index into Recording::topics.
  std::size_t type{0};          ///< Index into that topic's `types`.
  std::size_t index{0};         ///< The message's index on its topic, from 0, in file order.
  std::int64_t log_time_ns{0};  ///< When the recorder received it [ns since the epoch].
  std::string data;             ///< The serialised message.
};

/// A recording as read.
struct Recording {
  std::string path;  ///< The file or folder, as given.
  RecordingFormat format{RecordingFormat::kRos1Bag};
  std::string format_name;                ///< "ROS 1 bag", "MCAP" or "rosbag2 sqlite3".
  std::vector<RecordingTopic> topics;     ///< In order of first appearance.
  std::vector<RecordedMessage> messages;  ///< Of the kept topics, in the recording's order.
  std::size_t chunks{0};                  ///< Chunks read (ROS 1, MCAP); 0 for sqlite3.

  /// The topic named `name`, or nullptr.
  const RecordingTopic* FindTopic(std::string_view name) const;
  /// "/a (sensor_msgs/PointCloud2, 5 messages), /b (...)": every topic, for messages.
  std::string TopicList() const;
};

/// Which messages to keep. Every topic is counted either way.
struct RecordingReadOptions {
  std::vector<std::string> keep_topics;  ///< Keep the messages of these topics...
  bool keep_all{false};                  ///< ...or of every topic.
  bool Keeps(std::string_view topic) const;
};

/// Largest total of kept message bytes [bytes]: 4 GiB, the largest file ReadWholeFile reads.
inline constexpr std::uint64_t kMaxKeptMessageBytes = std::uint64_t{4} << 30;

/// The format of the file or folder `path` from its first bytes ("#ROSBAG V2.0\n", MCAP's
/// "\x89MCAP0\r\n", "SQLite format 3\0"), or a folder holding metadata.yaml; nullopt when it is
/// none of them (or cannot be opened).
std::optional<RecordingFormat> DetectRecordingFormat(const std::string& path);

/// Reads the recording at `path` (a file, or a rosbag2 folder), told apart by
/// DetectRecordingFormat.
/// @throws InputError, one sentence naming `path` (and the byte offset, chunk or record where it
///   applies), for a file that cannot be read, is not a recording, is truncated, has a record or
///   chunk that lies about its length, a chunk that does not decompress to its declared size, an
///   index that disagrees with the chunks, a message of an undeclared connection or channel, or
///   more than kMaxKeptMessageBytes of kept messages.
Recording ReadRecording(const std::string& path, const RecordingReadOptions& options);

/// The readers of each format on bytes in memory (the fuzz targets' entry points); `name` stands
/// for the file in messages.
Recording ReadRos1BagFromBuffer(std::string_view bytes, const std::string& name,
                                const RecordingReadOptions& options);
Recording ReadMcapFromBuffer(std::string_view bytes, const std::string& name,
                             const RecordingReadOptions& options);
/// A .db3 file's bytes, opened by SQLite in memory (read-only).
Recording ReadRosbag2SqliteFromBuffer(std::string_view bytes, const std::string& name,
                                      const RecordingReadOptions& options);

/// What a rosbag2 folder's metadata.yaml says (key rosbag2_bagfile_information).
struct Rosbag2Metadata {
  std::string storage;             ///< storage_identifier: "sqlite3" or "mcap".
  std::vector<std::string> files;  ///< relative_file_paths, in order.
  std::uint64_t message_count{0};
  std::vector<std::pair<std::string, std::uint64_t>> topics;  ///< Name, message_count.
};

/// Parses metadata.yaml (`name` stands for it in messages).
/// @throws InputError naming it for YAML that does not parse, a missing key, a storage other
///   than sqlite3 or mcap, files compressed whole (compression_format not empty), or no file.
Rosbag2Metadata ParseRosbag2Metadata(std::string_view text, const std::string& name);

/// Throws InputError naming the metadata `name` when its total or a topic's message count
/// differs from what the files of `recording` hold.
void CheckRosbag2Metadata(const Rosbag2Metadata& metadata, const Recording& recording,
                          const std::string& name);

/// A rosbag2 folder: its metadata.yaml, each storage file it lists read and merged in order, the
/// metadata's counts checked (CheckRosbag2Metadata).
Recording ReadRosbag2Folder(const std::string& dir, const RecordingReadOptions& options);

}  // namespace foothold
