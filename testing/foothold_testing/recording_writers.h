#pragma once
/// @file
/// Small writers of recordings for the tests (never used by the library): ROS 1 and CDR message
/// serialisation of PointCloud2 and TFMessage, ROS 1 bags (chunks none, bz2, lz4) and MCAP files
/// (chunks none, lz4, zstd). They write what the formats' specifications say, so that the readers
/// can be tested on files with known content and on files that lie.

#include <bzlib.h>
#include <lz4frame.h>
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
  std::string data(std::size_t{row_step} * l.height, '\0');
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
  data.resize(
      static_cast<std::size_t>(static_cast<std::int64_t>(data.size()) + l.data_bytes_delta));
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

}  // namespace foothold::testing
