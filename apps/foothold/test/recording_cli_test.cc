// foothold map RECORDING (docs/ROS.md): the three real ROS 1 recordings of the test data (exact
// counts from scripts/ros1_bag_census.py), bags written by the tests' writer, and every bad input:
// one sentence naming the file, the topic and the message, exit 1 (2 for bad usage), no map.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "foothold_testing/cli_run.h"
#include "foothold_testing/recording_writers.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using testing::BagConnection;
using testing::BagMessage;
using testing::CliRun;
using testing::CloudLayout;
using testing::CloudMessageBytes;
using testing::RunCli;
using testing::ScratchPath;
using testing::TfMessageBytes;
using Kind = testing::MessageWriter::Kind;

const std::string kDir = std::string(FOOTHOLD_SHARED_DATA_DIR) + "/rosbag/";
constexpr std::int64_t kT0 = 1600000000LL * 1000000000LL;

std::string Q(const std::string& s) {
  return "'" + s + "'";
}

std::string Write(const std::string& name, const std::string& bytes) {
  const std::string path = ScratchPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool HaveRealBags() {
  return std::filesystem::exists(kDir + "sick_lms1xxx_radar_bz2.bag");
}

// 13 of the 89 scans precede the first /cloud -> /radar transform (at 1663929585.734 s): TF does
// not extrapolate, so 76 scans of 541 points are placed in 'radar' and 13 are reported skipped.
TEST(RecordingCli, SickScansPlacedInTheRadarFrameThroughTf) {
  if (!HaveRealBags()) GTEST_SKIP() << "no " << kDir;
  const std::string out = ScratchPath("sick.map");
  const CliRun run =
      RunCli("map " + Q(kDir + "sick_lms1xxx_radar_bz2.bag") +
             " --topic /cloud --frame /radar --resolution 0.05 -o " + Q(out) + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["frame"], "radar");
  EXPECT_EQ(j["messages_on_topic"], 89);
  EXPECT_EQ(j["messages_placed"], 76);
  EXPECT_EQ(j["messages_skipped_no_transform"], 13);
  EXPECT_EQ(j["points_read"], 76 * 541);
  EXPECT_EQ(j["points_used"], 76 * 541);
  EXPECT_EQ(j["tf_transforms"], 17);
  EXPECT_TRUE(std::filesystem::exists(out));
  const CliRun text = RunCli("map " + Q(kDir + "sick_lms1xxx_radar_bz2.bag") +
                             " --topic /cloud --frame radar --resolution 0.05 -o " + Q(out));
  EXPECT_NE(text.out.find("13 skipped without a transform at their stamp (the first, message 0: "
                          "cannot transform its frame 'cloud' into the frame 'radar'"),
            std::string::npos)
      << text.out;
}

TEST(RecordingCli, LuminarLz4SweepsWithTheMapOptions) {
  if (!HaveRealBags()) GTEST_SKIP() << "no " << kDir;
  const CliRun run = RunCli("map " + Q(kDir + "embag_luminar_lz4.bag") +
                            " --topic /luminar_pointcloud --resolution 0.25 --crop "
                            "-20,20,0,40,-10,10 -o " +
                            Q(ScratchPath("lum.map")) + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["frame"], "luminar_lidar");
  EXPECT_EQ(j["messages_placed"], 5);
  EXPECT_EQ(j["points_read"], 180822);
  EXPECT_EQ(j["points_used"].get<int>() + j["points_dropped"]["crop"].get<int>(), 180822);
  EXPECT_GT(j["points_dropped"]["crop"].get<int>(), 0);
  EXPECT_EQ(j["tf_transforms"], 0);
  const CliRun last =
      RunCli("map " + Q(kDir + "embag_luminar_lz4.bag") +
             " --topic /luminar_pointcloud --messages last --resolution 0.25 --crop "
             "-20,20,0,40,-10,10 -o " +
             Q(ScratchPath("lum.map")) + " --json");
  ASSERT_EQ(last.status, 0) << last.err;
  EXPECT_EQ(nlohmann::json::parse(last.out)["points_read"], 36336);  // the fifth sweep's width
}

TEST(RecordingCli, JskCloudInItsOwnFrameAndTfThatNeverReachesTheMap) {
  if (!HaveRealBags()) GTEST_SKIP() << "no " << kDir;
  const std::string bag = kDir + "jsk_watercan_humanoid.bag";
  const std::string topic = "/euclidean_cluster_indices_decomposer/output00";
  const std::string out = ScratchPath("jsk.map");
  const CliRun run =
      RunCli("map " + Q(bag) + " --topic " + topic + " --resolution 0.02 -o " + Q(out) + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["points_read"], 13966);
  EXPECT_EQ(nlohmann::json::parse(run.out)["frame"], "ground");  // '/ground' in the message
  std::filesystem::remove(out);
  // The cloud is stamped 5.6 s before the first transform of map -> biped_odom_particle.
  const CliRun map = RunCli("map " + Q(bag) + " --topic " + topic + " --frame map -o " + Q(out));
  EXPECT_EQ(map.status, 1);
  EXPECT_NE(map.err.find("recording '" + bag + "', topic '" + topic +
                         "': none of the 1 messages selected could be placed; message 0: cannot "
                         "transform its frame 'ground' into the frame 'map': the transform map -> "
                         "biped_odom_particle is known from 1527240257.600573062 s"),
            std::string::npos)
      << map.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CliRun list = RunCli("map " + Q(bag) + " --list-topics --json");
  ASSERT_EQ(list.status, 0) << list.err;
  const auto topics = nlohmann::json::parse(list.out)["topics"];
  ASSERT_EQ(topics.size(), 2u);
  EXPECT_EQ(topics[0]["name"], "/tf");
  EXPECT_EQ(topics[0]["messages"], 3532);
  EXPECT_EQ(topics[0]["types"].size(), 2u);
}

// A bag of two clouds in 'lidar' and TF odom -> base (dynamic) -> lidar (static).
std::string SmallBag(const std::string& compression, const CloudLayout& layout = {}) {
  const std::vector<BagConnection> conns{{0, "/points", "sensor_msgs/PointCloud2"},
                                         {1, "/tf", "tf2_msgs/TFMessage"},
                                         {2, "/tf_static", "tf2_msgs/TFMessage"}};
  const Eigen::Isometry3d up(Eigen::Translation3d(0, 0, 0.5));
  std::vector<BagMessage> m{
      {2, kT0, TfMessageBytes(Kind::kRos1, {{"base", "lidar", kT0, up}})},
      {1, kT0, TfMessageBytes(Kind::kRos1, {{"odom", "base", kT0, Eigen::Isometry3d::Identity()}})},
      {1, kT0 + 100,
       TfMessageBytes(Kind::kRos1, {{"odom", "base", kT0 + 100,
                                     Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0))}})}};
  for (int k = 0; k < 2; ++k) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 20; ++i) points.emplace_back(0.05 * i, 0.05 * (i % 4), 0.01 * k);
    m.push_back({0, kT0 + 100 * k,
                 CloudMessageBytes(Kind::kRos1, points, "/lidar", kT0 + 100 * k, layout)});
  }
  return testing::WriteRos1Bag(conns, {m}, compression);
}

// The map of a bag equals the map of its points read from a text file (same options), so a
// recording enters the same pipeline as any cloud; the bag is told by its content, not its name.
TEST(RecordingCli, ABagMapsAsItsPointsWould) {
  const std::string bag = Write("rec.dat", SmallBag("bz2"));
  std::ostringstream xyz;
  xyz.precision(17);
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 20; ++i) {
      xyz << float(0.05 * i) + double(k) << " " << float(0.05 * (i % 4)) << " "
          << float(0.01 * k) + 0.5 << "\n";
    }
  }
  const std::string text = Write("rec.xyz", xyz.str());
  const std::string a = ScratchPath("bag.map"), b = ScratchPath("xyz.map");
  const std::string opts = " --resolution 0.05 --origin -0.1,-0.1 --fill-holes 0";
  const CliRun bag_run =
      RunCli("map " + Q(bag) + " --topic /points --frame odom" + opts + " -o " + Q(a));
  ASSERT_EQ(bag_run.status, 0) << bag_run.err;
  ASSERT_EQ(RunCli("map " + Q(text) + opts + " -o " + Q(b)).status, 0);
  EXPECT_EQ(ReadText(a), ReadText(b));
}

// The same clouds and TF as SmallBag in ROS 2's storages (CDR): MCAP with zstd chunks, a .db3
// file and a rosbag2 folder give the map the ROS 1 bag gives, bit for bit.
TEST(RecordingCli, Ros2RecordingsMapAsTheRos1BagDoes) {
  using testing::McapChannel;
  using testing::McapMessage;
  const std::vector<McapChannel> channels{{1, "/points", "sensor_msgs/msg/PointCloud2"},
                                          {2, "/tf", "tf2_msgs/msg/TFMessage"},
                                          {3, "/tf_static", "tf2_msgs/msg/TFMessage"}};
  const Eigen::Isometry3d up(Eigen::Translation3d(0, 0, 0.5));
  std::vector<McapMessage> m{
      {3, kT0, TfMessageBytes(Kind::kCdrLittle, {{"base", "lidar", kT0, up}})},
      {2, kT0,
       TfMessageBytes(Kind::kCdrBig, {{"odom", "base", kT0, Eigen::Isometry3d::Identity()}})},
      {2, kT0 + 100,
       TfMessageBytes(Kind::kCdrLittle, {{"odom", "base", kT0 + 100,
                                          Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0))}})}};
  for (int k = 0; k < 2; ++k) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 20; ++i) points.emplace_back(0.05 * i, 0.05 * (i % 4), 0.01 * k);
    m.push_back(
        {1, kT0 + 100 * k,
         CloudMessageBytes(k ? Kind::kCdrBig : Kind::kCdrLittle, points, "lidar", kT0 + 100 * k)});
  }
  const std::string mcap =
      Write("ros2.mcap", testing::WriteMcap(channels, {{m[0], m[1], m[3]}, {m[2], m[4]}}, "zstd"));
  const std::string dir = ScratchPath("ros2_folder");
  std::filesystem::create_directories(dir);
  testing::WriteRosbag2Db3(dir + "/bag_0.db3", channels, m);
  Write("ros2_folder/metadata.yaml",
        testing::Rosbag2MetadataYaml("sqlite3", {"bag_0.db3"}, channels,
                                     {{"/points", 2}, {"/tf", 2}, {"/tf_static", 1}}));
  const std::string opts = " --topic /points --frame odom --resolution 0.05 --origin -0.1,-0.1 -o ";
  const std::string bag = Write("ros1.bag", SmallBag("none"));
  ASSERT_EQ(RunCli("map " + Q(bag) + opts + Q(ScratchPath("ros1.map"))).status, 0);
  for (const std::string& input : {mcap, dir + "/bag_0.db3", dir}) {
    const std::string out = ScratchPath("ros2.map");
    const CliRun run = RunCli("map " + Q(input) + opts + Q(out));
    ASSERT_EQ(run.status, 0) << input << "\n" << run.err;
    EXPECT_EQ(ReadText(out), ReadText(ScratchPath("ros1.map"))) << input;
  }
  const CliRun list = RunCli("map " + Q(dir) + " --list-topics");
  EXPECT_NE(list.out.find("(rosbag2 folder (sqlite3), 0 chunks): 3 topics"), std::string::npos)
      << list.out;
}

void ExpectError(const std::string& args, int status, const std::string& message) {
  const std::string out = ScratchPath("bad.map");
  std::filesystem::remove(out);
  const CliRun run = RunCli("map " + args + " -o " + Q(out));
  EXPECT_EQ(run.status, status) << args << "\n" << run.err;
  EXPECT_NE(run.err.find(message), std::string::npos) << args << "\n" << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << args;
}

TEST(RecordingCli, BadInputNamesTheFileTheTopicAndTheMessage) {
  const std::string good = Write("good.bag", SmallBag("lz4"));
  ExpectError(Q(good) + " --topic /nope", 1,
              "recording '" + good +
                  "' has no topic '/nope'; its topics: /tf_static "
                  "(tf2_msgs/TFMessage, 1 message), /tf (tf2_msgs/TFMessage, 2 messages), /points "
                  "(sensor_msgs/PointCloud2, 2 messages)");
  ExpectError(Q(good) + " --topic /tf", 1,
              "topic '/tf' carries tf2_msgs/TFMessage, not sensor_msgs/PointCloud2");
  ExpectError(Q(good), 2, "--topic is required for the recording '" + good + "'");
  ExpectError(Q(good) + " --topic /points --frame mars", 1,
              "recording '" + good +
                  "', topic '/points', message 0: cannot transform its frame "
                  "'lidar' into the frame 'mars': TF never names the frame 'mars'");
  ExpectError(Q(good) + " --topic /points --messages 2", 2,
              "--messages 2: topic '/points' of recording '" + good + "' has 2 messages, 0 to 1");
  ExpectError(Q(good) + " --topic /points --messages 1:0", 2, "--messages: '1:0' is none of");
  CloudLayout lie;
  lie.offsets[2] = 13;
  const std::string lying = Write("lying.bag", SmallBag("none", lie));
  ExpectError(Q(lying) + " --topic /points", 1,
              "recording '" + lying +
                  "', topic '/points', message 0: the PointCloud2 field 'z' at "
                  "offset 13 ends at byte 17, beyond its point_step of 16");
  CloudLayout cut;
  cut.data_bytes_delta = -16;
  const std::string short_data = Write("short.bag", SmallBag("none", cut));
  ExpectError(Q(short_data) + " --topic /points", 1,
              "recording '" + short_data +
                  "', topic '/points', message 0: the PointCloud2 holds 304 "
                  "bytes of data, fewer than its 20 x 1 points of point_step 16");
  const std::string bag = SmallBag("none");
  const std::string truncated = Write("truncated.bag", bag.substr(0, bag.size() / 2));
  ExpectError(Q(truncated) + " --topic /points", 1,
              "ROS 1 bag '" + truncated +
                  "', record at byte 13: declares 4027 bytes of data, but "
                  "only 3322 follow (cut short, or a length that lies)");
  const std::string no_index = Write("no_index.bag", bag.substr(0, 4117 + 50));
  ExpectError(Q(no_index) + " --topic /points", 1,
              "ROS 1 bag '" + no_index +
                  "', record at byte 13: puts the index at byte 6221, beyond "
                  "the end of the 4167-byte file: the file is truncated");
  const std::string tail_cut = Write("tail_cut.bag", bag.substr(0, bag.size() - 10));
  ExpectError(Q(tail_cut) + " --topic /points", 1,
              "ROS 1 bag '" + tail_cut +
                  "', record at byte 6692: declares 24 bytes of data, but "
                  "only 14 follow");
  std::string liar = bag;
  const std::size_t size_at = liar.find("size=") + 5;
  liar[size_at] = static_cast<char>(liar[size_at] + 1);
  const std::string chunk_lie = Write("chunk_lie.bag", liar);
  ExpectError(Q(chunk_lie) + " --topic /points", 1,
              "ROS 1 bag '" + chunk_lie + "', chunk at byte 4117: holds");
  const std::string pcd = Write("cloud.xyz", "0 0 0\n1 1 1\n1 0 1\n");
  ExpectError(Q(pcd) + " --topic /points", 2,
              "--topic, --frame, --messages and --list-topics apply to recordings");
  const std::string junk = Write("junk.bag", "not a bag at all");
  ExpectError(Q(junk) + " --topic /points", 1,
              "recording '" + junk + "' is neither a ROS 1 bag nor a ROS 2 bag");
}

}  // namespace
}  // namespace foothold
