// The ROS 1 bag reader (format 2.0, docs/ROS.md): the bag header, chunks (none, bz2, lz4) with
// their connection and message records, the index data after each chunk, and the connection and
// chunk info records of the index section, every length and count checked against the others.
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "byte_cursor.h"
#include "decompress.h"
#include "foothold/base/error.h"
#include "foothold/io/recording/recording.h"
#include "recording_builder.h"

namespace foothold {
namespace {

using internal::ByteCursor;

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
enum Op : std::uint8_t {
  kMessage = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07
};

// The fields "name=value" of a record header.
class Fields {
 public:
  Fields(std::string_view header, const std::string& where) : where_(where) {
    ByteCursor c(header, where);
    while (!c.at_end()) {
      const std::string_view field = c.Bytes(c.U32("a header field's length"), "a header field");
      const std::size_t eq = field.find('=');
      if (eq == std::string_view::npos) c.Fail("has a header field without '='");
      if (!fields_.emplace(std::string(field.substr(0, eq)), field.substr(eq + 1)).second) {
        c.Fail("has the header field '" + std::string(field.substr(0, eq)) + "' twice");
      }
    }
  }
  bool Has(const std::string& name) const { return fields_.count(name) > 0; }
  std::string_view Get(const std::string& name) const {
    const auto it = fields_.find(name);
    if (it == fields_.end()) throw InputError(where_ + ": has no header field '" + name + "'");
    return it->second;
  }
  template <typename T>
  T Number(const std::string& name) const {
    const std::string_view v = Get(name);
    if (v.size() != sizeof(T)) {
      throw InputError(where_ + ": header field '" + name + "' has " + std::to_string(v.size()) +
                       " bytes, not " + std::to_string(sizeof(T)));
    }
    T out;
    std::memcpy(&out, v.data(), sizeof(T));  // little endian on every platform foothold builds on
    return out;
  }
  std::uint8_t Op() const { return Number<std::uint8_t>("op"); }
  std::int64_t Time(const std::string& name) const {
    const auto t = Number<std::uint64_t>(name);  // sec (low 4 bytes), nsec (high 4 bytes)
    return static_cast<std::int64_t>(t & 0xffffffffu) * 1000000000 +
           static_cast<std::int64_t>(t >> 32);
  }

 private:
  const std::string& where_;
  std::map<std::string, std::string_view> fields_;
};

struct Record {
  std::size_t offset;  // of its header length, in the buffer it was read from
  std::string where;
  std::string_view header, data;
};

// The next record of `c`; `where` names the buffer ("ROS 1 bag 'x'" or its chunk).
Record NextRecord(ByteCursor& c, const std::string& where) {
  Record r;
  r.offset = c.position();
  r.where = where + ", record at byte " + std::to_string(r.offset);
  const auto part = [&](const char* what) {
    if (c.remaining() < 4) {
      throw InputError(r.where + ": ends inside the length of its " + what + " (cut short)");
    }
    const std::uint32_t n = c.U32(what);
    if (n > c.remaining()) {
      throw InputError(r.where + ": declares " + std::to_string(n) + " bytes of " + what +
                       ", but only " + std::to_string(c.remaining()) +
                       " follow (cut short, or a length that lies)");
    }
    return c.Bytes(n, what);
  };
  r.header = part("header");
  r.data = part("data");
  return r;
}

// What one chunk held, for the index records that describe it.
struct ChunkCounts {
  std::map<std::uint32_t, std::uint32_t> per_connection;  // connection id -> messages
};

class Ros1BagReader {
 public:
  Ros1BagReader(std::string_view bytes, const std::string& name,
                const RecordingReadOptions& options)
      : bytes_(bytes),
        where_("ROS 1 bag '" + name + "'"),
        builder_(name, RecordingFormat::kRos1Bag, "ROS 1 bag", options) {}

  Recording Read() {
    if (bytes_.substr(0, kMagic.size()) != kMagic) {
      const bool other = bytes_.substr(0, 9) == "#ROSBAG V";
      throw InputError(where_ + (other ? " is of another bag format version (" +
                                             std::string(bytes_.substr(0, 12)) +
                                             "); only version 2.0 is read"
                                       : " does not start with '#ROSBAG V2.0'"));
    }
    ByteCursor c(bytes_, where_);
    c.Bytes(kMagic.size(), "the magic");
    ReadBagHeader(NextRecord(c, where_));
    ReadChunks(c);
    ReadIndexSection(c);
    CheckTotals();
    builder_.recording().chunks = chunks_.size();
    return builder_.Finish();
  }

 private:
  void ReadBagHeader(const Record& r) {
    const Fields f(r.header, r.where);
    if (f.Op() != kBagHeader) Fail(r, "is not the bag header record (op 3) a bag starts with");
    index_pos_ = f.Number<std::uint64_t>("index_pos");
    conn_count_ = f.Number<std::uint32_t>("conn_count");
    chunk_count_ = f.Number<std::uint32_t>("chunk_count");
    if (index_pos_ == 0) {
      Fail(r,
           "has no index (index_pos 0): the recording was not closed; 'rosbag reindex' "
           "writes one");
    }
    if (index_pos_ > bytes_.size()) {
      Fail(r, "puts the index at byte " + std::to_string(index_pos_) + ", beyond the end of the " +
                  std::to_string(bytes_.size()) + "-byte file: the file is truncated");
    }
  }

  // Chunks and their index data, up to index_pos.
  void ReadChunks(ByteCursor& c) {
    while (c.position() < index_pos_) {
      const Record r = NextRecord(c, where_);
      if (c.position() > index_pos_)
        Fail(r, "runs past the index at byte " + std::to_string(index_pos_));
      const Fields f(r.header, r.where);
      const std::uint8_t op = f.Op();
      if (op == kChunk) {
        ReadChunk(r, f);
      } else if (op == kIndexData) {
        ReadIndexData(r, f);
      } else {
        Fail(r, "has op " + std::to_string(op) + " before the index (chunks and index data only)");
      }
    }
  }

  void ReadChunk(const Record& r, const Fields& f) {
    const std::string_view method = f.Get("compression");
    const auto size = f.Number<std::uint32_t>("size");
    internal::Compression compression;
    if (method == "none") {
      compression = internal::Compression::kNone;
    } else if (method == "bz2") {
      compression = internal::Compression::kBz2;
    } else if (method == "lz4") {
      compression = internal::Compression::kLz4Frame;
    } else {
      Fail(r, "is a chunk compressed with '" + std::string(method) + "' (read: none, bz2, lz4)");
    }
    const std::string where = where_ + ", chunk at byte " + std::to_string(r.offset);
    const std::string data = internal::Decompress(r.data, compression, size, where);
    ChunkCounts& counts = chunks_[r.offset];
    last_chunk_ = r.offset;
    ByteCursor c(data, where);
    while (!c.at_end()) {
      const Record m = NextRecord(c, where);
      const Fields mf(m.header, m.where);
      const std::uint8_t op = mf.Op();
      if (op == kConnection) {
        ReadConnection(m, mf);
      } else if (op == kMessage) {
        ReadMessage(m, mf, counts);
      } else {
        Fail(m, "has op " + std::to_string(op) + " inside a chunk (connections and messages only)");
      }
    }
  }

  void ReadConnection(const Record& r, const Fields& f) {
    const auto conn = f.Number<std::uint32_t>("conn");
    const std::string topic(f.Get("topic"));
    const Fields data(r.data, r.where);
    const std::string type(data.Get("type"));
    const auto [it, added] = connections_.emplace(conn, std::make_pair(topic, type));
    if (!added && it->second != std::make_pair(topic, type)) {
      Fail(r, "declares connection " + std::to_string(conn) + " as " + topic + " (" + type +
                  "), but it was " + it->second.first + " (" + it->second.second + ")");
    }
    ids_[conn] = builder_.Declare(topic, type, MessageEncoding::kRos1);
  }

  void ReadMessage(const Record& r, const Fields& f, ChunkCounts& counts) {
    const auto conn = f.Number<std::uint32_t>("conn");
    const auto id = ids_.find(conn);
    if (id == ids_.end()) {
      Fail(r, "is a message of connection " + std::to_string(conn) + ", never declared before it");
    }
    ++counts.per_connection[conn];
    builder_.Add(id->second, f.Time("time"), r.data, r.where);
  }

  // The index data after a chunk: for one connection, the time and offset of each message.
  void ReadIndexData(const Record& r, const Fields& f) {
    if (chunks_.empty()) Fail(r, "is index data before any chunk");
    if (f.Number<std::uint32_t>("ver") != 1) Fail(r, "is index data of a version other than 1");
    const auto conn = f.Number<std::uint32_t>("conn");
    const auto count = f.Number<std::uint32_t>("count");
    if (r.data.size() != std::uint64_t{count} * 12) {
      Fail(r, "is index data of " + std::to_string(count) + " messages in " +
                  std::to_string(r.data.size()) + " bytes (12 a message)");
    }
    const auto& counts = chunks_[last_chunk_].per_connection;
    const auto it = counts.find(conn);
    const std::uint32_t found = it == counts.end() ? 0 : it->second;
    if (found != count) {
      Fail(r, "indexes " + std::to_string(count) + " messages of connection " +
                  std::to_string(conn) + " in the chunk at byte " + std::to_string(last_chunk_) +
                  ", which holds " + std::to_string(found));
    }
  }

  // Connection and chunk info records, from index_pos to the end.
  void ReadIndexSection(ByteCursor& c) {
    while (!c.at_end()) {
      const Record r = NextRecord(c, where_);
      const Fields f(r.header, r.where);
      const std::uint8_t op = f.Op();
      if (op == kConnection) {
        ReadConnection(r, f);
      } else if (op == kChunkInfo) {
        ReadChunkInfo(r, f);
      } else {
        Fail(r, "has op " + std::to_string(op) +
                    " in the index section (connections and chunk info only)");
      }
    }
  }

  void ReadChunkInfo(const Record& r, const Fields& f) {
    if (f.Number<std::uint32_t>("ver") != 1) Fail(r, "is chunk info of a version other than 1");
    const auto pos = f.Number<std::uint64_t>("chunk_pos");
    const auto count = f.Number<std::uint32_t>("count");
    const auto chunk = chunks_.find(pos);
    if (chunk == chunks_.end()) {
      Fail(r, "describes a chunk at byte " + std::to_string(pos) + ", where there is none");
    }
    if (r.data.size() != std::uint64_t{count} * 8) {
      Fail(r, "is chunk info of " + std::to_string(count) + " connections in " +
                  std::to_string(r.data.size()) + " bytes (8 a connection)");
    }
    std::map<std::uint32_t, std::uint32_t> listed;
    ByteCursor d(r.data, r.where);
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint32_t conn = d.U32("a connection id");
      listed[conn] += d.U32("a message count");
    }
    if (listed != chunk->second.per_connection) {
      Fail(r, "lists other message counts per connection than the chunk at byte " +
                  std::to_string(pos) + " holds");
    }
    ++chunk_infos_;
  }

  void CheckTotals() const {
    const auto Mismatch = [&](const std::string& declared, std::size_t n, std::size_t held,
                              const char* what) {
      throw InputError(where_ + ": " + declared + " " + std::to_string(n) + " " + what +
                       ", the file holds " + std::to_string(held));
    };
    if (chunk_count_ != chunks_.size()) {
      Mismatch("the bag header declares", chunk_count_, chunks_.size(), "chunks");
    }
    if (chunk_infos_ != chunks_.size()) {
      Mismatch("the index describes", chunk_infos_, chunks_.size(), "chunks");
    }
    if (conn_count_ != connections_.size()) {
      Mismatch("the bag header declares", conn_count_, connections_.size(), "connections");
    }
  }

  [[noreturn]] void Fail(const Record& r, const std::string& problem) const {
    throw InputError(r.where + ": " + problem);
  }

  std::string_view bytes_;
  std::string where_;
  internal::RecordingBuilder builder_;
  std::uint64_t index_pos_{0};
  std::uint32_t conn_count_{0}, chunk_count_{0};
  std::size_t chunk_infos_{0};
  std::map<std::uint32_t, std::pair<std::string, std::string>> connections_;  // id -> topic, type
  std::map<std::uint32_t, std::size_t> ids_;     // connection id -> builder id
  std::map<std::uint64_t, ChunkCounts> chunks_;  // by offset
  std::uint64_t last_chunk_{0};
};

}  // namespace

Recording ReadRos1BagFromBuffer(std::string_view bytes, const std::string& name,
                                const RecordingReadOptions& options) {
  return Ros1BagReader(bytes, name, options).Read();
}

}  // namespace foothold
