#pragma once
/// @file
/// Small writers of recordings for the tests (never used by the library): ROS 1 and CDR message
/// serialisation of PointCloud2 and TFMessage, ROS 1 bags (chunks none, bz2, lz4) and MCAP files
/// (chunks none, lz4, zstd). They write what the formats' specifications say, so that the readers
/// can be tested on files with known content and on files that lie.

#include <bzlib.h>
#include <lz4frame.h>
#include <sqlite3.h>
#include <zlib.h>
#include <zstd.h>

#include <Eigen/Geometry>
#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace foothold::testing {

/// Serialises primitives in ROS 1's layout (little endian, packed) or CDR (a 4-byte encapsulation
/// header, then each primitive aligned to its size, either endianness).
class MessageWriter {
 public:
  enum class Kind { kRos1, kCdrLittle, kCdrBig };
  explicit MessageWriter(Kind kind) : kind_(kind) {
    if (kind == Kind::kCdrLittle) out_ = std::string("\0\x01\0\0", 4);
    if (kind == Kind::kCdrBig) out_ = std::string("\0\0\0\0", 4);
  }
  bool cdr() const { return kind_ != Kind::kRos1; }
  template <typename T>
  void Put(T v) {
    if (cdr()) {
      while ((out_.size() - 4) % sizeof(T) != 0) out_.push_back('\0');
    }
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (kind_ == Kind::kCdrBig) std::reverse(b, b + sizeof(T));
    out_.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
  void U8(std::uint8_t v) { Put(v); }
  void U32(std::uint32_t v) { Put(v); }
  void F64(double v) { Put(v); }
  void String(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size() + (cdr() ? 1 : 0)));
    out_ += s;
    if (cdr()) out_.push_back('\0');
  }
  void Bytes(const std::string& b) {
    U32(static_cast<std::uint32_t>(b.size()));
    out_ += b;
  }
  void Header(std::int64_t stamp_ns, const std::string& frame) {
    if (!cdr()) U32(7);  // seq
    U32(static_cast<std::uint32_t>(stamp_ns / 1000000000));
    U32(static_cast<std::uint32_t>(stamp_ns % 1000000000));
    String(frame);
  }
  const std::string& bytes() const { return out_; }

 private:
  Kind kind_;
  std::string out_;
};

/// A PointCloud2's layout: datatype 7 (float32) or 8 (float64) for x, y, z; their offsets; the
/// point_step (0: just past the last field); extra row bytes; byte order.
struct CloudLayout {
  std::uint8_t datatype{7};
  std::uint32_t offsets[3]{0, 4, 8};
  std::uint32_t point_step{16};
  std::uint32_t row_padding{0};
  bool big_endian{false};
  std::uint32_t height{1};
  bool with_z{true};
  std::int64_t data_bytes_delta{0};  // cut (negative) or pad the data array
};

inline std::string CloudMessageBytes(MessageWriter::Kind kind,
                                     const std::vector<Eigen::Vector3d>& points,
                                     const std::string& frame, std::int64_t stamp_ns,
                                     const CloudLayout& l = {}) {
  MessageWriter w(kind);
  w.Header(stamp_ns, frame);
  const auto width = static_cast<std::uint32_t>(points.size() / l.height);
  w.U32(l.height);
  w.U32(width);
  const char* names[4] = {"x", "y", "z", "intensity"};
  w.U32(l.with_z ? 4 : 3);
  for (int f = 0; f < 4; ++f) {
    if (f == 2 && !l.with_z) continue;
    w.String(names[f]);
    w.U32(f < 3 ? l.offsets[f] : l.point_step - 1);
    w.U8(f < 3 ? l.datatype : 2);  // intensity: uint8
    w.U32(1);
  }
  w.U8(l.big_endian ? 1 : 0);
  w.U32(l.point_step);
  const std::uint32_t row_step = width * l.point_step + l.row_padding;
  w.U32(row_step);
  // Room for fields that lie beyond point_step (cut back to height * row_step below).
  std::string data(std::size_t{row_step} * l.height + 16, '\0');
  for (std::size_t i = 0; i < points.size(); ++i) {
    char* p = data.data() + (i / width) * row_step + (i % width) * l.point_step;
    for (int a = 0; a < 3; ++a) {
      unsigned char b[8];
      const int n = l.datatype == 7 ? 4 : 8;
      if (n == 4) {
        const float f = static_cast<float>(points[i][a]);
        std::memcpy(b, &f, 4);
      } else {
        std::memcpy(b, &points[i][a], 8);
      }
      if (l.big_endian) std::reverse(b, b + n);
      std::memcpy(p + l.offsets[a], b, static_cast<std::size_t>(n));
    }
  }
  data.resize(static_cast<std::size_t>(std::int64_t{row_step} * l.height + l.data_bytes_delta));
  w.Bytes(data);
  w.U8(1);  // is_dense
  return w.bytes();
}

struct TfEdge {
  std::string parent, child;
  std::int64_t stamp_ns;
  Eigen::Isometry3d parent_from_child;
};

inline std::string TfMessageBytes(MessageWriter::Kind kind, const std::vector<TfEdge>& edges) {
  MessageWriter w(kind);
  w.U32(static_cast<std::uint32_t>(edges.size()));
  for (const TfEdge& e : edges) {
    w.Header(e.stamp_ns, e.parent);
    w.String(e.child);
    const Eigen::Vector3d t = e.parent_from_child.translation();
    const Eigen::Quaterniond q(e.parent_from_child.linear());
    for (int a = 0; a < 3; ++a) w.F64(t[a]);
    for (const double v : {q.x(), q.y(), q.z(), q.w()}) w.F64(v);
  }
  return w.bytes();
}

// --- ROS 1 bags ---------------------------------------------------------------------------

struct BagConnection {
  std::uint32_t id;
  std::string topic, type;
};
struct BagMessage {
  std::uint32_t conn;
  std::int64_t time_ns;
  std::string data;
};

inline void AppendU32(std::string& s, std::uint32_t v) {
  s.append(reinterpret_cast<char*>(&v), 4);
}
inline void AppendU64(std::string& s, std::uint64_t v) {
  s.append(reinterpret_cast<char*>(&v), 8);
}
inline std::string BagField(const std::string& name, const std::string& value) {
  std::string f;
  AppendU32(f, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
  return f + name + "=" + value;
}
template <typename T>
std::string Raw(T v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof(T));
}
inline std::string BagTime(std::int64_t ns) {
  return Raw(static_cast<std::uint32_t>(ns / 1000000000)) +
         Raw(static_cast<std::uint32_t>(ns % 1000000000));
}
inline std::string BagRecord(const std::string& header, const std::string& data) {
  std::string r;
  AppendU32(r, static_cast<std::uint32_t>(header.size()));
  r += header;
  AppendU32(r, static_cast<std::uint32_t>(data.size()));
  return r + data;
}
inline std::string ConnectionRecord(const BagConnection& c) {
  return BagRecord(
      BagField("op", "\x07") + BagField("conn", Raw(c.id)) + BagField("topic", c.topic),
      BagField("topic", c.topic) + BagField("type", c.type) +
          BagField("md5sum", std::string(32, '0')) + BagField("message_definition", ""));
}

inline std::string Compress(const std::string& in, const std::string& method) {
  if (method == "none") return in;
  if (method == "bz2") {
    std::string out(in.size() * 2 + 1024, '\0');
    unsigned int n = static_cast<unsigned int>(out.size());
    if (BZ2_bzBuffToBuffCompress(out.data(), &n, const_cast<char*>(in.data()),
                                 static_cast<unsigned int>(in.size()), 9, 0, 0) != BZ_OK) {
      throw std::runtime_error("bz2");
    }
    out.resize(n);
    return out;
  }
  if (method == "lz4") {
    std::string out(LZ4F_compressFrameBound(in.size(), nullptr), '\0');
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
    if (LZ4F_isError(n)) throw std::runtime_error("lz4");
    out.resize(n);
    return out;
  }
  if (method == "zstd") {
    std::string out(ZSTD_compressBound(in.size()), '\0');
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error("zstd");
    out.resize(n);
    return out;
  }
  throw std::runtime_error("compression " + method);
}

/// A ROS 1 bag (format 2.0): `chunks` of messages, each chunk compressed with `compression`,
/// each connection declared in the first chunk that uses it, index data after each chunk, and the
/// index section (connections, chunk info) at the end.
inline std::string WriteRos1Bag(const std::vector<BagConnection>& connections,
                                const std::vector<std::vector<BagMessage>>& chunks,
                                const std::string& compression = "none") {
  std::string body;
  std::set<std::uint32_t> declared;
  std::vector<std::pair<std::uint64_t, std::map<std::uint32_t, std::uint32_t>>> infos;
  const std::size_t header_size = 13 + 4096 + 8;  // magic, bag header record (padded)
  for (const auto& chunk : chunks) {
    std::string inner;
    std::map<std::uint32_t, std::vector<std::pair<std::int64_t, std::uint32_t>>> index;
    for (const BagMessage& m : chunk) {
      if (declared.insert(m.conn).second) {
        for (const BagConnection& c : connections) {
          if (c.id == m.conn) inner += ConnectionRecord(c);
        }
      }
      index[m.conn].push_back({m.time_ns, static_cast<std::uint32_t>(inner.size())});
      inner += BagRecord(BagField("op", "\x02") + BagField("conn", Raw(m.conn)) +
                             BagField("time", BagTime(m.time_ns)),
                         m.data);
    }
    const std::uint64_t pos = header_size + body.size();
    body += BagRecord(BagField("op", "\x05") + BagField("compression", compression) +
                          BagField("size", Raw(static_cast<std::uint32_t>(inner.size()))),
                      Compress(inner, compression));
    std::map<std::uint32_t, std::uint32_t> counts;
    for (const auto& [conn, entries] : index) {
      std::string data;
      for (const auto& [t, off] : entries) data += BagTime(t) + Raw(off);
      body += BagRecord(BagField("op", "\x04") + BagField("ver", Raw(std::uint32_t{1})) +
                            BagField("conn", Raw(conn)) +
                            BagField("count", Raw(static_cast<std::uint32_t>(entries.size()))),
                        data);
      counts[conn] = static_cast<std::uint32_t>(entries.size());
    }
    infos.push_back({pos, counts});
  }
  const std::uint64_t index_pos = header_size + body.size();
  for (const BagConnection& c : connections) body += ConnectionRecord(c);
  for (const auto& [pos, counts] : infos) {
    std::string data;
    for (const auto& [conn, n] : counts) data += Raw(conn) + Raw(n);
    body += BagRecord(BagField("op", "\x06") + BagField("ver", Raw(std::uint32_t{1})) +
                          BagField("chunk_pos", Raw(pos)) + BagField("start_time", BagTime(0)) +
                          BagField("end_time", BagTime(0)) +
                          BagField("count", Raw(static_cast<std::uint32_t>(counts.size()))),
                      data);
  }
  const std::string head =
      BagField("op", "\x03") + BagField("index_pos", Raw(index_pos)) +
      BagField("conn_count", Raw(static_cast<std::uint32_t>(connections.size()))) +
      BagField("chunk_count", Raw(static_cast<std::uint32_t>(chunks.size())));
  std::string bag = "#ROSBAG V2.0\n" + BagRecord(head, std::string(4096 - head.size(), ' '));
  if (bag.size() != header_size) throw std::runtime_error("bag header size");
  return bag + body;
}

// --- MCAP ------------------------------------------------------------------------------------

struct McapChannel {
  std::uint16_t id;
  std::string topic, type;
  std::string encoding{"cdr"};
};
struct McapMessage {
  std::uint16_t channel;
  std::int64_t time_ns;
  std::string data;
};

inline std::string McapString(const std::string& s) {
  return Raw(static_cast<std::uint32_t>(s.size())) + s;
}
inline std::string McapRecord(std::uint8_t op, const std::string& content) {
  return std::string(1, static_cast<char>(op)) + Raw(static_cast<std::uint64_t>(content.size())) +
         content;
}
inline std::string McapSchema(const McapChannel& c) {
  return McapRecord(0x03, Raw(c.id) + McapString(c.type) + McapString("ros2msg") + McapString(""));
}
inline std::string McapChannelRecord(const McapChannel& c) {
  return McapRecord(0x04, Raw(c.id) + Raw(c.id) + McapString(c.topic) + McapString(c.encoding) +
                              Raw(std::uint32_t{0}));
}

/// An MCAP file: each of `chunks` one Chunk record compressed with `compression` ("", "lz4",
/// "zstd"; its CRC written), each channel (and its schema, of the same id) declared in the first
/// chunk that uses it; a summary of schemas, channels and, when `statistics`, a Statistics record.
inline std::string WriteMcap(const std::vector<McapChannel>& channels,
                             const std::vector<std::vector<McapMessage>>& chunks,
                             const std::string& compression = "", bool statistics = true) {
  std::string out = std::string("\x89MCAP0\r\n", 8) +
                    McapRecord(0x01, McapString("ros2") + McapString("foothold tests"));
  std::set<std::uint16_t> declared;
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t total = 0;
  for (const auto& chunk : chunks) {
    std::string inner;
    for (const McapMessage& m : chunk) {
      if (declared.insert(m.channel).second) {
        for (const McapChannel& c : channels) {
          if (c.id == m.channel) inner += McapSchema(c) + McapChannelRecord(c);
        }
      }
      inner += McapRecord(0x05, Raw(m.channel) + Raw(std::uint32_t{0}) +
                                    Raw(static_cast<std::uint64_t>(m.time_ns)) +
                                    Raw(static_cast<std::uint64_t>(m.time_ns)) + m.data);
      ++counts[m.channel];
      ++total;
    }
    const std::string packed = Compress(inner, compression.empty() ? "none" : compression);
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(inner.data()), static_cast<uInt>(inner.size())));
    out += McapRecord(0x06, Raw(std::uint64_t{0}) + Raw(std::uint64_t{0}) +
                                Raw(static_cast<std::uint64_t>(inner.size())) + Raw(crc) +
                                McapString(compression) +
                                Raw(static_cast<std::uint64_t>(packed.size())) + packed);
  }
  out += McapRecord(0x0F, Raw(std::uint32_t{0}));
  for (const McapChannel& c : channels) out += McapSchema(c) + McapChannelRecord(c);
  if (statistics) {
    std::string per;
    for (const auto& [id, n] : counts) per += Raw(id) + Raw(n);
    out += McapRecord(0x0B, Raw(total) + Raw(static_cast<std::uint16_t>(channels.size())) +
                                Raw(static_cast<std::uint32_t>(channels.size())) +
                                Raw(std::uint32_t{0}) + Raw(std::uint32_t{0}) +
                                Raw(static_cast<std::uint32_t>(chunks.size())) +
                                Raw(std::uint64_t{0}) + Raw(std::uint64_t{0}) +
                                Raw(static_cast<std::uint32_t>(per.size())) + per);
  }
  out += McapRecord(0x02, Raw(std::uint64_t{0}) + Raw(std::uint64_t{0}) + Raw(std::uint32_t{0}));
  return out + std::string("\x89MCAP0\r\n", 8);
}

// --- rosbag2 sqlite3 ---------------------------------------------------------------------------

/// A rosbag2 .db3 file at `path` with rosbag2's tables: topics (id, name, type,
/// serialization_format, offered_qos_profiles) and messages (id, topic_id, timestamp, data).
inline void WriteRosbag2Db3(const std::string& path, const std::vector<McapChannel>& topics,
                            const std::vector<McapMessage>& messages) {
  std::remove(path.c_str());
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) throw std::runtime_error("sqlite open");
  const auto exec = [&](const std::string& sql) {
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
      throw std::runtime_error(sqlite3_errmsg(db));
    }
  };
  exec(
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
      "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)");
  exec(
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp "
      "INTEGER NOT NULL, data BLOB NOT NULL)");
  for (const McapChannel& t : topics) {
    exec("INSERT INTO topics VALUES(" + std::to_string(t.id) + ", '" + t.topic + "', '" + t.type +
         "', '" + t.encoding + "', '')");
  }
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1,
                     &insert, nullptr);
  for (const McapMessage& m : messages) {
    sqlite3_bind_int64(insert, 1, m.channel);
    sqlite3_bind_int64(insert, 2, m.time_ns);
    sqlite3_bind_blob(insert, 3, m.data.data(), static_cast<int>(m.data.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(insert) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db));
    sqlite3_reset(insert);
  }
  sqlite3_finalize(insert);
  sqlite3_close(db);
}

/// A rosbag2 metadata.yaml for `files` of `storage`, with the message counts given.
inline std::string Rosbag2MetadataYaml(const std::string& storage,
                                       const std::vector<std::string>& files,
                                       const std::vector<McapChannel>& topics,
                                       const std::map<std::string, int>& counts) {
  int total = 0;
  for (const auto& [t, n] : counts) total += n;
  std::string y = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: " + storage +
                  "\n  duration:\n    nanoseconds: 0\n  starting_time:\n    "
                  "nanoseconds_since_epoch: 0\n  message_count: " +
                  std::to_string(total) + "\n  topics_with_message_count:\n";
  for (const McapChannel& t : topics) {
    y += "    - topic_metadata:\n        name: " + t.topic + "\n        type: " + t.type +
         "\n        serialization_format: cdr\n        offered_qos_profiles: ''\n      "
         "message_count: " +
         std::to_string(counts.count(t.topic) ? counts.at(t.topic) : 0) + "\n";
  }
  y += "  compression_format: ''\n  compression_mode: ''\n  relative_file_paths:\n";
  for (const std::string& f : files) y += "    - " + f + "\n";
  return y;
}

}  // namespace foothold::testing
