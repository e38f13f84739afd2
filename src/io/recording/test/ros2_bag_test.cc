// ROS 2 recordings, written by the tests' writers (testing/foothold_testing/recording_writers.h)
// and read back: MCAP (chunks none, lz4, zstd; several chunks; CDR of either endianness), the
// sqlite3 storage (a .db3 file, a rosbag2 folder with metadata.yaml), and files that lie.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "foothold/base/error.h"
#include "foothold/io/recording/recording.h"
#include "foothold/io/recording/recording_clouds.h"
#include "foothold_testing/recording_writers.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using testing::CloudMessageBytes;
using testing::McapChannel;
using testing::McapMessage;
using testing::TfMessageBytes;
using Kind = testing::MessageWriter::Kind;

constexpr std::int64_t kT0 = 1710000000LL * 1000000000LL;

const std::vector<McapChannel> kChannels{{1, "/lidar/points", "sensor_msgs/msg/PointCloud2"},
                                         {2, "/tf", "tf2_msgs/msg/TFMessage"},
                                         {3, "/tf_static", "tf2_msgs/msg/TFMessage"}};

std::vector<Eigen::Vector3d> Points(int k) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(0.5 * i, 0.25 * k, -1.0 + 0.125 * i);
  return p;
}

// Three chunks: static TF and cloud 0 (little-endian CDR); odom -> base at 0 and 20 ns and cloud
// 1 (big-endian CDR); cloud 2 at 20 ns.
std::vector<std::vector<McapMessage>> Chunks() {
  const Eigen::Isometry3d lidar(Eigen::Translation3d(0, 0, 1));
  const Eigen::Isometry3d at0 = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d at20(Eigen::Translation3d(2, 0, 0));
  return {{{3, kT0, TfMessageBytes(Kind::kCdrLittle, {{"base", "lidar", kT0, lidar}})},
           {2, kT0, TfMessageBytes(Kind::kCdrLittle, {{"odom", "base", kT0, at0}})},
           {1, kT0, CloudMessageBytes(Kind::kCdrLittle, Points(0), "lidar", kT0)}},
          {{2, kT0 + 20, TfMessageBytes(Kind::kCdrBig, {{"odom", "base", kT0 + 20, at20}})},
           {1, kT0 + 10, CloudMessageBytes(Kind::kCdrBig, Points(1), "/lidar", kT0 + 10)}},
          {{1, kT0 + 20, CloudMessageBytes(Kind::kCdrLittle, Points(2), "lidar", kT0 + 20)}}};
}

std::string Write(const std::string& name, const std::string& bytes) {
  const std::string path = testing::ScratchPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The clouds of the writer's recording at `path`, in odom: cloud k moved by (k, 0, 1).
void ExpectTheThreeClouds(const std::string& path) {
  RecordingCloudOptions o;
  o.topic = "/lidar/points";
  o.frame = "odom";
  const RecordingClouds c = ReadRecordingClouds(path, o);
  ASSERT_EQ(c.frames.size(), 3u);
  EXPECT_EQ(c.skipped_no_transform, 0u);
  EXPECT_EQ(c.tf_transforms, 3u);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(c.frames[k].points_C.size(), 8u);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p = c.frames[k].target_from_cloud * c.frames[k].points_C[i];
      EXPECT_TRUE(p.isApprox(Points(k)[i] + Eigen::Vector3d(k, 0, 1), 1e-12)) << k << " " << i;
    }
  }
}

TEST(Mcap, ReadsEveryCompressionAndSeveralChunks) {
  for (const std::string c : {"", "lz4", "zstd"}) {
    SCOPED_TRACE(c);
    const std::string path =
        Write("three" + c + ".mcap", testing::WriteMcap(kChannels, Chunks(), c));
    ASSERT_EQ(DetectRecordingFormat(path), RecordingFormat::kMcap);
    const Recording r = ReadRecording(path, {});
    EXPECT_EQ(r.chunks, 3u);
    ASSERT_EQ(r.topics.size(), 3u);
    EXPECT_EQ(r.FindTopic("/lidar/points")->messages, 3u);
    EXPECT_EQ(r.FindTopic("/tf")->messages, 2u);
    EXPECT_EQ(r.FindTopic("/tf")->encoding, MessageEncoding::kCdr);
    ExpectTheThreeClouds(path);
  }
}

std::string McapError(const std::string& bytes) {
  try {
    ReadMcapFromBuffer(bytes, "lie.mcap", {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

TEST(Mcap, RefusesEveryTruncation) {
  const std::string file = testing::WriteMcap(kChannels, Chunks(), "zstd");
  for (std::size_t n = 0; n < file.size(); n += 1 + n / 9) {
    EXPECT_NE(McapError(file.substr(0, n)).find("MCAP file 'lie.mcap'"), std::string::npos) << n;
  }
}

TEST(Mcap, RefusesLengthsSizesCrcsAndCountsThatLie) {
  const std::string file = testing::WriteMcap(kChannels, Chunks(), "lz4");
  // The first chunk record: opcode 6 after the 8-byte magic and the header record.
  const std::size_t chunk = 8 + 9 + (4 + 4) + (4 + 14);  // byte 43
  ASSERT_EQ(file[chunk], '\x06');
  std::string length = file;
  length[chunk + 5] = '\x7f';  // a length of about 2^39
  EXPECT_NE(McapError(length).find("record at byte 43 (opcode 6) declares"), std::string::npos)
      << McapError(length);
  std::string size = file;
  size[chunk + 9 + 16] = static_cast<char>(size[chunk + 9 + 16] + 1);  // uncompressed size
  EXPECT_NE(McapError(size).find("(a chunk): decompresses (lz4) to"), std::string::npos)
      << McapError(size);
  std::string zstd = testing::WriteMcap(kChannels, Chunks(), "zstd");
  zstd[chunk + 9 + 16] = static_cast<char>(zstd[chunk + 9 + 16] + 1);
  EXPECT_NE(McapError(zstd).find("(a chunk): declares"), std::string::npos) << McapError(zstd);
  EXPECT_NE(McapError(zstd).find("but its Zstandard frame holds"), std::string::npos);
  std::string huge = file;  // an LZ4 chunk declaring 512 MiB: refused before it is allocated
  huge[chunk + 9 + 16 + 3] = '\x20';
  EXPECT_NE(McapError(huge).find("of LZ4 can hold"), std::string::npos) << McapError(huge);
  const std::string plain = testing::WriteMcap(kChannels, Chunks(), "");
  std::string crc = plain;
  crc[chunk + 9 + 24] = static_cast<char>(crc[chunk + 9 + 24] ^ 1);
  EXPECT_NE(McapError(crc).find("is a chunk whose CRC does not match"), std::string::npos)
      << McapError(crc);
  // A Statistics record that counts one message more than the file holds.
  std::string stats = plain;
  const std::size_t at = stats.rfind(std::string("\x0b", 1) + testing::Raw(std::uint64_t{76}));
  ASSERT_NE(at, std::string::npos);
  stats[at + 9] = static_cast<char>(stats[at + 9] + 1);
  EXPECT_NE(McapError(stats).find("(statistics) declares 7 messages, the file holds 6"),
            std::string::npos)
      << McapError(stats);
}

TEST(Rosbag2Sqlite, ADb3FileAndAFolderReadAsTheMcapDoes) {
  std::vector<McapMessage> all;
  for (const auto& chunk : Chunks()) all.insert(all.end(), chunk.begin(), chunk.end());
  const std::string db3 = testing::ScratchPath("bag_0.db3");
  testing::WriteRosbag2Db3(db3, kChannels, all);
  EXPECT_EQ(DetectRecordingFormat(db3), RecordingFormat::kRosbag2Sqlite);
  ExpectTheThreeClouds(db3);
  // A folder of two files: the first two chunks in one, the third in the other.
  const std::string dir = testing::ScratchPath("rosbag2_folder");
  std::filesystem::create_directories(dir);
  std::vector<McapMessage> first(all.begin(), all.end() - 1), second(all.end() - 1, all.end());
  testing::WriteRosbag2Db3(dir + "/bag_0.db3", kChannels, first);
  testing::WriteRosbag2Db3(dir + "/bag_1.db3", kChannels, second);
  const std::map<std::string, int> counts{{"/lidar/points", 3}, {"/tf", 2}, {"/tf_static", 1}};
  Write("rosbag2_folder/metadata.yaml",
        testing::Rosbag2MetadataYaml("sqlite3", {"bag_0.db3", "bag_1.db3"}, kChannels, counts));
  EXPECT_EQ(DetectRecordingFormat(dir), RecordingFormat::kRosbag2Folder);
  ExpectTheThreeClouds(dir);
  const Recording r = ReadRecording(dir, {});
  EXPECT_EQ(r.format_name, "rosbag2 folder (sqlite3)");
  EXPECT_EQ(r.FindTopic("/lidar/points")->messages, 3u);
  // The metadata lies about a count.
  std::map<std::string, int> lie = counts;
  lie["/tf"] = 5;
  Write("rosbag2_folder/metadata.yaml",
        testing::Rosbag2MetadataYaml("sqlite3", {"bag_0.db3", "bag_1.db3"}, kChannels, lie));
  try {
    ReadRecording(dir, {});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "rosbag2 metadata '" + dir + "/metadata.yaml' declares 9 messages, its files hold 6");
  }
}

TEST(Rosbag2Folder, ReadsMcapStorage) {
  const std::string dir = testing::ScratchPath("rosbag2_mcap");
  std::filesystem::create_directories(dir);
  Write("rosbag2_mcap/bag_0.mcap", testing::WriteMcap(kChannels, Chunks(), "zstd"));
  Write("rosbag2_mcap/metadata.yaml",
        testing::Rosbag2MetadataYaml("mcap", {"bag_0.mcap"}, kChannels,
                                     {{"/lidar/points", 3}, {"/tf", 2}, {"/tf_static", 1}}));
  ExpectTheThreeClouds(dir);
}

TEST(Rosbag2Sqlite, RefusesOtherFilesAndBadTables) {
  EXPECT_THROW(ReadRosbag2SqliteFromBuffer("SQLite format 3", "x.db3", {}), InputError);
  const std::string db3 = testing::ScratchPath("bad_topic.db3");
  testing::WriteRosbag2Db3(db3, {kChannels[0]}, {{9, kT0, "x"}});
  try {
    ReadRecording(db3, {});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "rosbag2 sqlite3 file '" + db3 +
                                         "', message row 1: names topic id 9, not in the topics "
                                         "table");
  }
}

TEST(Rosbag2Metadata, RefusesWhatItCannotRead) {
  const auto error = [](const std::string& text) {
    try {
      ParseRosbag2Metadata(text, "m.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  EXPECT_NE(error("a: [").find("rosbag2 metadata 'm.yaml' is not a valid"), std::string::npos);
  EXPECT_NE(error("x: 1").find("has no map 'rosbag2_bagfile_information'"), std::string::npos);
  const std::string good = testing::Rosbag2MetadataYaml("sqlite3", {"a.db3"}, kChannels, {});
  EXPECT_EQ(ParseRosbag2Metadata(good, "m.yaml").files, std::vector<std::string>{"a.db3"});
  std::string zstd = good;
  zstd.replace(zstd.find("compression_format: ''"), 22, "compression_format: zstd");
  EXPECT_NE(error(zstd).find("files compressed whole ('zstd') are not read"), std::string::npos);
  std::string other = good;
  other.replace(other.find("sqlite3"), 7, "rosbag_v2");
  EXPECT_NE(error(other).find("storage_identifier 'rosbag_v2' is neither"), std::string::npos);
}

}  // namespace
}  // namespace foothold

namespace foothold {
namespace {

// The seeds of the recording fuzz targets (fuzz/make_recording_seeds.cc) are valid inputs, so
// the fuzzers start from files that reach past the readers' first checks.
TEST(FuzzSeeds, EveryRecordingSeedReads) {
  const std::string corpus = std::string(FOOTHOLD_SOURCE_DIR) + "/fuzz/corpus/";
  RecordingReadOptions keep;
  keep.keep_all = true;
  std::size_t seeds = 0;
  for (const char* target : {"ros1_bag", "mcap", "rosbag2_sqlite"}) {
    for (const auto& f : std::filesystem::directory_iterator(corpus + target)) {
      std::ifstream in(f.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      const std::string name = f.path().string();
      const Recording r =
          std::string(target) == "ros1_bag" ? ReadRos1BagFromBuffer(bytes, name, keep)
          : std::string(target) == "mcap"   ? ReadMcapFromBuffer(bytes, name, keep)
                                            : ReadRosbag2SqliteFromBuffer(bytes, name, keep);
      EXPECT_GE(r.messages.size(), 4u) << name;
      RecordingCloudOptions o;
      o.topic = "/points";
      o.frame = "odom";
      EXPECT_EQ(CloudsFromRecording(r, o).frames.size(), 2u) << name;
      ++seeds;
    }
  }
  EXPECT_EQ(seeds, 7u);
  for (const auto& f : std::filesystem::directory_iterator(corpus + "rosbag2_metadata")) {
    std::ifstream in(f.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(ParseRosbag2Metadata(text, f.path().string())) << f.path();
  }
}

}  // namespace
}  // namespace foothold
