#include "foothold/io/point_cloud_io.h"

#include <gtest/gtest.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../lzf.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

const std::string kPlaneSegDir = std::string(FOOTHOLD_SHARED_DATA_DIR) + "/plane_seg/";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A fresh temporary directory per test, removed afterwards.
class PointCloudIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = ::foothold::testing::ScratchDir() / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string PathOf(const std::string& name) const { return (dir_ / name).string(); }

  /// Writes `bytes` to a file `name` in the temporary directory and returns its path.
  std::string WriteBytes(const std::string& name, const std::string& bytes) const {
    const std::string path = PathOf(name);
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
  }

  fs::path dir_;
};

/// Raw little-endian bytes of a sequence of values of type T.
template <typename T>
std::string Bytes(std::initializer_list<T> values) {
  std::string out(values.size() * sizeof(T), '\0');
  std::size_t offset = 0;
  for (const T v : values) {
    std::memcpy(out.data() + offset, &v, sizeof(T));
    offset += sizeof(T);
  }
  return out;
}

template <typename T>
std::string BigEndianBytes(std::initializer_list<T> values) {
  std::string out = Bytes<T>(values);
  for (std::size_t i = 0; i < out.size(); i += sizeof(T)) {
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k)
      std::swap(out[i + k], out[i + sizeof(T) - 1 - k]);
  }
  return out;
}

/// A valid LZF stream of `data` using literal runs only (at most 32 bytes each).
std::string LzfLiterals(const std::string& data) {
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, data.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out.append(data, i, n);
  }
  return out;
}

std::string PcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      std::size_t points, const std::string& data) {
  std::string counts;
  for (std::size_t i = 0; i < sizes.size(); i += 2) counts += i == 0 ? "1" : " 1";
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " +
         data + "\n";
}

std::string PlyHeader(const std::string& format, std::size_t vertices,
                      const std::string& properties) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) + "\n" +
         properties + "end_header\n";
}

const std::string kFloatXyz = "property float x\nproperty float y\nproperty float z\n";

/// Expects ReadPointCloud(path) to throw an InputError naming `path` and containing `phrase`.
void ExpectReadError(const std::string& path, const std::string& phrase) {
  try {
    ReadPointCloud(path);
    ADD_FAILURE() << "no error reading " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'" + path + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(phrase), std::string::npos)
        << "missing '" << phrase << "' in: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  }
}

/// `value` rounded to float. volatile: GCC 12.2 at -O2/-O3 (SLP vectorizer) can turn an Eigen
/// cast<float>().cast<double>() of a Vector3d into a plain copy of two of the three coordinates.
double RoundToFloat(double value) {
  const volatile float rounded = static_cast<float>(value);
  return static_cast<double>(rounded);
}

bool BitEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

/// The points of `path` read by Open3D, NaN and infinite points kept.
std::vector<Eigen::Vector3d> ReadWithOpen3d(const std::string& path) {
  open3d::geometry::PointCloud cloud;
  open3d::io::ReadPointCloudOption option;
  option.remove_nan_points = false;
  option.remove_infinite_points = false;
  EXPECT_TRUE(open3d::io::ReadPointCloud(path, cloud, option)) << path;
  return cloud.points_;
}

// ---------------------------------------------------------------- real clouds (README.md)

struct RealCloud {
  const char* file;
  const char* format;
  std::size_t points;
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

// Bounds computed once with this reader (and equal to Open3D's reading, checked below).
const RealCloud kRealClouds[] = {
    {"anymal_ori_entrance_stair_climb_06.pcd",
     "pcd-binary_compressed",
     107772,
     {1.29, -0.45, 0.411143},
     {5.23, 2.17, 1.83873}},
    {"terrain_med.pcd", "pcd-binary", 68913, {-2.4913, -2.5345, -1.8792}, {3.9282, 3.5816, 1.4764}},
    {"tilted-steps.pcd",
     "pcd-binary",
     181648,
     {-2.3302, -3.8016, -0.051505},
     {3.825, 3.8893, 3.8762}},
};

TEST_F(PointCloudIoTest, ReadsRealCloudsWithPinnedCountsAndBounds) {
  for (const RealCloud& real : kRealClouds) {
    SCOPED_TRACE(real.file);
    const std::string path = kPlaneSegDir + real.file;
    const CloudReadResult result = ReadPointCloud(path);
    EXPECT_EQ(result.format, real.format);
    EXPECT_EQ(result.points_read, real.points);
    EXPECT_EQ(result.dropped_nonfinite, 0u);
    ASSERT_EQ(result.cloud.size(), real.points);
    const CloudBounds bounds = ComputeBounds(result.cloud);
    EXPECT_LT((bounds.min - real.min).cwiseAbs().maxCoeff(), 1e-4) << bounds.min.transpose();
    EXPECT_LT((bounds.max - real.max).cwiseAbs().maxCoeff(), 1e-4) << bounds.max.transpose();

    // Independent reference: Open3D reads these float32 files correctly; every point must be
    // bit-identical (both widen float to double exactly).
    const std::vector<Eigen::Vector3d> reference = ReadWithOpen3d(path);
    ASSERT_EQ(reference.size(), result.cloud.size());
    std::size_t different = 0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
      different += BitEqual(reference[i], result.cloud.points[i]) ? 0 : 1;
    }
    EXPECT_EQ(different, 0u);
  }
}

TEST_F(PointCloudIoTest, RealCloudsMatchTheirDescription) {
  // README.md: ANYmal stairs, x,y on a 2 cm lattice, about 3.9 m x 2.6 m, z 0.41 to 1.84 m.
  const CloudReadResult stairs = ReadPointCloud(kPlaneSegDir + kRealClouds[0].file);
  const CloudBounds b = ComputeBounds(stairs.cloud);
  EXPECT_NEAR(b.max.x() - b.min.x(), 3.9, 0.05);
  EXPECT_NEAR(b.max.y() - b.min.y(), 2.6, 0.05);
  EXPECT_NEAR(b.min.z(), 0.41, 0.005);
  EXPECT_NEAR(b.max.z(), 1.84, 0.005);
  double worst_lattice_offset = 0.0;  // the lattice is at odd centimetres: 0.01 + 0.02 k
  for (const Eigen::Vector3d& p : stairs.cloud.points) {
    for (int axis = 0; axis < 2; ++axis) {
      const double k = (p[axis] - 0.01) / 0.02;
      worst_lattice_offset = std::max(worst_lattice_offset, std::abs(k - std::round(k)));
    }
  }
  EXPECT_LT(worst_lattice_offset, 1e-3);  // float32 rounding only
  // Stairs rise along +x: the upper half in x is higher on average.
  double z_low = 0.0, z_high = 0.0;
  std::size_t n_low = 0, n_high = 0;
  const double x_mid = 0.5 * (b.min.x() + b.max.x());
  for (const Eigen::Vector3d& p : stairs.cloud.points) {
    if (p.x() < x_mid) {
      z_low += p.z();
      ++n_low;
    } else {
      z_high += p.z();
      ++n_high;
    }
  }
  EXPECT_GT(z_high / n_high, z_low / n_low + 0.2);

  // terrain_med: about 6.4 m x 6.1 m. tilted-steps: walls up to z 3.9 m.
  const CloudBounds med = ComputeBounds(ReadPointCloud(kPlaneSegDir + kRealClouds[1].file).cloud);
  EXPECT_NEAR(med.max.x() - med.min.x(), 6.4, 0.05);
  EXPECT_NEAR(med.max.y() - med.min.y(), 6.1, 0.05);
  const CloudBounds steps = ComputeBounds(ReadPointCloud(kPlaneSegDir + kRealClouds[2].file).cloud);
  EXPECT_NEAR(steps.max.z(), 3.9, 0.05);
}

// ---------------------------------------------------------------- round trips

PointCloud TrickyCloud() {
  PointCloud cloud;
  std::mt19937_64 rng(20190423);
  std::uniform_real_distribution<double> uniform(-50.0, 50.0);
  for (int i = 0; i < 2000; ++i)
    cloud.points.emplace_back(uniform(rng), uniform(rng), uniform(rng));
  // Values whose decimal or float forms are lossy: 0.1, one ulp above 1, tiny, the largest
  // coordinate (kMaxPointCoordinateM), -0.
  cloud.points.emplace_back(0.1, 1.0 + std::numeric_limits<double>::epsilon(), -0.0);
  cloud.points.emplace_back(1e-300, 4.9406564584124654e-324, kMaxPointCoordinateM);
  cloud.points.emplace_back(-999999.123456789, 1.0 / 3.0, 2.0 / 3.0);
  return cloud;
}

TEST_F(PointCloudIoTest, RoundTripsAreBitExactInEveryFormat) {
  const PointCloud cloud = TrickyCloud();
  struct Case {
    const char* name;
    bool ascii;
    const char* format;
  };
  const Case cases[] = {
      {"c.pcd", false, "pcd-binary"}, {"c_ascii.pcd", true, "pcd-ascii"},
      {"c.ply", false, "ply-binary"}, {"c_ascii.ply", true, "ply-ascii"},
      {"c.xyz", false, "xyz"},        {"c.csv", false, "csv"},
      {"C.PCD", false, "pcd-binary"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = PathOf(c.name);
    WritePointCloud(path, cloud, c.ascii);
    const CloudReadResult back = ReadPointCloud(path);
    EXPECT_EQ(back.format, c.format);
    EXPECT_EQ(back.points_read, cloud.size());
    EXPECT_EQ(back.dropped_nonfinite, 0u);
    ASSERT_EQ(back.cloud.size(), cloud.size());
    std::size_t different = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      different += BitEqual(back.cloud.points[i], cloud.points[i]) ? 0 : 1;
    }
    EXPECT_EQ(different, 0u);
  }
  // Nothing but the outputs is left behind (atomic writes leave no temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 7);
}

TEST_F(PointCloudIoTest, Open3dReadsTheWrittenPlyFiles) {
  const PointCloud cloud = TrickyCloud();
  for (const bool ascii : {false, true}) {
    const std::string path = PathOf(ascii ? "a.ply" : "b.ply");
    WritePointCloud(path, cloud, ascii);
    const std::vector<Eigen::Vector3d> reference = ReadWithOpen3d(path);
    ASSERT_EQ(reference.size(), cloud.size());
    // Bit-exact also for ascii: Open3D parses text with strtod, which rounds correctly, and
    // the shortest round-trip form reads back as the same double.
    std::size_t different = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      different += BitEqual(reference[i], cloud.points[i]) ? 0 : 1;
    }
    EXPECT_EQ(different, 0u) << (ascii ? "ascii" : "binary");
  }
}

TEST_F(PointCloudIoTest, ReadsPcdWrittenByOpen3dIncludingLzfCompressed) {
  // Open3D writes float32 PCD; binary_compressed goes through the real liblzf compressor.
  open3d::geometry::PointCloud source;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  std::uniform_int_distribution<int> lattice(-100, 100);
  for (int i = 0; i < 5000; ++i) {
    // Half on a lattice (compressible runs), half random.
    if (i % 2 == 0) {
      source.points_.emplace_back(0.02 * lattice(rng), 0.02 * lattice(rng), 0.5);
    } else {
      source.points_.emplace_back(uniform(rng), uniform(rng), uniform(rng));
    }
  }
  struct Case {
    const char* name;
    bool ascii;
    bool compressed;
    const char* format;
  };
  const Case cases[] = {{"o_bin.pcd", false, false, "pcd-binary"},
                        {"o_lzf.pcd", false, true, "pcd-binary_compressed"},
                        {"o_ascii.pcd", true, false, "pcd-ascii"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = PathOf(c.name);
    ASSERT_TRUE(open3d::io::WritePointCloud(
        path, source, open3d::io::WritePointCloudOption(c.ascii, c.compressed)));
    const CloudReadResult back = ReadPointCloud(path);
    EXPECT_EQ(back.format, c.format);
    ASSERT_EQ(back.cloud.size(), source.points_.size());
    for (std::size_t i = 0; i < source.points_.size(); ++i) {
      const Eigen::Vector3d as_float(RoundToFloat(source.points_[i].x()),
                                     RoundToFloat(source.points_[i].y()),
                                     RoundToFloat(source.points_[i].z()));
      if (c.ascii) {
        // Open3D prints %.10g of the double; reading it as TYPE F rounds to float again.
        ASSERT_LT((back.cloud.points[i] - as_float).cwiseAbs().maxCoeff(), 1e-6) << i;
      } else {
        ASSERT_TRUE(BitEqual(back.cloud.points[i], as_float)) << i;
      }
    }
  }
}

TEST_F(PointCloudIoTest, AsciiFloat32FieldsReadLikeTheirBinaryForm) {
  // "0.1" declared TYPE F SIZE 4 is the float 0.1f, as in a binary file of that type.
  const std::string path =
      WriteBytes("f4.pcd", PcdHeader("x y z", "4 4 4", "F F F", 1, "ascii") + "0.1 0.2 0.3\n");
  const CloudReadResult r = ReadPointCloud(path);
  ASSERT_EQ(r.cloud.size(), 1u);
  EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(static_cast<double>(0.1f), static_cast<double>(0.2f),
                                               static_cast<double>(0.3f)));
}

TEST_F(PointCloudIoTest, ReadsFieldLayoutsTypesAndEndianness) {
  // PCD binary with an extra field before x, a double z and an integer y.
  {
    const std::string body = Bytes<float>({9.0f}) + Bytes<float>({1.5f}) +
                             Bytes<std::int16_t>({-7}) + Bytes<double>({0.25}) +
                             Bytes<float>({8.0f}) + Bytes<float>({2.5f}) +
                             Bytes<std::int16_t>({3}) + Bytes<double>({-0.125});
    const std::string path = WriteBytes(
        "mixed.pcd", PcdHeader("intensity x y z", "4 4 2 8", "F F I F", 2, "binary") + body);
    const CloudReadResult r = ReadPointCloud(path);
    ASSERT_EQ(r.cloud.size(), 2u);
    EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(1.5, -7, 0.25));
    EXPECT_EQ(r.cloud.points[1], Eigen::Vector3d(2.5, 3, -0.125));
  }
  // PLY big endian with properties in the order z, x, y and a face element after the vertices.
  {
    const std::string header =
        "ply\nformat binary_big_endian 1.0\ncomment test\nelement vertex 2\nproperty double z\n"
        "property float x\nproperty uchar red\nproperty float y\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n";
    const std::string body = BigEndianBytes<double>({3.0}) + BigEndianBytes<float>({1.0f}) +
                             std::string(1, '\x7f') + BigEndianBytes<float>({2.0f}) +
                             BigEndianBytes<double>({6.0}) + BigEndianBytes<float>({4.0f}) +
                             std::string(1, '\x01') + BigEndianBytes<float>({5.0f}) +
                             std::string(1, '\x03') + BigEndianBytes<std::int32_t>({0, 1, 0});
    const CloudReadResult r = ReadPointCloud(WriteBytes("be.ply", header + body));
    EXPECT_EQ(r.format, "ply-binary");
    ASSERT_EQ(r.cloud.size(), 2u);
    EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(r.cloud.points[1], Eigen::Vector3d(4, 5, 6));
  }
  // PLY ascii with an element before the vertices and a list property inside them.
  {
    const std::string text =
        "ply\nformat ascii 1.0\nelement camera 1\nproperty float f\nelement vertex 2\n"
        "property float x\nproperty list uchar int tags\nproperty float y\nproperty float z\n"
        "end_header\n35.0\n1 2 7 8 2 3\n4 0 5 6\n";
    const CloudReadResult r = ReadPointCloud(WriteBytes("lists.ply", text));
    EXPECT_EQ(r.format, "ply-ascii");
    ASSERT_EQ(r.cloud.size(), 2u);
    EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(r.cloud.points[1], Eigen::Vector3d(4, 5, 6));
  }
}

// ---------------------------------------------------------------- text clouds

TEST_F(PointCloudIoTest, CsvAndXyzWithExtraColumnsCommentsAndSeparators) {
  const std::string csv = WriteBytes("scan.csv",
                                     "# exported scan\r\n"
                                     "x,y,z,intensity,label\r\n"
                                     "1.0,2.0,3.0,0.5,ground\r\n"
                                     "\r\n"
                                     " 4 , 5 , 6 , 0.7 , wall\r\n"
                                     "# trailing comment\r\n"
                                     "-1e-3,+2.5E2,7,,\r\n");
  const CloudReadResult r = ReadPointCloud(csv);
  EXPECT_EQ(r.format, "csv");
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.cloud.points[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(r.cloud.points[2], Eigen::Vector3d(-1e-3, 250, 7));

  const std::string xyz =
      WriteBytes("scan.xyz", "1\t2\t3\t255 0 0\n  4 5   6\n7 8 9 extra words\n");
  const CloudReadResult s = ReadPointCloud(xyz);
  EXPECT_EQ(s.format, "xyz");
  ASSERT_EQ(s.cloud.size(), 3u);
  EXPECT_EQ(s.cloud.points[2], Eigen::Vector3d(7, 8, 9));

  EXPECT_EQ(ReadPointCloud(WriteBytes("scan.txt", "1 2 3")).format, "xyz");
}

// ---------------------------------------------------------------- NaN and infinity

TEST_F(PointCloudIoTest, NonFinitePointsAreCountedAndDropped) {
  const float nan_f = std::numeric_limits<float>::quiet_NaN();
  const float inf_f = std::numeric_limits<float>::infinity();
  {  // An organised PCL cloud (WIDTH 3, HEIGHT 2) with invalid pixels as NaN.
    const std::string header =
        "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 2\n"
        "POINTS 6\nDATA binary\n";
    const std::string body =
        Bytes<float>({1, 2, 3, nan_f, nan_f, nan_f, 4, 5, 6, 7, nan_f, 8, inf_f, 0, 0, 9, 10, 11});
    const CloudReadResult r = ReadPointCloud(WriteBytes("organised.pcd", header + body));
    EXPECT_EQ(r.points_read, 6u);
    EXPECT_EQ(r.dropped_nonfinite, 3u);
    ASSERT_EQ(r.cloud.size(), 3u);
    EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(r.cloud.points[1], Eigen::Vector3d(4, 5, 6));
    EXPECT_EQ(r.cloud.points[2], Eigen::Vector3d(9, 10, 11));
  }
  {  // binary_compressed: columns x..., y..., z...
    const std::string columns =
        Bytes<float>({1, nan_f, 3}) + Bytes<float>({4, 5, 6}) + Bytes<float>({7, 8, -inf_f});
    const std::string lzf = LzfLiterals(columns);
    const std::string body =
        Bytes<std::uint32_t>({static_cast<std::uint32_t>(lzf.size()), 36}) + lzf;
    const CloudReadResult r = ReadPointCloud(WriteBytes(
        "nan_lzf.pcd", PcdHeader("x y z", "4 4 4", "F F F", 3, "binary_compressed") + body));
    EXPECT_EQ(r.points_read, 3u);
    EXPECT_EQ(r.dropped_nonfinite, 2u);
    ASSERT_EQ(r.cloud.size(), 1u);
    EXPECT_EQ(r.cloud.points[0], Eigen::Vector3d(1, 4, 7));
  }
  {
    const CloudReadResult r =
        ReadPointCloud(WriteBytes("nan.pcd", PcdHeader("x y z", "4 4 4", "F F F", 3, "ascii") +
                                                 "nan 1 2\n1 2 3\n0 -inf 0\n"));
    EXPECT_EQ(r.points_read, 3u);
    EXPECT_EQ(r.dropped_nonfinite, 2u);
  }
  {
    const std::string body = Bytes<double>({kInf, 0, 0, 1, 2, 3, 0, kNaN, 0, 4, 5, 6});
    const std::string ply = PlyHeader("binary_little_endian", 4,
                                      "property double x\nproperty double y\nproperty double z\n");
    const CloudReadResult r = ReadPointCloud(WriteBytes("inf.ply", ply + body));
    EXPECT_EQ(r.points_read, 4u);
    EXPECT_EQ(r.dropped_nonfinite, 2u);
    ASSERT_EQ(r.cloud.size(), 2u);
    EXPECT_EQ(r.cloud.points[1], Eigen::Vector3d(4, 5, 6));
  }
  {
    const CloudReadResult r = ReadPointCloud(
        WriteBytes("nan.xyz", "1 2 3\nNaN 1 1\n1 inf 1\n1 1 -Infinity\n1 1 1e999\n"));
    EXPECT_EQ(r.points_read, 5u);
    EXPECT_EQ(r.dropped_nonfinite, 4u);
    EXPECT_EQ(r.cloud.size(), 1u);
  }
  // Not a single finite point: an error that says how many were dropped.
  ExpectReadError(WriteBytes("allnan.xyz", "nan nan nan\n1 inf 2\n"),
                  "has no finite points; 2 NaN/infinite dropped");
}

// ---------------------------------------------------------------- errors

TEST_F(PointCloudIoTest, FileSystemErrorsNameTheFile) {
  ExpectReadError(PathOf("missing.pcd"), "does not exist");
  fs::create_directories(PathOf("folder.pcd"));
  ExpectReadError(PathOf("folder.pcd"), "is a directory");
  ExpectReadError(WriteBytes("empty.pcd", ""), "is empty");
  ExpectReadError(WriteBytes("empty.xyz", ""), "is empty");
  ExpectReadError(WriteBytes("cloud.obj", "v 1 2 3\n"), "unsupported extension '.obj'");
  ExpectReadError(WriteBytes("cloud.obj", "v 1 2 3\n"), ".pcd, .ply, .xyz, .txt, .csv");
  ExpectReadError(WriteBytes("cloud", "1 2 3\n"), "has no file extension");
  const std::string locked = WriteBytes("locked.pcd", "x");
  ::chmod(locked.c_str(), 0);
  if (::geteuid() != 0) {  // root reads any file; the check only means something for users
    ExpectReadError(locked, "cannot be read");
  }
}

TEST_F(PointCloudIoTest, RandomBytesAreRejected) {
  std::mt19937 rng(42);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(rng());
  ExpectReadError(WriteBytes("noise.pcd", noise), "PCD");
  ExpectReadError(WriteBytes("noise.ply", noise), "is not a valid PLY file");
  ExpectReadError(WriteBytes("noise.xyz", noise), "line 1");
  ExpectReadError(WriteBytes("noise.csv", noise), "line 1");
}

TEST_F(PointCloudIoTest, TruncatedAndLyingPcdFilesAreErrorsNeverZeros) {
  const std::string xyz3 = "x y z";
  const std::string body = Bytes<float>({1, 2, 3, 4, 5, 6, 7, 8, 9});
  // Binary body cut inside the third point.
  ExpectReadError(
      WriteBytes("cut.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 3, "binary") + body.substr(0, 30)),
      "is truncated or its header overstates the point count");
  // Header claims more points than the complete binary body holds.
  ExpectReadError(WriteBytes("lie.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 5, "binary") + body),
                  "3 complete points");
  // More data than declared.
  ExpectReadError(WriteBytes("more.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 2, "binary") + body),
                  "more than the 2 points of 12 bytes");
  // ASCII missing lines (Open3D would return zeros here).
  ExpectReadError(
      WriteBytes("cut_ascii.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 4, "ascii") + "1 2 3\n4 5 6\n"),
      "declares 4 points but the ascii body holds 2");
  ExpectReadError(WriteBytes("more_ascii.pcd",
                             PcdHeader(xyz3, "4 4 4", "F F F", 1, "ascii") + "1 2 3\n4 5 6\n"),
                  "extra data at line 13");
  ExpectReadError(
      WriteBytes("short_line.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 2, "ascii") + "1 2 3\n4 5\n"),
      "has 2 values on line 13 but its fields need 3");
  ExpectReadError(
      WriteBytes("word.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 2, "ascii") + "1 2 3\n4 five 6\n"),
      "'five' on line 13 where field y needs a number");
  // WIDTH x HEIGHT disagreeing with POINTS.
  ExpectReadError(WriteBytes("wh.pcd",
                             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\n"
                             "POINTS 3\nDATA ascii\n1 2 3\n1 2 3\n1 2 3\n"),
                  "disagrees with POINTS 3");
  // A header cut before DATA.
  ExpectReadError(WriteBytes("no_data.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"),
                  "has no DATA line");
  ExpectReadError(WriteBytes("bad_data.pcd", PcdHeader(xyz3, "4 4 4", "F F F", 1, "zip") + body),
                  "'DATA zip'");
  ExpectReadError(WriteBytes("bad_width.pcd",
                             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -3\n"
                             "DATA ascii\n"),
                  "WIDTH '-3'");
  ExpectReadError(WriteBytes("f2.pcd", PcdHeader(xyz3, "4 2 4", "F F F", 1, "ascii") + "1 2 3\n"),
                  "field 'y' with TYPE F and SIZE 2");
  ExpectReadError(WriteBytes("sizes.pcd", PcdHeader(xyz3, "4 4", "F F F", 1, "ascii") + "1 2 3\n"),
                  "2 values in its header entry SIZE for the 3 FIELDS");
}

TEST_F(PointCloudIoTest, BadCompressedPcdFilesAreErrors) {
  const std::string header = PcdHeader("x y z", "4 4 4", "F F F", 2, "binary_compressed");
  const std::string columns = Bytes<float>({1, 2, 3, 4, 5, 6});
  const std::string lzf = LzfLiterals(columns);
  const auto sizes = [](std::size_t compressed, std::size_t uncompressed) {
    return Bytes<std::uint32_t>(
        {static_cast<std::uint32_t>(compressed), static_cast<std::uint32_t>(uncompressed)});
  };
  // Valid, with PCL-style zero padding after the block.
  const CloudReadResult ok = ReadPointCloud(
      WriteBytes("ok.pcd", header + sizes(lzf.size(), 24) + lzf + std::string(5, '\0')));
  ASSERT_EQ(ok.cloud.size(), 2u);
  EXPECT_EQ(ok.cloud.points[1], Eigen::Vector3d(2, 4, 6));
  // Compressed block shorter than declared.
  ExpectReadError(WriteBytes("cut.pcd", header + sizes(lzf.size(), 24) + lzf.substr(0, 10)),
                  "is truncated: its compressed block declares");
  // No room even for the two size fields.
  ExpectReadError(WriteBytes("cut8.pcd", header + "abc"),
                  "fewer than the 8 of its two size fields");
  // The header lies: 2 points of 12 bytes are 24 bytes, the block unpacks to 36.
  const std::string lzf36 = LzfLiterals(Bytes<float>({1, 2, 3, 4, 5, 6, 7, 8, 9}));
  ExpectReadError(WriteBytes("lie.pcd", header + sizes(lzf36.size(), 36) + lzf36),
                  "declares 2 points of 12 bytes but a compressed block that unpacks to 36 bytes");
  // Declared size right, stream shorter: corrupt.
  const std::string lzf20 = LzfLiterals(columns.substr(0, 20));
  ExpectReadError(WriteBytes("short.pcd", header + sizes(lzf20.size(), 24) + lzf20),
                  "corrupt compressed data");
  // A back reference before the start of the output: corrupt.
  ExpectReadError(WriteBytes("backref.pcd", header + sizes(2, 24) + std::string("\x20\x05", 2)),
                  "corrupt compressed data");
  // Non-zero bytes after the block.
  ExpectReadError(WriteBytes("trailer.pcd", header + sizes(lzf.size(), 24) + lzf + "junk"),
                  "not zero padding");
}

TEST_F(PointCloudIoTest, TruncatedAndLyingPlyFilesAreErrors) {
  const std::string body = Bytes<float>({1, 2, 3, 4, 5, 6, 7, 8, 9});
  ExpectReadError(
      WriteBytes("cut.ply", PlyHeader("binary_little_endian", 3, kFloatXyz) + body.substr(0, 33)),
      "is truncated or its header overstates the vertex count");
  ExpectReadError(WriteBytes("lie.ply", PlyHeader("binary_little_endian", 4, kFloatXyz) + body),
                  "declares 4 vertices of 12 bytes but the binary body holds 3 complete vertices");
  ExpectReadError(WriteBytes("more.ply", PlyHeader("binary_little_endian", 2, kFloatXyz) + body),
                  "12 bytes after the 2 vertices");
  ExpectReadError(WriteBytes("cut_ascii.ply", PlyHeader("ascii", 3, kFloatXyz) + "1 2 3\n4 5 6\n"),
                  "declares 3 vertices but the ascii body holds 2");
  ExpectReadError(WriteBytes("more_ascii.ply", PlyHeader("ascii", 1, kFloatXyz) + "1 2 3\n4 5 6\n"),
                  "extra data at line 9");
  ExpectReadError(WriteBytes("word.ply", PlyHeader("ascii", 2, kFloatXyz) + "1 2 3\n4 5 six\n"),
                  "'six' on line 9 where property z needs a number");
  ExpectReadError(WriteBytes("count.ply", PlyHeader("ascii", 2, kFloatXyz) + "1 2 3\n4 5 6 7\n"),
                  "has 4 values on line 9");
  ExpectReadError(WriteBytes("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"),
                  "has no end_header line");
  ExpectReadError(WriteBytes("format.ply", PlyHeader("binary_middle_endian", 1, kFloatXyz)),
                  "unknown PLY format 'binary_middle_endian'");
  ExpectReadError(WriteBytes("type.ply", PlyHeader("ascii", 1, "property real x\n") + "1\n"),
                  "unknown PLY property type 'real'");
  ExpectReadError(WriteBytes("no_vertex.ply",
                             "ply\nformat ascii 1.0\nelement point 1\nproperty float x\n"
                             "end_header\n1\n"),
                  "has no 'vertex' element");
  // A list in the element before the vertices, cut short.
  ExpectReadError(WriteBytes("cut_list.ply",
                             "ply\nformat binary_little_endian 1.0\nelement tag 1\n"
                             "property list uchar int ids\nelement vertex 1\n" +
                                 kFloatXyz + "end_header\n" + std::string(1, '\x05') +
                                 Bytes<std::int32_t>({1, 2})),
                  "ends inside the element 'tag'");
}

TEST_F(PointCloudIoTest, MissingCoordinateFieldsAreErrors) {
  ExpectReadError(
      WriteBytes("xy_rgb.pcd", PcdHeader("x y rgb", "4 4 4", "F F U", 1, "ascii") + "1 2 3\n"),
      "lacks the field(s) z (its FIELDS are x y rgb)");
  ExpectReadError(
      WriteBytes("none.pcd", PcdHeader("a b c", "4 4 4", "F F F", 1, "ascii") + "1 2 3\n"),
      "lacks the field(s) x, y, z");
  ExpectReadError(
      WriteBytes("no_z.ply",
                 PlyHeader("ascii", 1, "property float x\nproperty float y\n") + "1 2\n"),
      "lacks the vertex property(ies) z");
  ExpectReadError(WriteBytes("count_x.pcd",
                             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 2 1 1\n"
                             "WIDTH 1\nDATA ascii\n1 1 2 3\n"),
                  "field 'x' with COUNT 2");
}

TEST_F(PointCloudIoTest, NonNumericTextNamesTheLine) {
  ExpectReadError(WriteBytes("bad.xyz", "# comment\n1 2 3\n4 5 abc\n"),
                  "non-numeric value 'abc' on line 3 where z is expected");
  ExpectReadError(WriteBytes("bad.csv", "1,2,3\n4,,6\n"), "non-numeric value '' on line 2");
  ExpectReadError(WriteBytes("short.xyz", "1 2 3\n4 5\n"), "has 2 value(s) on line 2");
  ExpectReadError(WriteBytes("only_comments.xyz", "# nothing\n\n# here\n"), "holds no points");
  ExpectReadError(WriteBytes("double_sign.xyz", "1 2 --3\n"), "'--3' on line 1");
}

TEST_F(PointCloudIoTest, WriteErrorsNameTheFileAndLeaveNothingBehind) {
  PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  const auto expect_write_error = [&](const std::string& path, const PointCloud& c,
                                      const std::string& phrase) {
    try {
      WritePointCloud(path, c);
      ADD_FAILURE() << "no error writing " << path;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("'" + path + "'"), std::string::npos) << message;
      EXPECT_NE(message.find(phrase), std::string::npos) << message;
    }
    EXPECT_FALSE(fs::exists(path) && fs::is_regular_file(path)) << path;
  };
  expect_write_error(PathOf("out.obj"), cloud, "unsupported extension '.obj'");
  expect_write_error(PathOf("out.pcd"), PointCloud{}, "would hold no points");
  PointCloud bad = cloud;
  bad.points.emplace_back(0, kNaN, 0);
  expect_write_error(PathOf("out.ply"), bad, "non-finite point 1");
  expect_write_error(PathOf("no_such_dir/out.pcd"), cloud, "cannot open output");
  fs::create_directories(PathOf("dir.pcd"));
  expect_write_error(PathOf("dir.pcd"), cloud, "is a directory");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// ---------------------------------------------------------------- LZF

TEST(LzfTest, DecompressesLiteralsAndOverlappingBackReferences) {
  // "abc" as a literal run, then a match of 6 bytes at distance 3: "abcabcabc".
  const unsigned char stream[] = {0x02, 'a', 'b', 'c', (4 << 5) | 0, 0x02};
  std::vector<unsigned char> out(9);
  const auto n = internal::LzfDecompress(stream, out);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(*n, 9u);
  EXPECT_EQ(std::string(out.begin(), out.end()), "abcabcabc");
  // A long match (length code 7 plus an extra byte): 1 literal then 7 + 3 + 2 = 12 copies.
  const unsigned char long_match[] = {0x00, 'z', (7 << 5) | 0, 3, 0x00};
  std::vector<unsigned char> zs(13);
  ASSERT_EQ(internal::LzfDecompress(long_match, zs), 13u);
  EXPECT_EQ(std::string(zs.begin(), zs.end()), std::string(13, 'z'));
}

TEST(LzfTest, RejectsCorruptStreams) {
  std::vector<unsigned char> out(16);
  const unsigned char before_start[] = {0x00, 'a', (1 << 5) | 0, 0x05};  // distance 6 > 1
  EXPECT_FALSE(internal::LzfDecompress(before_start, out).has_value());
  const unsigned char short_literal[] = {0x05, 'a', 'b'};  // 6 bytes announced, 2 present
  EXPECT_FALSE(internal::LzfDecompress(short_literal, out).has_value());
  const unsigned char cut_match[] = {0x00, 'a', (1 << 5) | 0};  // missing distance byte
  EXPECT_FALSE(internal::LzfDecompress(cut_match, out).has_value());
  std::vector<unsigned char> tiny(2);
  const unsigned char too_long[] = {0x02, 'a', 'b', 'c'};  // 3 bytes into a 2-byte buffer
  EXPECT_FALSE(internal::LzfDecompress(too_long, tiny).has_value());
}

TEST_F(PointCloudIoTest, CoordinatesBeyondTheLimitNameThePointAndValue) {
  // 1e200 is finite but beyond kMaxPointCoordinateM; its squares would overflow the map's moments.
  const std::string xyz = WriteBytes("far.xyz", "0 0 0\n1 2 3\n0.5 0.5 1e200\n");
  ExpectReadError(xyz, "point 2 with z = 1e+200 m");
  ExpectReadError(xyz, "coordinate limit of +-1000000 m");
  const std::string pcd = WriteBytes("far.pcd", PcdHeader("x y z", "8 8 8", "F F F", 2, "binary") +
                                                    Bytes<double>({0.0, 0.0, 0.0, -2e6, 0.0, 0.0}));
  ExpectReadError(pcd, "point 1 with x = -2e+06 m");
  const std::string ply = WriteBytes("far.ply", PlyHeader("ascii", 1, kFloatXyz) + "0 1e7 0\n");
  ExpectReadError(ply, "point 0 with y = 1e+07 m");
  // At the limit is fine, and non-finite values are still dropped and counted, not rejected.
  const CloudReadResult edge =
      ReadPointCloud(WriteBytes("edge.xyz", "1e6 -1e6 1e6\nnan 0 0\n1e999 0 0\n"));
  EXPECT_EQ(edge.cloud.size(), 1u);
  EXPECT_EQ(edge.dropped_nonfinite, 2u);
  // The writer refuses what the reader would reject.
  const PointCloud far{{{0.0, 0.0, 0.0}, {0.0, 0.0, 1e200}}};
  try {
    WritePointCloud(PathOf("far_out.pcd"), far);
    ADD_FAILURE() << "wrote a point beyond the limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 1 with z = 1e+200 m"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(PathOf("far_out.pcd")));
}

TEST_F(PointCloudIoTest, BufferReaderMatchesTheFileReader) {
  const PointCloud cloud{{{0.0, 0.0, 0.0}, {1.5, -2.0, 0.25}, {3.0, 1.0, -1.0}}};
  for (const std::string name : {"c.pcd", "c.ply", "c.xyz", "c.csv"}) {
    SCOPED_TRACE(name);
    const std::string path = PathOf(name);
    WritePointCloud(path, cloud);
    const CloudReadResult from_file = ReadPointCloud(path);
    const std::string bytes = ReadWholeFile(path, "cloud");
    const CloudReadResult from_buffer =
        ReadPointCloudFromBuffer(bytes, PointCloudFormatFromPath(path), path);
    EXPECT_EQ(from_buffer.format, from_file.format);
    EXPECT_EQ(from_buffer.cloud.points, cloud.points);
    // The buffer name stands for the file in messages.
    try {
      ReadPointCloudFromBuffer(bytes.substr(0, bytes.size() - 3), PointCloudFormatFromPath(path),
                               "memory.buf");
      if (name != "c.xyz" && name != "c.csv") ADD_FAILURE() << "truncated buffer read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("point cloud 'memory.buf'"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(ReadPointCloudFromBuffer("", PointCloudFormat::kPcd, "empty"), InputError);
}

TEST_F(PointCloudIoTest, CompressedBlockClaimingTooManyBytesIsRejectedBeforeAllocating) {
  // 1e8 points of 12 bytes (1.2 GB) from 7 compressed bytes: more than LZF's 88-fold expansion.
  std::string body = Bytes<std::uint32_t>({7, 1200000000}) + std::string(7, '\0');
  const std::string path = WriteBytes(
      "liar.pcd", PcdHeader("x y z", "4 4 4", "F F F", 100000000, "binary_compressed") + body);
  ExpectReadError(path, "compressed block of 7 bytes that claims to unpack to 1200000000 bytes");
  ExpectReadError(path, "88-fold");
}

}  // namespace
}  // namespace foothold
