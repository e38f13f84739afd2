#include "foothold/io/recording/ros_messages.h"

#include <array>
#include <cmath>
#include <cstring>

#include "byte_cursor.h"
#include "foothold/base/error.h"
#include "foothold/io/point_cloud.h"

namespace foothold {
namespace {

using internal::ByteCursor;

// The primitives of a message in either serialisation. ROS 1: little endian, packed, strings as a
// uint32 length and the characters. CDR: after the 4-byte encapsulation header (0 0 big endian,
// 0 1 little endian), each primitive aligned to its size from the first byte after the header;
// strings as a uint32 length that counts a terminating NUL, the characters and the NUL; up to 3
// bytes of padding may end the message.
class MessageReader {
 public:
  MessageReader(std::string_view data, MessageEncoding encoding, const std::string& where)
      : cdr_(encoding == MessageEncoding::kCdr),
        cursor_(Body(data, cdr_, where), where, BigEndian(data, cdr_), cdr_) {}

  std::uint8_t U8(std::string_view what) { return cursor_.U8(what); }
  bool Bool(std::string_view what) { return cursor_.U8(what) != 0; }
  std::uint32_t U32(std::string_view what) { return cursor_.U32(what); }
  double F64(std::string_view what) { return cursor_.F64(what); }
  std::string String(std::string_view what) {
    const std::uint32_t n = cursor_.U32(what);
    std::string_view s = cursor_.Bytes(n, what);
    if (cdr_) {
      if (s.empty() || s.back() != '\0') cursor_.Fail(std::string(what) + " does not end in NUL");
      s.remove_suffix(1);
    }
    return std::string(s);
  }
  std::string_view ByteSequence(std::string_view what) {
    return cursor_.Bytes(cursor_.U32(what), what);
  }
  // std_msgs/Header: the stamp [ns] and the frame id. ROS 1 has a sequence number first.
  std::int64_t Header(std::string* frame_id) {
    if (!cdr_) cursor_.U32("the header's seq");
    const std::int64_t sec = cdr_ ? std::int64_t{cursor_.I32("the stamp's sec")}
                                  : std::int64_t{cursor_.U32("the stamp's sec")};
    const std::uint32_t nsec = cursor_.U32("the stamp's nanosec");
    if (nsec >= 1000000000u)
      cursor_.Fail("has a stamp of " + std::to_string(nsec) + " ns past a second");
    *frame_id = String("the header's frame_id");
    return sec * 1000000000 + nsec;
  }
  // Every byte read (CDR: but for up to 3 bytes of padding).
  void End() {
    if (cursor_.remaining() > (cdr_ ? 3u : 0u)) {
      cursor_.Fail("has " + std::to_string(cursor_.remaining()) + " bytes after its last field");
    }
  }
  [[noreturn]] void Fail(const std::string& problem) const { cursor_.Fail(problem); }

 private:
  static bool BigEndian(std::string_view data, bool cdr) {
    return cdr && data.size() >= 2 && data[1] == 0;
  }
  static std::string_view Body(std::string_view data, bool cdr, const std::string& where) {
    if (!cdr) return data;
    if (data.size() < 4 || data[0] != 0 || (data[1] != 0 && data[1] != 1)) {
      throw InputError(where + ": does not start with a CDR encapsulation header (00 00 or 00 01)");
    }
    return data.substr(4);
  }
  bool cdr_;
  ByteCursor cursor_;
};

constexpr std::uint8_t kFloat32 = 7;
constexpr std::uint8_t kFloat64 = 8;

struct Field {
  std::uint32_t offset{0};
  std::uint8_t datatype{0};
  bool found{false};
};

// The cloud's fields; x, y and z are kept.
std::array<Field, 3> ReadFields(MessageReader& r) {
  std::array<Field, 3> xyz;
  const std::uint32_t n = r.U32("the number of fields");
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::string name = r.String("a field's name");
    Field f;
    f.offset = r.U32("a field's offset");
    f.datatype = r.U8("a field's datatype");
    r.U32("a field's count");
    f.found = true;
    if (name.size() == 1 && name[0] >= 'x' && name[0] <= 'z') xyz[name[0] - 'x'] = f;
  }
  return xyz;
}

void CheckFields(const std::array<Field, 3>& xyz, std::uint32_t point_step, MessageReader& r) {
  for (int a = 0; a < 3; ++a) {
    const std::string name(1, static_cast<char>('x' + a));
    const Field& f = xyz[a];
    if (!f.found) r.Fail("the PointCloud2 has no field '" + name + "'");
    if (f.datatype != kFloat32 && f.datatype != kFloat64) {
      r.Fail("the PointCloud2 field '" + name + "' has datatype " + std::to_string(f.datatype) +
             " (read: 7 FLOAT32, 8 FLOAT64)");
    }
    const std::uint64_t end = std::uint64_t{f.offset} + (f.datatype == kFloat32 ? 4 : 8);
    if (end > point_step) {
      r.Fail("the PointCloud2 field '" + name + "' at offset " + std::to_string(f.offset) +
             " ends at byte " + std::to_string(end) + ", beyond its point_step of " +
             std::to_string(point_step));
    }
  }
}

double LoadCoordinate(const unsigned char* p, std::uint8_t datatype, bool big_endian) {
  const int n = datatype == kFloat32 ? 4 : 8;
  unsigned char b[8];
  for (int i = 0; i < n; ++i) b[i] = p[big_endian ? n - 1 - i : i];  // to little endian
  if (n == 4) {
    float f;
    std::memcpy(&f, b, 4);
    return f;
  }
  double d;
  std::memcpy(&d, b, 8);
  return d;
}

}  // namespace

std::string NormalizeFrameId(std::string_view frame_id) {
  if (!frame_id.empty() && frame_id.front() == '/') frame_id.remove_prefix(1);
  return std::string(frame_id);
}

CloudMessage DecodePointCloud2(std::string_view data, MessageEncoding encoding,
                               const std::string& where) {
  MessageReader r(data, encoding, where);
  CloudMessage cloud;
  cloud.stamp_ns = r.Header(&cloud.frame_id);
  cloud.height = r.U32("the height");
  cloud.width = r.U32("the width");
  const std::array<Field, 3> xyz = ReadFields(r);
  const bool big_endian = r.Bool("is_bigendian");
  const std::uint32_t point_step = r.U32("the point_step");
  const std::uint32_t row_step = r.U32("the row_step");
  const std::string_view bytes = r.ByteSequence("the data");
  cloud.is_dense = r.Bool("is_dense");
  r.End();
  CheckFields(xyz, point_step, r);
  const std::uint64_t row_bytes = std::uint64_t{cloud.width} * point_step;
  if (row_step < row_bytes) {
    r.Fail("the PointCloud2's row_step " + std::to_string(row_step) + " is shorter than its " +
           std::to_string(cloud.width) + " points of point_step " + std::to_string(point_step));
  }
  const std::uint64_t need = cloud.height == 0 ? 0 : (cloud.height - 1ull) * row_step + row_bytes;
  if (bytes.size() < need) {
    r.Fail("the PointCloud2 holds " + std::to_string(bytes.size()) +
           " bytes of data, fewer than its " + std::to_string(cloud.width) + " x " +
           std::to_string(cloud.height) + " points of point_step " + std::to_string(point_step) +
           " (row_step " + std::to_string(row_step) + ") need: " + std::to_string(need));
  }
  // A cloud with no columns has no points however many rows it claims (4e9 empty rows would
  // otherwise be walked one by one).
  const std::uint64_t rows = cloud.width == 0 ? 0 : cloud.height;
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data());
  cloud.points.reserve(std::size_t{cloud.width} * rows);
  for (std::uint64_t row = 0; row < rows; ++row) {
    for (std::uint64_t col = 0; col < cloud.width; ++col) {
      const unsigned char* p = base + row * row_step + col * point_step;
      Eigen::Vector3d v;
      for (int a = 0; a < 3; ++a)
        v[a] = LoadCoordinate(p + xyz[a].offset, xyz[a].datatype, big_endian);
      if (!v.allFinite()) {
        ++cloud.nonfinite;
        continue;
      }
      if (v.cwiseAbs().maxCoeff() > kMaxPointCoordinateM) {
        r.Fail("point " + std::to_string(row * cloud.width + col) +
               " of the PointCloud2 lies beyond the coordinate limit of +-1e6 m");
      }
      cloud.points.push_back(v);
    }
  }
  return cloud;
}

std::vector<StampedTransform> DecodeTfMessage(std::string_view data, MessageEncoding encoding,
                                              const std::string& where) {
  MessageReader r(data, encoding, where);
  const std::uint32_t n = r.U32("the number of transforms");
  std::vector<StampedTransform> out;
  for (std::uint32_t k = 0; k < n; ++k) {
    StampedTransform t;
    std::string parent;
    t.stamp_ns = r.Header(&parent);
    t.parent = NormalizeFrameId(parent);
    t.child = NormalizeFrameId(r.String("the child_frame_id"));
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = r.F64("the translation");
    Eigen::Vector4d q;  // x, y, z, w
    for (int a = 0; a < 4; ++a) q[a] = r.F64("the rotation");
    const std::string which =
        "transform " + std::to_string(k) + " (" + t.parent + " -> " + t.child + ")";
    if (t.parent.empty() || t.child.empty()) r.Fail(which + " has an empty frame id");
    if (t.parent == t.child) r.Fail(which + " is its own parent");
    if (!p.allFinite() || !q.allFinite()) r.Fail(which + " is not finite");
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      r.Fail(which + " has a rotation quaternion of length " + std::to_string(q.norm()) +
             ", not 1");
    }
    t.parent_from_child =
        Eigen::Translation3d(p) * Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
    out.push_back(std::move(t));
  }
  r.End();
  return out;
}

}  // namespace foothold
