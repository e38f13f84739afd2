#include "foothold/io/recording/recording.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "recording_builder.h"

namespace foothold {

const RecordingTopic* Recording::FindTopic(std::string_view name) const {
  for (const RecordingTopic& t : topics) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

std::string Recording::TopicList() const {
  std::string out;
  for (const RecordingTopic& t : topics) {
    if (!out.empty()) out += ", ";
    out += t.name + " (";
    for (std::size_t k = 0; k < t.types.size(); ++k) out += (k ? " and " : "") + t.types[k];
    out += ", " + std::to_string(t.messages) + (t.messages == 1 ? " message)" : " messages)");
  }
  return out.empty() ? "no topic" : out;
}

bool RecordingReadOptions::Keeps(std::string_view topic) const {
  return keep_all || std::find(keep_topics.begin(), keep_topics.end(), topic) != keep_topics.end();
}

namespace internal {

RecordingBuilder::RecordingBuilder(const std::string& path, RecordingFormat format,
                                   std::string format_name, const RecordingReadOptions& options)
    : options_(options) {
  recording_.path = path;
  recording_.format = format;
  recording_.format_name = std::move(format_name);
}

std::size_t RecordingBuilder::Declare(const std::string& topic, const std::string& type,
                                      MessageEncoding encoding) {
  const auto key = std::make_pair(topic, type);
  if (const auto it = ids_.find(key); it != ids_.end()) return it->second;
  std::vector<RecordingTopic>& topics = recording_.topics;
  auto t = std::find_if(topics.begin(), topics.end(),
                        [&](const RecordingTopic& x) { return x.name == topic; });
  if (t == topics.end()) {
    topics.push_back({topic, {}, encoding, 0});
    kept_.push_back(options_.Keeps(topic));
    t = topics.end() - 1;
  }
  t->types.push_back(type);
  const std::size_t id = pairs_.size();
  pairs_.emplace_back(static_cast<std::size_t>(t - topics.begin()), t->types.size() - 1);
  counts_.push_back(0);
  ids_.emplace(key, id);
  return id;
}

void RecordingBuilder::Add(std::size_t id, std::int64_t log_time_ns, std::string_view data,
                           const std::string& where) {
  const auto [topic, type] = pairs_.at(id);
  RecordingTopic& t = recording_.topics[topic];
  ++counts_[id];
  const std::size_t index = t.messages++;
  if (!kept_[topic]) return;
  kept_bytes_ += data.size();
  if (kept_bytes_ > kMaxKeptMessageBytes) {
    throw InputError(where + ": the messages kept pass " + std::to_string(kMaxKeptMessageBytes) +
                     " bytes, the limit of a recording held in memory");
  }
  recording_.messages.push_back({topic, type, index, log_time_ns, std::string(data)});
}

}  // namespace internal
}  // namespace foothold

namespace foothold {
namespace {

constexpr std::string_view kRos1Magic = "#ROSBAG V";
constexpr std::string_view kMcapMagic = "\x89MCAP0\r\n";
constexpr std::string_view kSqliteMagic{"SQLite format 3\0", 16};

}  // namespace

std::optional<RecordingFormat> DetectRecordingFormat(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (std::filesystem::is_regular_file(std::filesystem::path(path) / "metadata.yaml", ec)) {
      return RecordingFormat::kRosbag2Folder;
    }
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::array<char, 16> head{};
  if (!in.read(head.data(), head.size()) && in.gcount() < 8) return std::nullopt;
  const std::string_view h(head.data(), static_cast<std::size_t>(in.gcount()));
  if (h.substr(0, kRos1Magic.size()) == kRos1Magic) return RecordingFormat::kRos1Bag;
  if (h.substr(0, kMcapMagic.size()) == kMcapMagic) return RecordingFormat::kMcap;
  if (h == kSqliteMagic) return RecordingFormat::kRosbag2Sqlite;
  return std::nullopt;
}

Recording ReadRecording(const std::string& path, const RecordingReadOptions& options) {
  const std::optional<RecordingFormat> format = DetectRecordingFormat(path);
  if (!format) {
    RequireReadableFile(path, "recording");
    throw InputError("recording '" + path +
                     "' is neither a ROS 1 bag nor a ROS 2 bag (MCAP, sqlite3 or a rosbag2 folder "
                     "with metadata.yaml): its first bytes say otherwise");
  }
  if (*format == RecordingFormat::kRosbag2Folder) return ReadRosbag2Folder(path, options);
  const std::string bytes = ReadWholeFile(path, "recording");
  switch (*format) {
    case RecordingFormat::kRos1Bag: return ReadRos1BagFromBuffer(bytes, path, options);
    case RecordingFormat::kMcap: return ReadMcapFromBuffer(bytes, path, options);
    default: break;
  }
  return ReadRosbag2SqliteFromBuffer(bytes, path, options);
}

}  // namespace foothold
