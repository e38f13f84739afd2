// Writes the seed corpora of the recording fuzz targets (fuzz/corpus/{ros1_bag,mcap,cdr,
// rosbag2_sqlite,rosbag2_metadata}/) with the tests' writers: small files with clouds of both
// datatypes and byte orders, TF of both kinds and every chunk compression. Not built by CMake;
// docs/FUZZING.md gives the command that builds and runs it.
#include <filesystem>
#include <fstream>
#include <string>

#include "foothold_testing/recording_writers.h"

namespace t = foothold::testing;
using Kind = t::MessageWriter::Kind;

namespace {

constexpr std::int64_t kT0 = 1700000000LL * 1000000000LL;

void Put(const std::string& path, const std::string& bytes) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::vector<Eigen::Vector3d> Points(int n) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(0.1 * i, -0.2 * i, i % 2 ? 0.5 : 0.0);
  return p;
}

t::CloudLayout Float64BigEndian() {
  t::CloudLayout l;
  l.datatype = 8;
  l.offsets[0] = 0;
  l.offsets[1] = 8;
  l.offsets[2] = 16;
  l.point_step = 25;
  l.big_endian = true;
  l.height = 2;
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "fuzz/corpus";
  const Eigen::Isometry3d X(Eigen::Translation3d(0.5, 0, 1) *
                            Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  // ROS 1 bags: one per compression.
  const std::vector<t::BagConnection> conns{{0, "/points", "sensor_msgs/PointCloud2"},
                                            {1, "/tf", "tf2_msgs/TFMessage"},
                                            {2, "/tf", "tf/tfMessage"},
                                            {3, "/tf_static", "tf2_msgs/TFMessage"}};
  const std::vector<t::BagMessage> msgs{
      {3, kT0, t::TfMessageBytes(Kind::kRos1, {{"base", "/lidar", kT0, X}})},
      {1, kT0, t::TfMessageBytes(Kind::kRos1, {{"odom", "base", kT0, X}})},
      {2, kT0 + 9, t::TfMessageBytes(Kind::kRos1, {{"/odom", "base", kT0 + 9, X}})},
      {0, kT0 + 1, t::CloudMessageBytes(Kind::kRos1, Points(6), "lidar", kT0 + 1)},
      {0, kT0 + 2,
       t::CloudMessageBytes(Kind::kRos1, Points(4), "/lidar", kT0 + 2, Float64BigEndian())}};
  for (const std::string c : {"none", "bz2", "lz4"}) {
    Put(dir + "/ros1_bag/two_chunks_" + c + ".bag",
        t::WriteRos1Bag(conns, {{msgs[0], msgs[1], msgs[3]}, {msgs[2], msgs[4]}}, c));
  }
  // MCAP: one per compression.
  const std::vector<t::McapChannel> channels{{1, "/points", "sensor_msgs/msg/PointCloud2"},
                                             {2, "/tf", "tf2_msgs/msg/TFMessage"},
                                             {3, "/tf_static", "tf2_msgs/msg/TFMessage"}};
  const std::vector<t::McapMessage> cdr{
      {3, kT0, t::TfMessageBytes(Kind::kCdrLittle, {{"base", "lidar", kT0, X}})},
      {2, kT0, t::TfMessageBytes(Kind::kCdrBig, {{"odom", "base", kT0, X}})},
      {1, kT0, t::CloudMessageBytes(Kind::kCdrLittle, Points(5), "lidar", kT0)},
      {1, kT0, t::CloudMessageBytes(Kind::kCdrBig, Points(4), "lidar", kT0, Float64BigEndian())}};
  for (const std::string c : {"", "lz4", "zstd"}) {
    Put(dir + "/mcap/two_chunks_" + (c.empty() ? "none" : c) + ".mcap",
        t::WriteMcap(channels, {{cdr[0], cdr[1], cdr[2]}, {cdr[3]}}, c));
  }
  // Messages alone: the first byte picks the type (bit 0: TF) and the encoding (bit 1: CDR).
  Put(dir + "/cdr/cloud_ros1.bin", std::string(1, '\0') + msgs[3].data);
  Put(dir + "/cdr/cloud_cdr_le.bin", std::string(1, '\2') + cdr[2].data);
  Put(dir + "/cdr/cloud_cdr_be_float64.bin", std::string(1, '\2') + cdr[3].data);
  Put(dir + "/cdr/tf_ros1.bin", std::string(1, '\1') + msgs[1].data);
  Put(dir + "/cdr/tf_cdr_be.bin", std::string(1, '\3') + cdr[1].data);
  // rosbag2: a .db3 file and metadata.
  const std::string db3 = dir + "/rosbag2_sqlite/bag_0.db3";
  std::filesystem::create_directories(dir + "/rosbag2_sqlite");
  t::WriteRosbag2Db3(db3, channels, cdr);
  Put(dir + "/rosbag2_metadata/sqlite3.yaml",
      t::Rosbag2MetadataYaml("sqlite3", {"bag_0.db3"}, channels,
                             {{"/points", 2}, {"/tf", 1}, {"/tf_static", 1}}));
  Put(dir + "/rosbag2_metadata/mcap_two_files.yaml",
      t::Rosbag2MetadataYaml("mcap", {"bag_0.mcap", "bag_1.mcap"}, channels, {{"/points", 7}}));
  return 0;
}
