#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/core/leg.h"
#include "foothold/core/parse.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

TEST(Leg, NamesRoundTrip) {
  for (Leg leg : kAllLegs) EXPECT_EQ(ParseLeg(LegName(leg)), leg);
  EXPECT_EQ(ParseLeg("rb"), Leg::kRB);
  EXPECT_FALSE(ParseLeg("XX").has_value());
  EXPECT_THROW(ParseLegOrThrow("XX", "--leg"), InputError);
  EXPECT_TRUE(IsFront(Leg::kRF));
  EXPECT_FALSE(IsFront(Leg::kLB));
  EXPECT_TRUE(IsLeft(Leg::kLB));
}

TEST(Parse, Numbers) {
  const auto v = ParseNumberList("1.5,1.43", 2, "--center");
  EXPECT_DOUBLE_EQ(v[0], 1.5);
  EXPECT_DOUBLE_EQ(v[1], 1.43);
  EXPECT_DOUBLE_EQ(ParseNumber("-3e-2", "--x"), -0.03);
  EXPECT_THROW(ParseNumber("abc", "--x"), InputError);
  EXPECT_THROW(ParseNumber("1.5x", "--x"), InputError);
  EXPECT_THROW(ParseNumber("nan", "--x"), InputError);
  EXPECT_THROW(ParseNumberList("1,2,3", 2, "--center"), InputError);
  try {
    ParseNumberList("1,a", 2, "--center");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--center"), std::string::npos);
  }
}

TEST(FileUtil, AtomicWriteLeavesNothingOnFailure) {
  const auto dir = ::foothold::testing::ScratchDir() / "atomic_write";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  std::filesystem::remove(path);
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw InputError("boom");
                                   }),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ADD_FAILURE() << "left behind " << entry.path();
  }
  WriteFileAtomically(path, [](std::ostream& out) { out << "whole"; });
  EXPECT_EQ(ReadWholeFile(path, "test file"), "whole");
  EXPECT_THROW(ReadWholeFile(dir.string(), "test file"), InputError);
  EXPECT_THROW(ReadWholeFile((dir / "missing").string(), "test file"), InputError);
  EXPECT_EQ(LowerExtension("a/B.PCD"), ".pcd");
  std::filesystem::remove_all(dir);
}

TEST(FileUtil, ShortReadIsAnErrorWithTheByteCounts) {
  // A stream that ends early stands for a read cut short (memory pressure, a file truncated while
  // read): never a shorter result.
  std::istringstream short_stream(std::string(10, 'x'));
  try {
    ReadExactly(short_stream, 16, "cloud.pcd", "point cloud");
    FAIL() << "short read accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "point cloud 'cloud.pcd' could not be read completely: got 10 of its 16 bytes");
  }
  std::istringstream long_stream(std::string(20, 'x'));
  try {
    ReadExactly(long_stream, 16, "cloud.pcd", "point cloud");
    FAIL() << "a grown file accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds more than the 16 bytes"), std::string::npos)
        << e.what();
  }
  std::istringstream exact(std::string("abcdef"));
  EXPECT_EQ(ReadExactly(exact, 6, "f", "file"), "abcdef");
}

TEST(FileUtil, FileLargerThanTheLimitIsRejectedBeforeReading) {
  EXPECT_EQ(kMaxReadFileBytes, 4294967296u);
  const std::string path = ::foothold::testing::ScratchPath("ten_bytes.txt");
  WriteFileAtomically(path, [](std::ostream& out) { out << "0123456789"; });
  EXPECT_EQ(ReadWholeFile(path, "test file", 10), "0123456789");
  try {
    ReadWholeFile(path, "test file", 9);
    FAIL() << "file over the limit read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "test file '" + path +
                                         "' has 10 bytes, more than the 9 bytes foothold reads; "
                                         "split or crop it");
  }
}

TEST(FileUtil, RequireDistinctPathsSeesThroughLinks) {
  namespace fs = std::filesystem;
  const fs::path dir = ::foothold::testing::ScratchDir() / "distinct";
  fs::create_directories(dir);
  const std::string input = (dir / "in.pcd").string();
  WriteFileAtomically(input, [](std::ostream& out) { out << "x"; });
  const std::string symlink = (dir / "sym.pcd").string();
  const std::string hardlink = (dir / "hard.pcd").string();
  fs::create_symlink(input, symlink);
  fs::create_hard_link(input, hardlink);
  const std::string other = (dir / "other.map").string();
  int rejected = 0;
  for (const std::string& same : {input, symlink, hardlink, (dir / "." / "in.pcd").string()}) {
    try {
      RequireDistinctPaths(same, "-o", input, "CLOUD");
      ADD_FAILURE() << same << " accepted";
    } catch (const InputError& e) {
      ++rejected;
      EXPECT_EQ(std::string(e.what()),
                "-o '" + same + "' is the same file as CLOUD '" + input +
                    "'; writing it would destroy the input, so choose another output path");
    }
  }
  EXPECT_EQ(rejected, 4);
  EXPECT_NO_THROW(RequireDistinctPaths(other, "-o", input, "CLOUD"));  // does not exist yet
  WriteFileAtomically(other, [](std::ostream& out) { out << "y"; });
  EXPECT_NO_THROW(RequireDistinctPaths(other, "-o", input, "CLOUD"));  // another file
  EXPECT_NO_THROW(RequireDistinctPaths(other, "-o", (dir / "missing").string(), "CLOUD"));
}

}  // namespace
}  // namespace foothold
