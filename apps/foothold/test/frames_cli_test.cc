// `foothold scan --frames-dir` and `foothold map --frames-dir [--register]` (docs/LOCALISATION.md),
// run as the built program.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/io/frame_poses.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/png_bytes.h"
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

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// `map --frames-dir DIR --register` (the graph) writing NAME.map and NAME_poses.json; `extra`
// after it, e.g. " chain" to register frame to map.
CliRun MapFrames(const std::string& dir, const std::string& name, const std::string& extra = "") {
  return RunCli("map --frames-dir '" + dir + "' -o '" + ScratchPath(name + ".map") +
                "' --poses-out '" + ScratchPath(name + "_poses.json") + "' --register" + extra);
}

// The simulated TOF camera's pinhole model: the ray of pixel (u, v) passes through
// tan(hfov / 2) ((2u + 1) / width - 1), so fx = width / (2 tan(hfov / 2)), cx = width / 2 - 0.5.
DepthIntrinsics TofIntrinsics() {
  const double fx = 176 / (2 * std::tan(43.6 / 2 * M_PI / 180));
  const double fy = 144 / (2 * std::tan(34.6 / 2 * M_PI / 180));
  return {fx, fy, 87.5, 71.5};
}

// The scan's frames written again as 16-bit depth images (0.1 mm a unit) in a folder of their
// own, with the same poses: each point back in its pixel.
std::string DepthFolderOf(const std::string& clouds, const std::string& name) {
  const std::string dir = ScratchPath(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<FramePose> poses = ReadFramePoses(clouds + "/poses.json");
  const DepthIntrinsics K = TofIntrinsics();
  for (FramePose& f : poses) {
    std::vector<std::uint16_t> depth(176 * 144, 0);
    for (const Eigen::Vector3d& p : ReadPointCloud(clouds + "/" + f.file).cloud.points) {
      const long u = std::lround(K.fx * p.x() / p.z() + K.cx);
      const long v = std::lround(K.fy * p.y() / p.z() + K.cy);
      depth.at(v * 176 + u) = static_cast<std::uint16_t>(std::lround(p.z() / 1e-4));
    }
    f.file.replace(f.file.size() - 4, 4, ".png");
    f.depth = DepthCamera{K, 1e-4};
    std::ofstream(dir + "/" + f.file, std::ios::binary)
        << ::foothold::testing::MakePng(176, 144, 16, ::foothold::testing::kPngGray, depth);
  }
  WriteFramePoses(dir + "/poses.json", poses);
  return dir;
}

// Depth images of the same frames map as the clouds do: every pixel counted, those without a
// point reported, the poses registered alike (the depth rounded to 0.1 mm). Frame to map: the
// graph samples each edge's points in their order in the frame, which differs between a cloud and
// an image, and so leaves the free directions elsewhere.
TEST(FramesCli, DepthImageFramesMapAsTheirClouds) {
  const std::string clouds = MakeFrames("frames_cli_clouds");
  const std::string depth = DepthFolderOf(clouds, "frames_cli_depth");
  const CliRun a = MapFrames(clouds, "frames_cli_clouds", " chain --json");
  const CliRun b = MapFrames(depth, "frames_cli_depth", " chain --json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_FALSE(ja.contains("points_dropped_no_depth"));
  EXPECT_EQ(jb["points_read"].get<std::size_t>(), 12u * 176u * 144u);
  EXPECT_EQ(jb["points_read"].get<std::size_t>() - jb["points_dropped_no_depth"].get<std::size_t>(),
            ja["points_read"].get<std::size_t>());
  EXPECT_EQ(jb["accepted"], ja["accepted"]);
  for (const char* key : {"mean_m", "max_m"}) {
    EXPECT_NEAR(jb["pose_error_estimated"][key].get<double>(),
                ja["pose_error_estimated"][key].get<double>(), 1e-3)
        << key;
  }
  const CliRun text = MapFrames(depth, "frames_cli_depth", " chain");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find(std::to_string(jb["points_dropped_no_depth"].get<std::size_t>()) +
                          " depth pixels without a measurement"),
            std::string::npos)
      << text.out;
  fs::remove_all(clouds);
  fs::remove_all(depth);
}

// Frame to map, a covariance on the last frame only: the frames before it are written byte for
// byte as without it; the last is fused with its prior and gets an estimated covariance no
// larger.
TEST(FramesCli, CovarianceOfAFrameFusesItAndLeavesTheOthersAlone) {
  const std::string dir = MakeFrames("frames_cli_cov");
  ASSERT_EQ(MapFrames(dir, "frames_cli_plain", " chain").status, 0);
  std::vector<FramePose> poses = ReadFramePoses(dir + "/poses.json");
  PoseCovariance prior = PoseCovariance::Zero();
  prior.diagonal() << 1e-4, 1e-4, 1e-4, 7.6e-5, 7.6e-5, 7.6e-5;  // 1 cm, 0.5 deg
  poses.back().covariance = prior;
  WriteFramePoses(dir + "/poses.json", poses);
  const CliRun r = MapFrames(dir, "frames_cli_cov", " chain");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> plain =
      Lines(ReadText(ScratchPath("frames_cli_plain_poses.json")));
  const std::vector<std::string> fused = Lines(ReadText(ScratchPath("frames_cli_cov_poses.json")));
  ASSERT_EQ(plain.size(), fused.size());
  for (std::size_t k = 0; k + 2 < plain.size(); ++k) EXPECT_EQ(plain[k], fused[k]) << k;
  const std::vector<FramePose> out = ReadFramePoses(ScratchPath("frames_cli_cov_poses.json"));
  const FramePose& last = out.back();
  ASSERT_TRUE(last.estimated_covariance.has_value()) << fused[fused.size() - 2];
  EXPECT_EQ(last.covariance, prior);
  EXPECT_EQ(last.status.rfind("registered", 0), 0u) << last.status;
  for (int k = 0; k < 6; ++k) EXPECT_LE((*last.estimated_covariance)(k, k), prior(k, k)) << k;
  EXPECT_LT(last.estimated_covariance->trace(), 0.9 * prior.trace());
  fs::remove_all(dir);
}

// The graph takes a frame's covariance as a prior at its initial pose: a frame whose prior is
// tight (0.1 mm, 0.006 deg) stays at its initial pose, the same frame without one moves to the
// registration's; no estimated covariance is written.
TEST(FramesCli, TheGraphTakesACovarianceAsAPrior) {
  const std::string dir = MakeFrames("frames_cli_graph_prior");
  std::vector<FramePose> poses = ReadFramePoses(dir + "/poses.json");
  PoseCovariance tight = PoseCovariance::Zero();
  tight.diagonal() << 1e-8, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8;
  const std::size_t k = poses.size() / 2;
  poses[k].covariance = tight;
  WriteFramePoses(dir + "/poses.json", poses);
  const CliRun with = MapFrames(dir, "frames_cli_graph_prior", " graph");
  ASSERT_EQ(with.status, 0) << with.err;
  poses[k].covariance.reset();
  WriteFramePoses(dir + "/poses.json", poses);
  const CliRun without = MapFrames(dir, "frames_cli_graph_none", " graph");
  ASSERT_EQ(without.status, 0) << without.err;
  const FramePose a = ReadFramePoses(ScratchPath("frames_cli_graph_prior_poses.json"))[k];
  const FramePose b = ReadFramePoses(ScratchPath("frames_cli_graph_none_poses.json"))[k];
  ASSERT_EQ(a.status.rfind("registered (graph", 0), 0u) << a.status;
  const auto moved = [](const FramePose& f) {
    return (PoseFromArray(*f.estimated).translation() - PoseFromArray(f.initial).translation())
        .norm();
  };
  EXPECT_LT(moved(a), 2e-4);
  EXPECT_GT(moved(b), 2e-3);  // the initial poses are centimetres off
  EXPECT_FALSE(a.estimated_covariance.has_value());
  fs::remove_all(dir);
}

// Bad covariances, times and depth images: one sentence naming the file, the frame and the key,
// exit 1, nothing written.
TEST(FramesCli, BadCovarianceTimeAndDepthNameTheFrameAndWriteNothing) {
  const std::string clouds = MakeFrames("frames_cli_bad_new");
  const std::string dir = DepthFolderOf(clouds, "frames_cli_bad_depth");
  fs::remove_all(clouds);
  const std::string list = dir + "/poses.json";
  const std::vector<FramePose> good = ReadFramePoses(list);
  const auto expect_error = [&](const std::string& needle) {
    fs::remove(ScratchPath("frames_cli_bad_depth.map"));
    fs::remove(ScratchPath("frames_cli_bad_depth_poses.json"));
    const CliRun r = MapFrames(dir, "frames_cli_bad_depth");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(ScratchPath("frames_cli_bad_depth.map")));
    EXPECT_FALSE(fs::exists(ScratchPath("frames_cli_bad_depth_poses.json")));
  };
  std::string text = ReadText(list);
  std::string bad = text;
  const std::string symmetric =
      std::string(R"(,"covariance":[1,0,0,0,0,0, 0,1,0,0,0,0, 0,0,1,0,0,0,)") +
      "0,0,0,1,0,0, 0,0,0,0,1,0, 0,0,0,0,0,-1]";
  bad.insert(bad.find(R"(,"initial")", bad.find("frame_0002")), symmetric);
  std::ofstream(list) << bad;
  expect_error("poses.json': frame 2, key \"covariance\": not positive definite");
  std::vector<FramePose> timed = good;
  for (std::size_t k = 0; k < timed.size(); ++k) timed[k].time = 0.1 * static_cast<double>(k);
  timed[5].time = 0.35;
  WriteFramePoses(list, timed);
  expect_error("poses.json': frame 5, key \"time\": 0.34999999999999998 s is not after frame 4's");
  WriteFramePoses(list, good);
  std::ofstream(dir + "/frame_0003.png", std::ios::binary)
      << ::foothold::testing::MakePng(2, 2, 8, ::foothold::testing::kPngGray, {1, 2, 3, 4});
  expect_error(
      "poses.json': frame 3, key \"file\": 'frame_0003.png': is 2 x 2 px, frame 0's "
      "image 176 x 144 px");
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
