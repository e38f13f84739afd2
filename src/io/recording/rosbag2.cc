// rosbag2's sqlite3 storage (docs/ROS.md): a .db3 file's topics and messages tables, read through
// SQLite from the file's bytes in memory; and a rosbag2 folder: its metadata.yaml, the storage
// files it lists (sqlite3 or MCAP) merged in order, and the metadata's counts checked against them.
#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <memory>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/io/recording/recording.h"
#include "recording_builder.h"

namespace foothold {
namespace {

using Db = std::unique_ptr<sqlite3, decltype(&sqlite3_close)>;
using Statement = std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>;

// An in-memory read-only database over a copy of `bytes` (SQLite owns and frees the copy).
Db OpenFromBytes(std::string_view bytes, const std::string& where) {
  sqlite3* raw = nullptr;
  if (sqlite3_open_v2(":memory:", &raw, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(raw);
    throw InternalError("sqlite3_open_v2(:memory:) failed");
  }
  Db db(raw, &sqlite3_close);
  auto* copy = static_cast<unsigned char*>(sqlite3_malloc64(bytes.size()));
  if (copy == nullptr && !bytes.empty()) throw InputError(where + " does not fit in memory");
  std::copy(bytes.begin(), bytes.end(), copy);
  const int rc =
      sqlite3_deserialize(db.get(), "main", copy, static_cast<sqlite3_int64>(bytes.size()),
                          static_cast<sqlite3_int64>(bytes.size()),
                          SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_READONLY);
  if (rc != SQLITE_OK)
    throw InputError(where + " is not an SQLite database (" + sqlite3_errstr(rc) + ")");
  return db;
}

Statement Prepare(sqlite3* db, const char* sql, const std::string& where) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK) {
    throw InputError(where + " is not a rosbag2 sqlite3 database (" + sqlite3_errmsg(db) + ")");
  }
  return Statement(raw, &sqlite3_finalize);
}

std::string Text(sqlite3_stmt* s, int column) {
  const unsigned char* t = sqlite3_column_text(s, column);
  return t == nullptr ? std::string()
                      : std::string(reinterpret_cast<const char*>(t),
                                    static_cast<std::size_t>(sqlite3_column_bytes(s, column)));
}

// Steps `s`; true for a row, false at the end; InputError for a corrupt database.
bool Step(sqlite3* db, sqlite3_stmt* s, const std::string& where) {
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw InputError(where + " cannot be read: " + sqlite3_errmsg(db));
}

MessageEncoding EncodingOf(const std::string& serialization) {
  return serialization == "ros1" ? MessageEncoding::kRos1 : MessageEncoding::kCdr;
}

// Appends `part`'s topics and messages to `into` (a later file of one rosbag2 folder).
void Merge(Recording& into, Recording part) {
  std::vector<std::size_t> topic_map;
  std::vector<std::vector<std::size_t>> type_map;
  std::vector<std::size_t> index_base;
  for (RecordingTopic& t : part.topics) {
    RecordingTopic* found = nullptr;
    for (RecordingTopic& u : into.topics) {
      if (u.name == t.name) found = &u;
    }
    if (found == nullptr) {
      into.topics.push_back({t.name, {}, t.encoding, 0});
      found = &into.topics.back();
    }
    std::vector<std::size_t> types;
    for (const std::string& type : t.types) {
      auto it = std::find(found->types.begin(), found->types.end(), type);
      if (it == found->types.end()) it = found->types.insert(found->types.end(), type);
      types.push_back(static_cast<std::size_t>(it - found->types.begin()));
    }
    topic_map.push_back(static_cast<std::size_t>(found - into.topics.data()));
    type_map.push_back(types);
    index_base.push_back(found->messages);
    found->messages += t.messages;
  }
  for (RecordedMessage& m : part.messages) {
    m.index += index_base[m.topic];
    m.type = type_map[m.topic][m.type];
    m.topic = topic_map[m.topic];
    into.messages.push_back(std::move(m));
  }
  into.chunks += part.chunks;
}

}  // namespace

Recording ReadRosbag2SqliteFromBuffer(std::string_view bytes, const std::string& name,
                                      const RecordingReadOptions& options) {
  const std::string where = "rosbag2 sqlite3 file '" + name + "'";
  const Db db = OpenFromBytes(bytes, where);
  internal::RecordingBuilder builder(name, RecordingFormat::kRosbag2Sqlite, "rosbag2 sqlite3",
                                     options);
  std::map<sqlite3_int64, std::size_t> ids;  // topics.id -> builder id
  const Statement topics = Prepare(
      db.get(), "SELECT id, name, type, serialization_format FROM topics ORDER BY id", where);
  while (Step(db.get(), topics.get(), where)) {
    ids[sqlite3_column_int64(topics.get(), 0)] = builder.Declare(
        Text(topics.get(), 1), Text(topics.get(), 2), EncodingOf(Text(topics.get(), 3)));
  }
  const Statement messages = Prepare(
      db.get(), "SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id", where);
  while (Step(db.get(), messages.get(), where)) {
    const sqlite3_int64 row = sqlite3_column_int64(messages.get(), 0);
    const sqlite3_int64 topic = sqlite3_column_int64(messages.get(), 1);
    const auto it = ids.find(topic);
    const std::string at = where + ", message row " + std::to_string(row);
    if (it == ids.end()) {
      throw InputError(at + ": names topic id " + std::to_string(topic) +
                       ", not in the topics table");
    }
    const auto* data = static_cast<const char*>(sqlite3_column_blob(messages.get(), 3));
    const auto size = static_cast<std::size_t>(sqlite3_column_bytes(messages.get(), 3));
    builder.Add(it->second, sqlite3_column_int64(messages.get(), 2),
                std::string_view(data == nullptr ? "" : data, size), at);
  }
  return builder.Finish();
}

Rosbag2Metadata ParseRosbag2Metadata(std::string_view text, const std::string& name) {
  const std::string where = "rosbag2 metadata '" + name + "'";
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    const YAML::Node info = root.IsMap() ? root["rosbag2_bagfile_information"] : YAML::Node();
    if (!info || !info.IsMap()) {
      throw InputError(where + " has no map 'rosbag2_bagfile_information'");
    }
    Rosbag2Metadata m;
    m.storage = info["storage_identifier"].as<std::string>();
    if (m.storage != "sqlite3" && m.storage != "mcap") {
      throw InputError(where + ": storage_identifier '" + m.storage +
                       "' is neither sqlite3 nor mcap");
    }
    const YAML::Node compression = info["compression_format"];
    if (compression && !compression.as<std::string>().empty()) {
      throw InputError(where + ": files compressed whole ('" + compression.as<std::string>() +
                       "') are not read; only compressed chunks of MCAP are");
    }
    for (const YAML::Node& f : info["relative_file_paths"]) m.files.push_back(f.as<std::string>());
    if (m.files.empty()) throw InputError(where + " lists no relative_file_paths");
    m.message_count = info["message_count"].as<std::uint64_t>();
    for (const YAML::Node& t : info["topics_with_message_count"]) {
      m.topics.emplace_back(t["topic_metadata"]["name"].as<std::string>(),
                            t["message_count"].as<std::uint64_t>());
    }
    return m;
  } catch (const YAML::Exception& e) {
    throw InputError(where + " is not a valid rosbag2 metadata file (" + e.msg + ")");
  }
}

void CheckRosbag2Metadata(const Rosbag2Metadata& m, const Recording& r, const std::string& name) {
  const std::string where = "rosbag2 metadata '" + name + "'";
  std::uint64_t total = 0;
  for (const RecordingTopic& t : r.topics) total += t.messages;
  if (total != m.message_count) {
    throw InputError(where + " declares " + std::to_string(m.message_count) +
                     " messages, its files hold " + std::to_string(total));
  }
  for (const auto& [topic, count] : m.topics) {
    const RecordingTopic* t = r.FindTopic(topic);
    const std::uint64_t held = t == nullptr ? 0 : t->messages;
    if (held != count) {
      throw InputError(where + " declares " + std::to_string(count) + " messages on topic '" +
                       topic + "', its files hold " + std::to_string(held));
    }
  }
}

Recording ReadRosbag2Folder(const std::string& dir, const RecordingReadOptions& options) {
  const std::string meta_path = (std::filesystem::path(dir) / "metadata.yaml").string();
  const Rosbag2Metadata m =
      ParseRosbag2Metadata(ReadWholeFile(meta_path, "rosbag2 metadata"), meta_path);
  Recording out;
  out.path = dir;
  out.format = m.storage == "mcap" ? RecordingFormat::kMcap : RecordingFormat::kRosbag2Sqlite;
  out.format_name = "rosbag2 folder (" + m.storage + ")";
  for (const std::string& file : m.files) {
    const std::string path = (std::filesystem::path(dir) / file).string();
    const std::string bytes = ReadWholeFile(path, "rosbag2 storage file");
    Merge(out, m.storage == "mcap" ? ReadMcapFromBuffer(bytes, path, options)
                                   : ReadRosbag2SqliteFromBuffer(bytes, path, options));
  }
  CheckRosbag2Metadata(m, out, meta_path);
  return out;
}

}  // namespace foothold
