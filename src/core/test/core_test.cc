#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace foothold
