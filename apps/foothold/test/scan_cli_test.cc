// Runs the built `foothold` program (FOOTHOLD_CLI) for `scan`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/io/point_cloud_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

TEST(ScanCli, JsonCountsMatchTheWrittenCloud) {
  const std::string out = ScratchPath("scan_cli_step.pcd");
  const CliRun r =
      RunCli("scan --scene step --frames 3 --lanes 1 --noise all --seed 5 -o '" + out + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"].get<int>(), 3);
  EXPECT_EQ(j["lanes"].get<int>(), 1);
  EXPECT_EQ(j["rays"].get<std::size_t>(), 3u * 176u * 144u);
  EXPECT_EQ(j["points"].get<std::size_t>() + j["dropped"]["total"].get<std::size_t>(),
            j["rays"].get<std::size_t>());
  EXPECT_EQ(j["noise"]["models"], nlohmann::json({"range", "mixed", "dropout"}));
  EXPECT_EQ(j["noise"]["seed"].get<int>(), 5);
  const CloudReadResult read = ReadPointCloud(out);
  EXPECT_EQ(read.cloud.size(), j["points"].get<std::size_t>());
  std::filesystem::remove(out);
}

TEST(ScanCli, SameSeedSameFile) {
  const std::string a = ScratchPath("scan_cli_a.ply");
  const std::string b = ScratchPath("scan_cli_b.ply");
  // Default lanes (2 for the 3 m wide training terrain), 2 frames each.
  const CliRun ja = RunCli("scan --scene steps --frames 2 --seed 3 --json -o '" + a + "'");
  ASSERT_EQ(ja.status, 0) << ja.err;
  EXPECT_EQ(nlohmann::json::parse(ja.out)["frames"].get<int>(), 4);
  EXPECT_EQ(nlohmann::json::parse(ja.out)["lanes"].get<int>(), 2);
  ASSERT_EQ(RunCli("scan --scene steps --frames 2 --seed 3 -o '" + b + "'").status, 0);
  const CloudReadResult ra = ReadPointCloud(a), rb = ReadPointCloud(b);
  ASSERT_EQ(ra.cloud.size(), rb.cloud.size());
  for (std::size_t k = 0; k < ra.cloud.size(); ++k) {
    ASSERT_EQ(ra.cloud.points[k], rb.cloud.points[k]) << k;
  }
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(ScanCli, BadInputNamesTheOptionAndWritesNothing) {
  const std::string out = ScratchPath("scan_cli_bad.pcd");
  std::filesystem::remove(out);
  const struct {
    const char* args;
    const char* needle;
  } cases[] = {{"--scene hill", "--scene"},
               {"--scene flat --step-x 2", "--step-x"},
               {"--scene step --step-x 9", "--step-x"},
               {"--scene flat --noise range,speckle", "speckle"},
               {"--scene flat --frames 0", "--frames"},
               {"--scene flat --lanes 0", "--lanes"},
               {"--scene flat --pose-sigma -1", "--pose-sigma"}};
  for (const auto& c : cases) {
    const CliRun r = RunCli(std::string("scan ") + c.args + " -o '" + out + "'");
    EXPECT_EQ(r.status, 2) << c.args;  // bad option values: bad usage
    EXPECT_NE(r.err.find("foothold: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  const CliRun r = RunCli("scan --scene flat -o '" + ScratchPath("x.xyz") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(".pcd or .ply"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace foothold
