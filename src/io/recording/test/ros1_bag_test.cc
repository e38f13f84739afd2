// The ROS 1 bag reader, the PointCloud2 and TF decoders (ROS 1 and CDR) and the transform tree:
// bags written by the tests' writer (testing/foothold_testing/recording_writers.h) with known
// content, bags that lie, and the three real recordings of the test data (exact counts from an
// independent parser, scripts/ros1_bag_census.py).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "foothold/base/error.h"
#include "foothold/io/recording/recording.h"
#include "foothold/io/recording/recording_clouds.h"
#include "foothold/io/recording/ros_messages.h"
#include "foothold/io/recording/tf_buffer.h"
#include "foothold_testing/recording_writers.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using testing::BagConnection;
using testing::BagMessage;
using testing::CloudLayout;
using testing::CloudMessageBytes;
using testing::MessageWriter;
using testing::TfEdge;
using testing::TfMessageBytes;
using testing::WriteRos1Bag;
using Kind = MessageWriter::Kind;

constexpr std::int64_t kT0 = 1700000000LL * 1000000000LL;

std::vector<Eigen::Vector3d> SomePoints(int n, double offset = 0.0) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(0.25 * i + offset, -0.5 * i, 0.125 * (i % 3));
  return p;
}

std::string WriteFile(const std::string& name, const std::string& bytes) {
  const std::string path = testing::ScratchPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// A bag with a cloud topic (3 messages) and /tf, in `compression`.
std::string CloudBag(const std::string& compression) {
  const std::vector<BagConnection> conns{{0, "/points", "sensor_msgs/PointCloud2"},
                                         {1, "/tf", "tf2_msgs/TFMessage"}};
  std::vector<std::vector<BagMessage>> chunks(2);
  for (int k = 0; k < 3; ++k) {
    chunks[k == 0 ? 0 : 1].push_back(
        {0, kT0 + k, CloudMessageBytes(Kind::kRos1, SomePoints(4, k), "/lidar", kT0 + k)});
  }
  const Eigen::Isometry3d X(Eigen::Translation3d(1, 2, 3));
  chunks[1].push_back({1, kT0, TfMessageBytes(Kind::kRos1, {{"odom", "lidar", kT0, X}})});
  return WriteRos1Bag(conns, chunks, compression);
}

Recording ReadAll(const std::string& bytes, const std::string& name = "test.bag") {
  RecordingReadOptions keep;
  keep.keep_all = true;
  return ReadRos1BagFromBuffer(bytes, name, keep);
}

TEST(Ros1Bag, ReadsEveryCompressionAlike) {
  for (const std::string c : {"none", "bz2", "lz4"}) {
    SCOPED_TRACE(c);
    const Recording r = ReadAll(CloudBag(c));
    ASSERT_EQ(r.topics.size(), 2u);
    EXPECT_EQ(r.topics[0].name, "/points");
    EXPECT_EQ(r.topics[0].messages, 3u);
    EXPECT_EQ(r.topics[1].messages, 1u);
    EXPECT_EQ(r.chunks, 2u);
    ASSERT_EQ(r.messages.size(), 4u);
    const CloudMessage cloud = DecodePointCloud2(r.messages[2].data, MessageEncoding::kRos1, "m");
    EXPECT_EQ(cloud.stamp_ns, kT0 + 2);
    EXPECT_EQ(cloud.points, SomePoints(4, 2));
    EXPECT_EQ(r.messages[2].index, 2u);
    EXPECT_EQ(r.messages[2].log_time_ns, kT0 + 2);
  }
}

TEST(Ros1Bag, KeepsOnlyTheTopicsAskedForButCountsAll) {
  RecordingReadOptions keep;
  keep.keep_topics = {"/tf"};
  const Recording r = ReadRos1BagFromBuffer(CloudBag("lz4"), "x.bag", keep);
  EXPECT_EQ(r.topics[0].messages, 3u);
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_EQ(r.topics[r.messages[0].topic].name, "/tf");
}

// Every prefix of a bag is refused with the file's name, never read as a shorter bag.
TEST(Ros1Bag, RefusesEveryTruncation) {
  const std::string bag = CloudBag("bz2");
  for (std::size_t n = 0; n < bag.size(); n += 1 + n / 7) {
    SCOPED_TRACE(n);
    try {
      ReadAll(bag.substr(0, n), "cut.bag");
      ADD_FAILURE() << "read a bag cut to " << n << " bytes";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'cut.bag'"), std::string::npos) << e.what();
    }
  }
}

// The byte offset of the first occurrence of `needle` after `from`.
std::size_t Find(const std::string& s, const std::string& needle, std::size_t from = 0) {
  const std::size_t at = s.find(needle, from);
  EXPECT_NE(at, std::string::npos) << needle;
  return at;
}

void Poke32(std::string& s, std::size_t at, std::uint32_t v) {
  std::memcpy(&s[at], &v, 4);
}

std::string ErrorOf(const std::string& bytes) {
  try {
    ReadAll(bytes, "lie.bag");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

TEST(Ros1Bag, RefusesARecordThatLiesAboutItsLength) {
  std::string bag = CloudBag("none");
  // The data length of the first message record inside the first chunk: after its header.
  const std::size_t op = Find(bag, std::string("op=\x02", 4));
  const std::size_t time = Find(bag, "time=", op);
  const std::size_t data_len_at = time + 5 + 8;  // the time field is the header's last
  Poke32(bag, data_len_at, 1u << 30);
  const std::string e = ErrorOf(bag);
  EXPECT_NE(e.find("ROS 1 bag 'lie.bag', chunk at byte 4117"), std::string::npos) << e;
  EXPECT_NE(e.find(", record at byte 161: declares 1073741824 bytes of data, but only 176 "
                   "follow (cut short, or a length that lies)"),
            std::string::npos)
      << e;
}

TEST(Ros1Bag, RefusesAChunkThatLiesAboutItsSize) {
  for (const std::string c : {"none", "bz2", "lz4"}) {
    std::string bag = CloudBag(c);
    const std::size_t size = Find(bag, "size=") + 5;
    std::uint32_t v;
    std::memcpy(&v, &bag[size], 4);
    Poke32(bag, size, v + 1);
    const std::string e = ErrorOf(bag);
    EXPECT_NE(e.find("chunk at byte 4117"), std::string::npos) << e;
    EXPECT_NE(e.find("not the declared " + std::to_string(v + 1) + " bytes"), std::string::npos)
        << c << ": " << e;
  }
}

TEST(Ros1Bag, RefusesAnIndexThatDisagreesWithItsChunk) {
  std::string bag = CloudBag("none");
  const std::size_t count = Find(bag, "count=", Find(bag, std::string("op=\x04", 4))) + 6;
  Poke32(bag, count, 2);
  EXPECT_EQ(ErrorOf(bag),
            "ROS 1 bag 'lie.bag', record at byte 4549: is index data of 2 messages in 12 bytes (12 "
            "a message)");
  std::string header = CloudBag("none");
  Poke32(header, Find(header, "chunk_count=") + 12, 3);
  EXPECT_NE(ErrorOf(header).find("the bag header declares 3 chunks, the file holds 2"),
            std::string::npos)
      << ErrorOf(header);
}

TEST(Ros1Bag, RefusesOtherFilesAndVersions) {
  EXPECT_NE(ErrorOf("#ROSBAG V1.2\n....").find("another bag format version"), std::string::npos);
  EXPECT_NE(ErrorOf("PCD").find("does not start with '#ROSBAG V2.0'"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("does not start"), std::string::npos);
}

// --- PointCloud2 -----------------------------------------------------------------------------

TEST(PointCloud2, ReadsAnyLayoutInBothEncodings) {
  const std::vector<Eigen::Vector3d> points = SomePoints(6);
  CloudLayout l;
  l.datatype = 8;
  l.offsets[0] = 17;  // unaligned, in any order
  l.offsets[1] = 1;
  l.offsets[2] = 9;
  l.point_step = 27;
  l.row_padding = 5;
  l.height = 2;
  for (const bool big : {false, true}) {
    l.big_endian = big;
    for (const Kind kind : {Kind::kRos1, Kind::kCdrLittle, Kind::kCdrBig}) {
      const MessageEncoding enc =
          kind == Kind::kRos1 ? MessageEncoding::kRos1 : MessageEncoding::kCdr;
      const CloudMessage c =
          DecodePointCloud2(CloudMessageBytes(kind, points, "/cam", kT0 + 5, l), enc, "m");
      EXPECT_EQ(c.points, points);
      EXPECT_EQ(c.frame_id, "/cam");
      EXPECT_EQ(c.stamp_ns, kT0 + 5);
      EXPECT_EQ(c.width, 3u);
      EXPECT_EQ(c.height, 2u);
    }
  }
}

TEST(PointCloud2, CountsNonFinitePointsAndKeepsTheRest) {
  std::vector<Eigen::Vector3d> points = SomePoints(5);
  points[1].y() = std::numeric_limits<double>::quiet_NaN();
  points[3].z() = std::numeric_limits<double>::infinity();
  const CloudMessage c = DecodePointCloud2(CloudMessageBytes(Kind::kRos1, points, "f", kT0),
                                           MessageEncoding::kRos1, "m");
  EXPECT_EQ(c.nonfinite, 2u);
  EXPECT_EQ(c.points_total(), 5u);
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[1], SomePoints(5)[2].cast<float>().cast<double>());
}

std::string CloudError(const CloudLayout& l, Kind kind = Kind::kRos1) {
  try {
    DecodePointCloud2(CloudMessageBytes(kind, SomePoints(4), "f", kT0, l),
                      kind == Kind::kRos1 ? MessageEncoding::kRos1 : MessageEncoding::kCdr,
                      "recording 'r.bag', topic '/p', message 3");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

TEST(PointCloud2, RefusesMissingFieldsAndLyingSteps) {
  CloudLayout no_z;
  no_z.with_z = false;
  EXPECT_EQ(CloudError(no_z),
            "recording 'r.bag', topic '/p', message 3: the PointCloud2 has no field 'z'");
  CloudLayout beyond;
  beyond.offsets[2] = 14;  // ends at 18 > 16
  EXPECT_EQ(CloudError(beyond),
            "recording 'r.bag', topic '/p', message 3: the PointCloud2 field 'z' at offset 14 "
            "ends at byte 18, beyond its point_step of 16");
  CloudLayout short_data;
  short_data.data_bytes_delta = -1;
  EXPECT_NE(CloudError(short_data)
                .find("holds 63 bytes of data, fewer than its 4 x 1 points of "
                      "point_step 16 (row_step 64) need: 64"),
            std::string::npos)
      << CloudError(short_data);
  CloudLayout ints;
  ints.datatype = 6;
  EXPECT_NE(CloudError(ints).find("field 'x' has datatype 6"), std::string::npos);
}

TEST(PointCloud2, NoColumnsIsNoPointsWhateverTheRows) {
  CloudLayout l;
  l.height = 4000000000u;  // rows of zero points: no data needed, none walked
  for (const Kind kind : {Kind::kRos1, Kind::kCdrLittle}) {
    const CloudMessage c = DecodePointCloud2(
        CloudMessageBytes(kind, {}, "f", kT0, l),
        kind == Kind::kRos1 ? MessageEncoding::kRos1 : MessageEncoding::kCdr, "m");
    EXPECT_EQ(c.width, 0u);
    EXPECT_EQ(c.height, 4000000000u);
    EXPECT_EQ(c.points_total(), 0u);
  }
}

TEST(PointCloud2, RefusesCutAndPaddedMessages) {
  const std::string m = CloudMessageBytes(Kind::kRos1, SomePoints(3), "f", kT0);
  EXPECT_THROW(DecodePointCloud2(m.substr(0, m.size() - 1), MessageEncoding::kRos1, "m"),
               InputError);
  EXPECT_THROW(DecodePointCloud2(m + "x", MessageEncoding::kRos1, "m"), InputError);
  const std::string cdr = CloudMessageBytes(Kind::kCdrLittle, SomePoints(3), "f", kT0);
  EXPECT_NO_THROW(DecodePointCloud2(cdr + std::string(3, '\0'), MessageEncoding::kCdr, "m"));
  EXPECT_THROW(DecodePointCloud2(cdr + std::string(4, '\0'), MessageEncoding::kCdr, "m"),
               InputError);
  EXPECT_THROW(DecodePointCloud2(std::string("\x00\x02\x00\x00", 4) + cdr.substr(4),
                                 MessageEncoding::kCdr, "m"),
               InputError);
}

// --- TF ----------------------------------------------------------------------------------------

Eigen::Isometry3d Pose(double x, double yaw_deg) {
  return Eigen::Translation3d(x, 0, 0) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ());
}

TEST(TfMessage, DecodesBothEncodingsAndDropsTheLeadingSlash) {
  const std::vector<TfEdge> edges{{"/map", "odom", kT0, Pose(1, 30)},
                                  {"odom", "/base", kT0 + 1, Pose(-2, -90)}};
  for (const Kind kind : {Kind::kRos1, Kind::kCdrLittle, Kind::kCdrBig}) {
    const auto t =
        DecodeTfMessage(TfMessageBytes(kind, edges),
                        kind == Kind::kRos1 ? MessageEncoding::kRos1 : MessageEncoding::kCdr, "m");
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0].parent, "map");
    EXPECT_EQ(t[1].child, "base");
    EXPECT_EQ(t[1].stamp_ns, kT0 + 1);
    EXPECT_TRUE(t[0].parent_from_child.isApprox(Pose(1, 30), 1e-15));
  }
}

TEST(TfBuffer, InterpolatesComposesAndRefusesToExtrapolate) {
  TfBuffer tf;
  tf.Add({"map", "odom", kT0, Pose(0, 0)}, false, "m");
  tf.Add({"map", "odom", kT0 + 2000, Pose(2, 90)}, false, "m");
  tf.Add({"odom", "cam", 0, Pose(0.5, 0)}, true, "m");  // static: every time
  const TfLookup mid = tf.Lookup("/map", "cam", kT0 + 1000);
  ASSERT_TRUE(mid.ok()) << mid.problem;
  const Eigen::Isometry3d expected = Pose(1, 45) * Pose(0.5, 0);
  EXPECT_TRUE(mid.target_from_source.isApprox(expected, 1e-12));
  const TfLookup back = tf.Lookup("cam", "map", kT0 + 1000);
  EXPECT_TRUE((back.target_from_source * mid.target_from_source)
                  .isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  const TfLookup late = tf.Lookup("map", "cam", kT0 + 2001);
  EXPECT_EQ(late.status, TfLookup::Status::kOutOfRange);
  EXPECT_NE(late.problem.find("the transform map -> odom is known from 1700000000.000000000 s to "
                              "1700000000.000002000 s (2 samples), not at 1700000000.000002001 s"),
            std::string::npos)
      << late.problem;
  tf.Add({"world", "robot", kT0, Pose(0, 0)}, true, "m");
  const TfLookup apart = tf.Lookup("map", "robot", kT0);
  EXPECT_EQ(apart.status, TfLookup::Status::kNotConnected);
  EXPECT_EQ(
      apart.problem,
      "TF never connects them: 'robot' lies in the tree of 'world', 'map' in the tree of 'map'");
  EXPECT_EQ(tf.Lookup("map", "nowhere", kT0).status, TfLookup::Status::kUnknownFrame);
  EXPECT_THROW(tf.Add({"world", "odom", kT0, Pose(0, 0)}, false, "m"), InputError);  // 2nd parent
  EXPECT_THROW(tf.Add({"cam", "map", kT0, Pose(0, 0)}, false, "m"), InputError);     // a cycle
}

// --- Clouds of a topic placed through TF ---------------------------------------------------------

TEST(RecordingClouds, PlacesEveryCloudThroughTfAndReportsTheUnplaceable) {
  const std::vector<BagConnection> conns{{0, "/points", "sensor_msgs/PointCloud2"},
                                         {1, "/tf", "tf2_msgs/TFMessage"},
                                         {2, "/tf_static", "tf2_msgs/TFMessage"}};
  std::vector<BagMessage> msgs;
  msgs.push_back({2, kT0, TfMessageBytes(Kind::kRos1, {{"base", "/lidar", kT0, Pose(0, 90)}})});
  msgs.push_back(
      {1, kT0 + 10, TfMessageBytes(Kind::kRos1, {{"odom", "base", kT0 + 10, Pose(0, 0)}})});
  msgs.push_back(
      {1, kT0 + 30, TfMessageBytes(Kind::kRos1, {{"odom", "base", kT0 + 30, Pose(2, 0)}})});
  for (int k = 0; k < 4; ++k) {  // stamps 0 (before TF), 10, 20, 30
    msgs.push_back(
        {0, kT0 + 10 * k,
         CloudMessageBytes(Kind::kRos1, {Eigen::Vector3d(1, 0, 0)}, "lidar", kT0 + 10 * k)});
  }
  const std::string path = WriteFile("placed.bag", WriteRos1Bag(conns, {msgs}, "lz4"));
  RecordingCloudOptions o;
  o.topic = "/points";
  o.frame = "/odom";
  const RecordingClouds c = ReadRecordingClouds(path, o);
  EXPECT_EQ(c.frame, "odom");
  EXPECT_EQ(c.topic_messages, 4u);
  EXPECT_EQ(c.selected, 4u);
  ASSERT_EQ(c.frames.size(), 3u);
  EXPECT_EQ(c.skipped_no_transform, 1u);
  EXPECT_EQ(c.first_skipped, 0u);
  const auto points = c.PointsInFrame();
  ASSERT_EQ(points.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(points[k].isApprox(Eigen::Vector3d(k, 1, 0), 1e-12)) << k;
  o.messages = ParseMessageSelection("2:3");
  EXPECT_EQ(ReadRecordingClouds(path, o).frames.size(), 2u);
  o.messages = ParseMessageSelection("0");
  try {
    ReadRecordingClouds(path, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("recording '" + path +
                                   "', topic '/points': none of the 1 messages selected "
                                   "could be placed; message 0: cannot transform its frame "
                                   "'lidar' into the frame 'odom': the transform odom -> base"),
        std::string::npos)
        << e.what();
  }
  o.messages = ParseMessageSelection("4");
  EXPECT_THROW(ReadRecordingClouds(path, o), UsageError);
  o.messages = {};
  o.frame = "elsewhere";
  try {
    ReadRecordingClouds(path, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("topic '/points', message 0: cannot transform its frame "
                                         "'lidar' into the frame 'elsewhere': TF never names the "
                                         "frame 'elsewhere'"),
              std::string::npos)
        << e.what();
  }
  o.topic = "/nope";
  try {
    ReadRecordingClouds(path, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "recording '" + path +
                  "' has no topic '/nope'; its topics: /tf_static "
                  "(tf2_msgs/TFMessage, 1 message), /tf (tf2_msgs/TFMessage, 2 messages), /points "
                  "(sensor_msgs/PointCloud2, 4 messages)");
  }
}

TEST(MessageSelection, ParsesEveryFormAndRefusesTheRest) {
  EXPECT_FALSE(ParseMessageSelection("all").last.has_value());
  EXPECT_EQ(ParseMessageSelection("first").last, 0u);
  EXPECT_TRUE(ParseMessageSelection("last").last_only);
  EXPECT_EQ(ParseMessageSelection("7").first, 7u);
  EXPECT_EQ(ParseMessageSelection("7").last, 7u);
  EXPECT_EQ(ParseMessageSelection("2:9").last, 9u);
  EXPECT_FALSE(ParseMessageSelection("2:").last.has_value());
  for (const char* bad : {"", "-1", "3:2", "a", "1:x", ":4", "1e3"}) {
    EXPECT_THROW(ParseMessageSelection(bad), UsageError) << bad;
  }
}

// --- The real recordings ----------------------------------------------------------------------

const std::string kRosbagDir = std::string(FOOTHOLD_SHARED_DATA_DIR) + "/rosbag/";

Recording ReadReal(const std::string& name) {
  const std::string path = kRosbagDir + name;
  if (!std::filesystem::exists(path)) return {};
  RecordingReadOptions keep;
  keep.keep_all = true;
  return ReadRecording(path, keep);
}

std::size_t PointsOn(const Recording& r, const std::string& topic, std::size_t* nonfinite) {
  std::size_t n = 0;
  *nonfinite = 0;
  for (const RecordedMessage& m : r.messages) {
    if (r.topics[m.topic].name != topic) continue;
    const CloudMessage c = DecodePointCloud2(m.data, MessageEncoding::kRos1, topic);
    n += c.points_total();
    *nonfinite += c.nonfinite;
  }
  return n;
}

// Exact counts from scripts/ros1_bag_census.py (its own parser, Python's bz2 and the lz4 tool).
TEST(RealRos1Bags, LuminarLz4) {
  const Recording r = ReadReal("embag_luminar_lz4.bag");
  if (r.topics.empty()) GTEST_SKIP() << "no " << kRosbagDir;
  EXPECT_EQ(r.TopicList(),
            "/luminar_pointcloud (sensor_msgs/PointCloud2, 5 messages), /base_scan "
            "(sensor_msgs/LaserScan, 5 messages), /base_pose_ground_truth (nav_msgs/Odometry, 5 "
            "messages)");
  EXPECT_EQ(r.chunks, 6u);
  std::size_t nonfinite = 0;
  EXPECT_EQ(PointsOn(r, "/luminar_pointcloud", &nonfinite), 180822u);
  EXPECT_EQ(nonfinite, 0u);
}

TEST(RealRos1Bags, JskWatercanUncompressedWithOldAndNewTf) {
  const Recording r = ReadReal("jsk_watercan_humanoid.bag");
  if (r.topics.empty()) GTEST_SKIP() << "no " << kRosbagDir;
  EXPECT_EQ(r.chunks, 5u);
  const RecordingTopic* tf = r.FindTopic("/tf");
  ASSERT_NE(tf, nullptr);
  EXPECT_EQ(tf->messages, 3532u);  // 3,199 tf2_msgs/TFMessage and 333 tf/tfMessage
  EXPECT_EQ(tf->types.size(), 2u);
  std::size_t by_type[2] = {0, 0};
  for (const RecordedMessage& m : r.messages) {
    if (&r.topics[m.topic] == tf) ++by_type[m.type];
  }
  EXPECT_EQ(by_type[tf->types[0] == "tf2_msgs/TFMessage" ? 0 : 1], 3199u);
  EXPECT_EQ(by_type[tf->types[0] == "tf2_msgs/TFMessage" ? 1 : 0], 333u);
  std::size_t nonfinite = 0;
  EXPECT_EQ(PointsOn(r, "/euclidean_cluster_indices_decomposer/output00", &nonfinite), 13966u);
  EXPECT_EQ(nonfinite, 0u);
  EXPECT_EQ(r.FindTopic("/euclidean_cluster_indices_decomposer/output00")->messages, 1u);
}

// The humanoid's tree joins frames written with and without a leading slash ('/motor' is a child
// of '/left_camera_optical_frame', itself a child of 'left_camera_frame') and transforms of both
// message types (map -> biped_odom_particle -> odom_init is old tf, odom_init -> odom -> BODY new).
TEST(RealRos1Bags, JskTfTreeJoinsSlashesAndBothMessageTypes) {
  const Recording r = ReadReal("jsk_watercan_humanoid.bag");
  if (r.topics.empty()) GTEST_SKIP() << "no " << kRosbagDir;
  TfBuffer tf;
  std::size_t transforms = 0;
  for (const RecordedMessage& m : r.messages) {
    if (r.topics[m.topic].name != "/tf") continue;
    for (const auto& t : DecodeTfMessage(m.data, MessageEncoding::kRos1, "tf")) {
      tf.Add(t, false, "tf");
      ++transforms;
    }
  }
  EXPECT_EQ(transforms, tf.transforms());
  const std::int64_t t = 1527240260LL * 1000000000LL;
  const TfLookup down = tf.Lookup("map", "hokuyo_link", t);
  ASSERT_TRUE(down.ok()) << down.problem;
  const TfLookup up = tf.Lookup("/hokuyo_link", "/map", t);
  ASSERT_TRUE(up.ok()) << up.problem;
  EXPECT_TRUE((up.target_from_source * down.target_from_source)
                  .isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  EXPECT_TRUE(tf.HasFrame("left_camera_optical_frame"));
  EXPECT_FALSE(tf.HasFrame("/left_camera_optical_frame"));
}

TEST(RealRos1Bags, SickBz2) {
  const Recording r = ReadReal("sick_lms1xxx_radar_bz2.bag");
  if (r.topics.empty()) GTEST_SKIP() << "no " << kRosbagDir;
  EXPECT_EQ(r.topics.size(), 12u);
  EXPECT_EQ(r.chunks, 2u);
  const std::pair<const char*, std::size_t> counts[] = {{"/cloud", 89},
                                                        {"/cloud_radar_rawtarget", 139},
                                                        {"/cloud_radar_track", 108},
                                                        {"/diagnostics", 3},
                                                        {"/radar", 34},
                                                        {"/rosout", 35},
                                                        {"/sick_lms_1xx/scan", 89},
                                                        {"/tf", 17}};
  for (const auto& [topic, n] : counts) {
    ASSERT_NE(r.FindTopic(topic), nullptr) << topic;
    EXPECT_EQ(r.FindTopic(topic)->messages, n) << topic;
  }
  std::size_t nonfinite = 0;
  EXPECT_EQ(PointsOn(r, "/cloud", &nonfinite), 48149u);  // 89 scans of 541
  EXPECT_EQ(PointsOn(r, "/cloud_radar_rawtarget", &nonfinite), 1077u);
  EXPECT_EQ(PointsOn(r, "/cloud_radar_track", &nonfinite), 648u);
}

}  // namespace
}  // namespace foothold
