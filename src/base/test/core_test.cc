#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/leg.h"
#include "foothold/base/option_check.h"
#include "foothold/base/parse.h"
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

TEST(PerLeg, IndexedByLegInKAllLegsOrder) {
  PerLeg<int> counts{10, 20, 30, 40};
  EXPECT_EQ(counts[Leg::kLF], 10);
  EXPECT_EQ(counts[Leg::kRF], 20);
  EXPECT_EQ(counts[Leg::kLB], 30);
  EXPECT_EQ(counts[Leg::kRB], 40);
  ++counts[Leg::kLB];
  EXPECT_EQ(counts[Leg::kLB], 31);
  EXPECT_EQ(counts.values(), (std::array<int, 4>{10, 20, 31, 40}));
  const PerLeg<int>& read_only = counts;
  EXPECT_EQ(read_only[Leg::kRB], 40);
  EXPECT_EQ(PerLeg<int>::size(), 4u);
}

TEST(PerLeg, IteratesInKAllLegsOrder) {
  PerLeg<std::string> names;
  for (const Leg leg : kAllLegs) names[leg] = std::string(LegName(leg));
  std::vector<std::string> seen;
  for (const std::string& name : names) seen.push_back(name);
  EXPECT_EQ(seen, (std::vector<std::string>{"LF", "RF", "LB", "RB"}));
  for (std::string& name : names) name += "!";
  EXPECT_EQ(names[Leg::kRF], "RF!");
}

TEST(PerLeg, ConstructionAndEquality) {
  EXPECT_EQ(PerLeg<int>{}, (PerLeg<int>{0, 0, 0, 0}));  // value-initialised
  EXPECT_EQ(PerLeg<bool>{}[Leg::kRB], false);
  EXPECT_EQ(PerLeg<double>(2.5), (PerLeg<double>{2.5, 2.5, 2.5, 2.5}));
  const std::array<int, 4> array{4, 3, 2, 1};
  const PerLeg<int> from_array = array;
  EXPECT_EQ(from_array[Leg::kLF], 4);
  EXPECT_EQ(from_array[Leg::kRB], 1);
  EXPECT_NE(from_array, (PerLeg<int>{4, 3, 2, 0}));
  constexpr PerLeg<int> kConstant{1, 2, 3, 4};
  static_assert(kConstant[Leg::kLB] == 3, "constexpr indexing");
  static_assert(*kConstant.begin() == 1 && kConstant.end() - kConstant.begin() == 4,
                "constexpr iteration");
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
    EXPECT_EQ(std::string(e.what()),
              "test file '" + path + "' has 10 bytes, more than the limit of 9 bytes");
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

// The message of the UsageError `f` throws; fails the test if it throws nothing or another type.
template <typename F>
std::string UsageMessage(F&& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a UsageError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

TEST(Parse, BadValuesAreUsageErrorsNamingTheOption) {
  for (const char* text :
       {"nan", "-nan", "inf", "-inf", "1e400", "-1e400", "", "  ", "1,5", "0x"}) {
    const std::string m = UsageMessage([&] { ParseNumber(text, "--step-x"); });
    EXPECT_EQ(m.rfind("--step-x: ", 0), 0u) << text << ": " << m;
  }
  EXPECT_DOUBLE_EQ(ParseNumber(" +1e300 ", "--x"), 1e300);
  EXPECT_DOUBLE_EQ(ParseNumber("-1.7976931348623157e308", "--x"),
                   -std::numeric_limits<double>::max());
  EXPECT_EQ(UsageMessage([] { ParseNumberList("1,inf", 2, "--at"); }),
            "--at: 'inf' is not a finite number");
  EXPECT_EQ(UsageMessage([] { ParseNumberList("1,2,3", 2, "--at"); }),
            "--at: expected 2 comma-separated numbers, got '1,2,3'");
}

TEST(Parse, WholeNumbersAndLists) {
  EXPECT_EQ(ParseWholeNumber("1e3", "--groups", 1, 1000), 1000);
  EXPECT_EQ(ParseWholeNumber("10", "--groups", 10, 20), 10);
  for (const char* text : {"0", "1001", "2.5", "5000000", "-1", "nan"}) {
    const std::string m = UsageMessage([&] { ParseWholeNumber(text, "--groups", 1, 1000); });
    EXPECT_NE(m.find("--groups"), std::string::npos) << m;
    if (std::string(text) != "nan") {
      EXPECT_NE(m.find("is not a whole number from 1 to 1000"), std::string::npos) << m;
    }
  }
  EXPECT_EQ(SplitCommaList("a,,b"), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(SplitCommaList(""), (std::vector<std::string>{""}));
}

TEST(Format, EveryDigitOfHugeValues) {
  // A fixed 64-character buffer cut these off.
  const std::string e63 = FormatFixed(1e63, 2);
  EXPECT_EQ(e63.size(), 64u + 3u) << e63;
  EXPECT_EQ(e63.substr(0, 17), "10000000000000000");
  EXPECT_EQ(e63.substr(e63.size() - 3), ".00");
  EXPECT_EQ(FormatFixed(1e300, 0).size(), 301u);
  const std::string min = FormatFixed(-1e308, 1);
  EXPECT_EQ(min.size(), 1u + 309u + 2u) << min;
  EXPECT_EQ(min.substr(0, 2), "-1");
  EXPECT_EQ(FormatFixed(std::nan(""), 3), "nan");
  EXPECT_EQ(FormatFixed(-std::numeric_limits<double>::infinity(), 3), "-inf");
  EXPECT_EQ(FormatFixed(1.25, 1), "1.2");  // round half to even, as printf
  EXPECT_EQ(FormatPrintf("%s = %.4f m", "x", 1e63).size(), 4u + 64u + 5u + 2u);
}

TEST(Format, PercentIsOneHundredTimesTheFractionWithItsUnit) {
  EXPECT_EQ(FormatPercent(0.1234, 1), "12.3 %");
  EXPECT_EQ(FormatPercent(0.05, 0), "5 %");
  EXPECT_EQ(FormatPercent(0.91234, 2, ""), "91.23");
  EXPECT_EQ(FormatPercent(1.0, 1, "%"), "100.0%");
  EXPECT_EQ(FormatPercent(std::nan(""), 1, "%"), "nan%");
}

TEST(Format, SignificantDigitsAsAStreamPrintsThem) {
  EXPECT_EQ(FormatSignificant(0.5007, 10), "0.5007");
  EXPECT_EQ(FormatSignificant(1.0 / 3.0, 4), "0.3333");
  EXPECT_EQ(FormatSignificant(1e-12, 10), "1e-12");
  EXPECT_EQ(FormatSignificant(123456.0, 3), "1.23e+05");
  EXPECT_EQ(FormatSignificant(2.5, 0), "2");  // clamped to 1 digit; round half to even
  EXPECT_EQ(FormatSignificant(std::nan(""), 6), "nan");
}

// Every option check throws UsageError (bad usage, exit status 2) with one sentence.
TEST(OptionCheck, NamesTheOwnerTheOptionAndTheExpectedValue) {
  try {
    RequirePositive(0.0, "gait parameter", "stride_m");
    ADD_FAILURE() << "0 was accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "gait parameter stride_m = 0 must be a positive number");
  }
  EXPECT_THROW(RequirePositive(std::nan(""), "o", "x"), UsageError);
  EXPECT_NO_THROW(RequirePositive(1e-300, "o", "x"));
  EXPECT_THROW(RequireNonNegative(-1e-300, "o", "x"), UsageError);
  EXPECT_NO_THROW(RequireNonNegative(0.0, "o", "x"));
  try {
    RequireWithin(2.5, "selection option", "ahead_m", 0.0, 2.0, "metres");
    ADD_FAILURE() << "2.5 was accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "selection option ahead_m = 2.5 must be a number of metres in [0, 2]");
  }
  EXPECT_THROW(RequireWithin(-std::numeric_limits<double>::infinity(), "o", "x", -1, 1, "m"),
               UsageError);
  EXPECT_NO_THROW(RequireWithin(-1.0, "o", "x", -1.0, 1.0, "m"));
}

// A scratch folder of its own for one test.
std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = ::foothold::testing::ScratchDir() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void WriteWhole(const std::string& path) {
  WriteFileAtomically(path, [](std::ostream& out) { out << "whole"; });
}

bool IsFifo(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

TEST(FileUtil, AtomicWriteRefusesWhatIsNotARegularFile) {
  const auto dir = FreshDir("atomic_special");
  // A fifo stands for any device (/dev/null): renaming over it would replace it.
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    WriteWhole(fifo);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "output '" + fifo +
                                         "' is not a regular file; foothold writes only regular "
                                         "files");
  }
  EXPECT_TRUE(IsFifo(fifo));
  // The same through a symbolic link to it.
  const std::string link = (dir / "link_to_fifo").string();
  std::filesystem::create_symlink(fifo, link);
  EXPECT_THROW(WriteWhole(link), InputError);
  EXPECT_TRUE(IsFifo(fifo));
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_THROW(WriteWhole(dir.string()), InputError);  // a directory
  // Nothing left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST(FileUtil, AtomicWriteThroughASymlinkKeepsTheLink) {
  const auto dir = FreshDir("atomic_link");
  std::filesystem::create_directories(dir / "real");
  const std::string file = (dir / "real" / "out.txt").string();
  std::ofstream(file) << "old";
  // A relative link, itself reached through a second link.
  const std::string link = (dir / "link.txt").string();
  std::filesystem::create_symlink("real/out.txt", link);
  const std::string link2 = (dir / "link2.txt").string();
  std::filesystem::create_symlink(link, link2);
  WriteWhole(link2);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_TRUE(std::filesystem::is_symlink(link2));
  EXPECT_EQ(std::filesystem::read_symlink(link), "real/out.txt");
  EXPECT_EQ(ReadWholeFile(file, "test file"), "whole");
  // A dangling link: the file it names is created.
  const std::string dangling = (dir / "dangling.txt").string();
  std::filesystem::create_symlink("real/new.txt", dangling);
  WriteWhole(dangling);
  EXPECT_TRUE(std::filesystem::is_symlink(dangling));
  EXPECT_EQ(ReadWholeFile((dir / "real" / "new.txt").string(), "test file"), "whole");
  // A loop of links is an error, not a hang.
  const std::string loop = (dir / "loop").string();
  std::filesystem::create_symlink("loop", loop);
  try {
    WriteWhole(loop);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 40 symbolic links"), std::string::npos)
        << e.what();
  }
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir / "real")) {
    ++entries;
  }
  EXPECT_EQ(entries, 2);  // out.txt and new.txt, no temporary file
}

TEST(FileUtil, AtomicWriteKeepsThePermissions) {
  const auto dir = FreshDir("atomic_mode");
  const std::string file = (dir / "out.txt").string();
  std::ofstream(file) << "old";
  namespace fs = std::filesystem;
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  WriteWhole(file);
  EXPECT_EQ(fs::status(file).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(ReadWholeFile(file, "test file"), "whole");
}

TEST(FileUtil, RequireDistinctPaths) {
  const auto dir = FreshDir("distinct");
  const std::string input = (dir / "in.jsonl").string();
  std::ofstream(input) << "x";
  const std::string link = (dir / "link.jsonl").string();
  std::filesystem::create_symlink(input, link);
  const std::string hard = (dir / "hard.jsonl").string();
  std::filesystem::create_hard_link(input, hard);
  const std::string other = (dir / "other.jsonl").string();
  std::ofstream(other) << "y";
  for (const std::string& output : {input, link, hard, (dir / "." / "in.jsonl").string()}) {
    EXPECT_EQ(UsageMessage([&] { RequireDistinctPaths(output, "-o", input, "LABELS"); }),
              "-o '" + output + "' is the same file as LABELS '" + input +
                  "'; writing it would destroy the input, so choose another output path");
  }
  EXPECT_NO_THROW(RequireDistinctPaths(other, "-o", input, "LABELS"));
  EXPECT_NO_THROW(RequireDistinctPaths((dir / "new.jsonl").string(), "-o", input, "LABELS"));
  EXPECT_NO_THROW(RequireDistinctPaths((dir / "new.jsonl").string(), "-o", "", "--base"));
}

}  // namespace
}  // namespace foothold
