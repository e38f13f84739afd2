// `foothold scan --frames-dir` and `foothold map --frames-dir [--register]` (docs/LOCALISATION.md),
// run as the built program.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/io/frame_poses.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;
using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

// A folder of 12 step-scene frames (0.1 m apart), initial poses off by 1 cm / 0.5 deg per axis.
std::string MakeFrames(const std::string& name) {
  const std::string dir = ScratchPath(name);
  fs::remove_all(dir);
  const CliRun r = RunCli(
      "scan --scene step --lanes 1 --frames 12 --pose-sigma 0.01 "
      "--pose-sigma-deg 0.5 --quiet --frames-dir '" +
      dir + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  return dir;
}

TEST(FramesCli, ScanWritesFramesAndPosesAndMapRegistersThem) {
  const std::string dir = MakeFrames("frames_cli_ok");
  const std::vector<FramePose> poses = ReadFramePoses(dir + "/poses.json");
  ASSERT_EQ(poses.size(), 12u);
  EXPECT_EQ(poses[0].truth, poses[0].initial);  // the first frame defines the map frame
  EXPECT_NE(poses[1].truth, poses[1].initial);
  EXPECT_TRUE(fs::exists(dir + "/frame_0011.pcd"));
  const std::string map = ScratchPath("frames_cli_ok.map");
  const std::string out = ScratchPath("frames_cli_ok_poses.json");
  const CliRun r = RunCli("map --frames-dir '" + dir + "' --register -o '" + map +
                          "' --poses-out '" + out + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"].get<int>(), 12);
  EXPECT_EQ(j["accepted"].get<int>() + j["rejected"].get<int>(), 12);
  // Registration never makes the poses worse on average, and the estimated list is complete.
  EXPECT_LE(j["pose_error_estimated"]["mean_m"].get<double>(),
            j["pose_error_initial"]["mean_m"].get<double>() + 1e-3);
  EXPECT_LE(j["pose_error_estimated"]["mean_deg"].get<double>(),
            j["pose_error_initial"]["mean_deg"].get<double>() + 1e-2);
  EXPECT_EQ(j["registration"], "graph");  // --register alone: the graph
  EXPECT_EQ(j["isolated"].get<int>(), 0);
  const std::vector<FramePose> estimated = ReadFramePoses(out);
  ASSERT_EQ(estimated.size(), 12u);
  EXPECT_EQ(estimated[0].status, "defines the map frame");
  int graph = 0;
  for (const FramePose& f : estimated) {
    EXPECT_TRUE(f.estimated.has_value()) << f.file;
    EXPECT_FALSE(f.status.empty()) << f.file;
    graph += f.status.rfind("registered (graph, ", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(graph, j["accepted"].get<int>() - 1) << "every placed frame but the first";
  EXPECT_TRUE(fs::exists(map));
  // The frames registered one after another, by name.
  const CliRun chain = RunCli("map --frames-dir '" + dir + "' --register chain -o '" + map +
                              "' --poses-out '" + out + "' --json");
  ASSERT_EQ(chain.status, 0) << chain.err;
  EXPECT_EQ(nlohmann::json::parse(chain.out)["registration"], "chain");
  for (const FramePose& f : ReadFramePoses(out)) {
    EXPECT_EQ(f.status.find("graph"), std::string::npos) << f.status;
  }
  const CliRun bad = RunCli("map --frames-dir '" + dir + "' --register icp -o '" + map +
                            "' --poses-out '" + out + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--register: icp not in {graph,chain}"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

// Bad input: one sentence naming the file, exit 1, nothing written.
TEST(FramesCli, BadFoldersNameTheFileAndWriteNothing) {
  const std::string dir = MakeFrames("frames_cli_bad");
  const std::string map = ScratchPath("frames_cli_bad.map");
  const std::string out = ScratchPath("frames_cli_bad_poses.json");
  fs::remove(map);
  fs::remove(out);
  const auto run = [&] {
    return RunCli("map --frames-dir '" + dir + "' --register -o '" + map + "' --poses-out '" + out +
                  "'");
  };
  // A malformed pose.
  const std::string poses = dir + "/poses.json";
  std::string text;
  {
    std::ifstream in(poses);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::string broken = text;
  broken.replace(broken.find("\"initial\":["), 11, "\"initial\":[\"x\",");
  std::ofstream(poses) << broken;
  CliRun r = run();
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("poses.json': frame 0, key \"initial\""), std::string::npos) << r.err;
  // An empty frame.
  std::ofstream(poses) << text;
  std::ofstream(dir + "/frame_0003.pcd")
      << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
         "POINTS 0\nDATA ascii\n";
  r = run();
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("frame_0003.pcd' holds no points"), std::string::npos) << r.err;
  // A missing frame file.
  fs::remove(dir + "/frame_0003.pcd");
  r = run();
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("frame_0003.pcd"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(map));
  EXPECT_FALSE(fs::exists(out));
  // A non-empty --frames-dir for scan; --register without --frames-dir.
  r = RunCli("scan --scene step --frames 2 --frames-dir '" + dir + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not empty"), std::string::npos) << r.err;
  r = RunCli("map --register -o '" + map + "'");
  EXPECT_EQ(r.status, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace foothold
