// The second round of hostile inputs (docs/RELIABILITY.md, "Hostile inputs, round two"), run
// through the built `foothold` program: each case is a clean error (one sentence naming the
// input, exit 2 or 1, nothing written, no input changed) or a correct result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/perception/map_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;
using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

std::string Quote(const std::string& path) {
  return "'" + path + "'";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file under `dir`, relative, sorted: what a command left there.
std::vector<std::string> FilesIn(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    out.push_back(fs::relative(e.path(), dir).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A 3 m x 2 m floor with a 10 cm riser at x = 1.6, at 1 cm (the step of Section 6.2, scaled).
const std::string& StepMap() {
  static const std::string path = [] {
    const std::string p = ScratchPath("hostile_step.map");
    SaveElevationMap(p, test::MapOfFunction([](double x, double) { return x >= 1.6 ? 0.1 : 0.0; }));
    return p;
  }();
  return path;
}

// A frame folder of two small clouds in the camera frame, each seen from the identity pose.
fs::path FrameFolder(const std::string& name) {
  const fs::path dir = ScratchPath(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* frame : {"frame_0000.xyz", "frame_0001.xyz"}) {
    std::ostringstream cloud;
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) cloud << i * 0.01 << " " << j * 0.01 << " 0\n";
    }
    WriteText((dir / frame).string(), cloud.str());
  }
  WriteText((dir / "poses.json").string(),
            "[{\"file\":\"frame_0000.xyz\",\"initial\":[0,0,0,0,0,0]},\n"
            " {\"file\":\"frame_0001.xyz\",\"initial\":[0,0,0,0,0,0]}]\n");
  return dir;
}

// 1. A candidate rectangle without a cell centre: no foothold and why, not a crash (exit 139).
TEST(HostileInputCli, SelectWithARegionWithoutCellsChoosesNothingAndSaysWhy) {
  const CliRun zero = RunCli("select " + Quote(StepMap()) +
                             " --center 1.0,1.0 --heading 0 --ahead 0 --behind 0 --side 0.0");
  EXPECT_EQ(zero.status, 0) << zero.err;
  // A 0.25 m map (cell centres at 0.125 + 0.25 k): with the body at x = 0.97, LF's default
  // rectangle spans x [1.40, 1.60] m and holds no centre.
  const std::string coarse = ScratchPath("hostile_coarse.map");
  const std::string cloud = ScratchPath("hostile_coarse.xyz");
  std::ostringstream points;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) points << i * 0.05 << " " << j * 0.05 << " 0\n";
  }
  WriteText(cloud, points.str());
  ASSERT_EQ(RunCli("map " + Quote(cloud) + " --resolution 0.25 -o " + Quote(coarse)).status, 0);
  for (const char* extra : {"", " --check-legs", " --robot go1", " --check-legs --robot go1"}) {
    const CliRun run =
        RunCli("select " + Quote(coarse) + " --center 0.97,1.0 --heading 0" + std::string(extra));
    EXPECT_EQ(run.status, 0) << extra << ": " << run.err;
    if (std::string(extra).find("go1") != std::string::npos) continue;  // other footholds
    EXPECT_NE(run.out.find("holds no cell centre"), std::string::npos) << extra << ": " << run.out;
  }
}

// 3. map --frames-dir: no output may replace an input (also through a link), the two outputs
// may not be one file, and a poses file that cannot be written leaves no map.
TEST(HostileInputCli, FramesDirOutputsNeverReplaceAnInputOrEachOther) {
  const fs::path dir = FrameFolder("hostile_frames");
  const std::string poses = (dir / "poses.json").string();
  const std::string frame = (dir / "frame_0001.xyz").string();
  const std::string poses_before = ReadText(poses), frame_before = ReadText(frame);
  const std::string map = ScratchPath("hostile_frames.map");
  const std::string out = ScratchPath("hostile_frames_poses.json");
  const std::string link = ScratchPath("hostile_link_to_poses.json");
  fs::remove(link);
  fs::create_symlink(poses, link);
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"-o " + Quote(poses) + " --poses-out " + Quote(out), "the folder's pose list"},
      {"-o " + Quote(map) + " --poses-out " + Quote(poses), "the folder's pose list"},
      {"-o " + Quote(map) + " --poses-out " + Quote(frame), "the frame"},
      {"-o " + Quote(frame) + " --poses-out " + Quote(out), "the frame"},
      {"-o " + Quote(link) + " --poses-out " + Quote(out), "the folder's pose list"},
      {"-o " + Quote(map) + " --poses-out " + Quote(map), "name the same file"},
  };
  for (const Case& c : cases) {
    fs::remove(map);
    fs::remove(out);
    const CliRun run = RunCli("map --frames-dir " + Quote(dir.string()) + " " + c.args);
    EXPECT_EQ(run.status, 2) << c.args << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.args << ": " << run.err;
    EXPECT_FALSE(fs::exists(map)) << c.args;
    EXPECT_EQ(ReadText(poses), poses_before) << c.args;
    EXPECT_EQ(ReadText(frame), frame_before) << c.args;
  }
  const CliRun nodir = RunCli("map --frames-dir " + Quote(dir.string()) + " -o " + Quote(map) +
                              " --poses-out " + Quote(ScratchPath("no_such_dir/a.json")));
  EXPECT_EQ(nodir.status, 1) << nodir.err;
  EXPECT_NE(nodir.err.find("does not exist"), std::string::npos) << nodir.err;
  EXPECT_FALSE(fs::exists(map)) << "the map was written without its poses";
  const CliRun good = RunCli("map --frames-dir " + Quote(dir.string()) + " -o " + Quote(map) +
                             " --poses-out " + Quote(out));
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_TRUE(fs::exists(map) && fs::exists(out));
}

// 11. A frame listed twice under another spelling or through a link, and a link out of the
// folder, are refused.
TEST(HostileInputCli, FrameFilesAreComparedAsFilesNotAsNames) {
  struct Case {
    std::string second_file, message;
    std::string link_target;  // the second file is a link to this, when not empty
  };
  const std::vector<Case> cases = {
      {"./frame_0000.xyz", "is listed twice", ""},
      {".//frame_0000.xyz", "is listed twice", ""},
      {"link.xyz", "the same file as an earlier frame's", "frame_0000.xyz"},
      {"out.xyz", "leads out of the folder", "../outside.xyz"},
  };
  WriteText(ScratchPath("outside.xyz"), "0 0 0\n0.01 0 0\n0 0.01 0\n");
  for (const Case& c : cases) {
    const fs::path dir = FrameFolder("hostile_frame_names");
    if (!c.link_target.empty()) fs::create_symlink(c.link_target, dir / c.second_file);
    WriteText((dir / "poses.json").string(),
              "[{\"file\":\"frame_0000.xyz\",\"initial\":[0,0,0,0,0,0]},\n"
              " {\"file\":\"" +
                  c.second_file + "\",\"initial\":[0,0,0,0,0,0]}]\n");
    const std::string map = ScratchPath("hostile_names.map");
    const CliRun run = RunCli("map --frames-dir " + Quote(dir.string()) + " -o " + Quote(map) +
                              " --poses-out " + Quote(ScratchPath("hostile_names.json")));
    EXPECT_EQ(run.status, 1) << c.second_file << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.second_file << ": " << run.err;
    EXPECT_FALSE(fs::exists(map));
  }
}

// 4. export with a body pose and the default (extended) weights gives every layer; a map named
// as the index inside --out is refused; a failing export leaves nothing.
TEST(HostileInputCli, ExportWithTheDefaultWeightsWritesEveryLayerOrNothing) {
  const fs::path out = ScratchPath("hostile_export");
  fs::remove_all(out);
  const CliRun run = RunCli("export " + Quote(StepMap()) + " --out " + Quote(out.string()) +
                            " --center 1.0,1.0 --heading 0 --format npy --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  int finite_cost_layers = 0;
  for (const auto& layer : j["layers"]) {
    const std::string name = layer["name"];
    if (name.rfind("cost_", 0) == 0 && !layer["min"].is_null()) ++finite_cost_layers;
  }
  EXPECT_EQ(finite_cost_layers, 4);
  EXPECT_TRUE(fs::exists(out / "layers.json"));

  // The map saved as D/layers.json, exported into D: refused, the map unchanged.
  const fs::path d = ScratchPath("hostile_export_index");
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(StepMap(), d / "layers.json");
  const std::string before = ReadText((d / "layers.json").string());
  const CliRun index = RunCli("export " + Quote((d / "layers.json").string()) + " --out " +
                              Quote(d.string()) + " --layers elevation");
  EXPECT_EQ(index.status, 2) << index.err;
  EXPECT_EQ(ReadText((d / "layers.json").string()), before);

  // The index cannot be written (a folder stands there): no layer file is left either.
  const fs::path fail = ScratchPath("hostile_export_fail");
  fs::remove_all(fail);
  fs::create_directories(fail / "layers.json");
  const CliRun failed = RunCli("export " + Quote(StepMap()) + " --out " + Quote(fail.string()) +
                               " --center 1.0,1.0 --heading 0");
  EXPECT_EQ(failed.status, 1) << failed.err;
  EXPECT_EQ(FilesIn(fail), std::vector<std::string>{"layers.json"});
  // A folder the export created is removed again.
  const fs::path fresh = ScratchPath("hostile_export_fresh/sub");
  fs::remove_all(fresh.parent_path());
  const CliRun bad_radii =
      RunCli("export " + Quote(StepMap()) + " --out " + Quote(fresh.string()) + " --radii 1,1");
  EXPECT_EQ(bad_radii.status, 2) << bad_radii.err;
  EXPECT_NE(bad_radii.err.find("--radii"), std::string::npos) << bad_radii.err;
  EXPECT_FALSE(fs::exists(fresh));
}

// 5, 6. Tiny cells and far-apart points: refused in bounded time and memory, with the
// resolution or the bytes named.
TEST(HostileInputCli, TinyCellsAndHugeGridsAreRefusedNamingTheResolutionOrTheBytes) {
  const std::string tiny_cloud = ScratchPath("hostile_tiny.xyz");
  WriteText(tiny_cloud, "0 0 0\n1e-11 0 0\n0 1e-11 0\n");
  const std::string tiny = ScratchPath("hostile_tiny.map");
  // The default hole width (0.1 m) would reach 5e10 cells of 1e-12 m.
  const CliRun filled =
      RunCli("map " + Quote(tiny_cloud) + " --resolution 1e-12 -o " + Quote(tiny));
  EXPECT_EQ(filled.status, 1) << filled.err;
  EXPECT_NE(filled.err.find("resolution 1e-12 m would reach 5e+10 cells"), std::string::npos)
      << filled.err;
  EXPECT_FALSE(fs::exists(tiny));
  ASSERT_EQ(
      RunCli("map " + Quote(tiny_cloud) + " --resolution 1e-12 --fill-holes 0 -o " + Quote(tiny))
          .status,
      0);
  for (const std::string& command : {"probe " + Quote(tiny) + " --at 0,0",
                                     "select " + Quote(tiny) + " --center 0,0 --heading 0"}) {
    const CliRun run = RunCli(command);
    EXPECT_EQ(run.status, 1) << command << ": " << run.err;
    EXPECT_NE(run.err.find("resolution 1e-12 m"), std::string::npos) << command << ": " << run.err;
  }
  const std::string two = ScratchPath("hostile_two.xyz");
  WriteText(two, "0 0 0\n70.7 70.7 0\n");
  const std::string two_map = ScratchPath("hostile_two.map");
  const CliRun far = RunCli("map " + Quote(two) + " -o " + Quote(two_map));
  EXPECT_EQ(far.status, 1) << far.err;
  EXPECT_NE(far.err.find("GB with its features), more than the limit of 4.29 GB"),
            std::string::npos)
      << far.err;
  EXPECT_FALSE(fs::exists(two_map));
}

// 10. Values that overflowed inside a figure or a sampler are option or file errors.
TEST(HostileInputCli, OverflowingValuesAreOptionOrFileErrors) {
  const CliRun zoom = RunCli("view " + Quote(StepMap()) + " --zoom 0,0,1e308,1e308 --png " +
                             Quote(ScratchPath("hostile_zoom.png")));
  EXPECT_EQ(zoom.status, 2) << zoom.err;
  EXPECT_NE(zoom.err.find("--zoom"), std::string::npos) << zoom.err;
  const CliRun radii =
      RunCli("select " + Quote(StepMap()) + " --center 1.0,1.0 --heading 0 --radii 1,1");
  EXPECT_EQ(radii.status, 2) << radii.err;
  EXPECT_NE(radii.err.find("--radii"), std::string::npos) << radii.err;
  // A map file whose header puts its origin at x = 1e300 m.
  std::string bytes = ReadText(StepMap());
  const double far = 1e300;
  std::memcpy(bytes.data() + 24, &far, sizeof far);
  const std::string moved = ScratchPath("hostile_far_origin.map");
  WriteText(moved, bytes);
  for (const std::string& command :
       {"view " + Quote(moved) + " --png " + Quote(ScratchPath("hostile_far.png")),
        "expert " + Quote(moved) + " --groups 2 -o " + Quote(ScratchPath("hostile_far.jsonl"))}) {
    const CliRun run = RunCli(command);
    EXPECT_EQ(run.status, 1) << command << ": " << run.err;
    EXPECT_NE(run.err.find("beyond the coordinate limit"), std::string::npos)
        << command << ": " << run.err;
  }
}

// 14. Messages and exit codes as docs/RELIABILITY.md states them.
TEST(HostileInputCli, OptionErrorsExit2NamingTheOption) {
  const std::string select = "select " + Quote(StepMap()) + " --center 1.0,1.0 ";
  const std::string not_a_folder = ScratchPath("hostile_a_file.txt");
  WriteText(not_a_folder, "x");
  struct Case {
    std::string args, option;
  };
  const std::vector<Case> cases = {
      {select + "--heading 1e308", "--heading"},
      {select + "--heading 0 --mode x", "--mode"},
      {select + "--heading 0 --robot ''", "--robot"},
      {"footholds --center 1e300,1e300 --heading 0", "--center"},
#ifdef FOOTHOLD_TEST_WITH_SIM
      {"walk --trials 1 --strategy static --out " + Quote(not_a_folder), "--out"},
#endif
  };
  for (const Case& c : cases) {
    const CliRun run = RunCli(c.args);
    EXPECT_EQ(run.status, 2) << c.args << ": " << run.err;
    EXPECT_NE(run.err.find(c.option), std::string::npos) << c.args << ": " << run.err;
  }
  // A loop of links as an input is named as one.
  const std::string a = ScratchPath("hostile_loop_a.map"), b = ScratchPath("hostile_loop_b.map");
  fs::remove(a);
  fs::remove(b);
  fs::create_symlink(b, a);
  fs::create_symlink(a, b);
  const CliRun loop = RunCli("probe " + Quote(a) + " --at 0,0");
  EXPECT_EQ(loop.status, 1) << loop.err;
  EXPECT_NE(loop.err.find("loop of symbolic links"), std::string::npos) << loop.err;
}

#ifdef FOOTHOLD_TEST_WITH_SIM
// 12. Output folders: a bad --out is a usage error at once; a symbolic link to an empty folder
// stays a link; an interrupted run leaves no ".NAME.partial-PID" folder.
TEST(HostileInputCli, OutputFoldersAreCheckedFirstAndNeverLeftHalfWritten) {
  const fs::path base = ScratchPath("hostile_out");
  fs::remove_all(base);
  fs::create_directories(base / "empty");
  fs::create_symlink("nowhere", base / "dangling");
  fs::create_symlink("loop2", base / "loop1");
  fs::create_symlink("loop1", base / "loop2");
  fs::create_symlink("empty", base / "to_empty");
  const std::string reproduce = "reproduce --trials 1 --groups 20 --quiet --out ";
  for (const auto& [out, message] : std::vector<std::pair<std::string, std::string>>{
           {Quote((base / "dangling").string()), "dangling link"},
           {Quote((base / "loop1").string()), "loop of symbolic links"},
           {"''", "the folder name is empty"}}) {
    const CliRun run = RunCli(reproduce + out);
    EXPECT_EQ(run.status, 2) << out << ": " << run.err;
    EXPECT_NE(run.err.find(message), std::string::npos) << out << ": " << run.err;
  }
  const CliRun scan = RunCli("scan --scene step --frames 2 --lanes 1 --quiet --frames-dir " +
                             Quote((base / "to_empty").string()));
  ASSERT_EQ(scan.status, 0) << scan.err;
  EXPECT_TRUE(fs::is_symlink(base / "to_empty"));
  EXPECT_EQ(FilesIn(base / "empty"),
            (std::vector<std::string>{"frame_0000.pcd", "frame_0001.pcd", "poses.json"}));
  for (const char* signal : {"INT", "TERM"}) {
    const CliRun run = RunCli(reproduce + Quote((base / "stopped").string()) +
                              " & pid=$!; sleep 2; kill -" + signal + " $pid; wait $pid");
    EXPECT_EQ(run.status, 128 + (std::string(signal) == "INT" ? 2 : 15)) << run.err;
    for (const auto& e : fs::directory_iterator(base)) {  // not into the links' loop
      const std::string f = e.path().filename().string();
      EXPECT_EQ(f.find(".partial"), std::string::npos) << signal << " left " << f;
    }
    EXPECT_FALSE(fs::exists(base / "stopped"));
  }
}

// 13. walk-merge: a shard holding more trials than its keys allow is refused while it is read;
// trial values outside their range are refused.
TEST(HostileInputCli, WalkShardsThatLieAreRefused) {
  const fs::path dir = ScratchPath("hostile_shards");
  fs::remove_all(dir);
  const CliRun walk =
      RunCli("walk --trials 2 --strategy static --shard 0/2 --quiet --out " + Quote(dir.string()));
  ASSERT_EQ(walk.status, 0) << walk.err;
  const std::string shard = (dir / "shard-0-of-2.json").string();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ReadText(shard));
  ASSERT_EQ(j["trials"].size(), 1u);
  const fs::path bad = ScratchPath("hostile_bad_shards");
  struct Case {
    std::string name, message;
    std::function<void(nlohmann::ordered_json&)> edit;
  };
  const std::vector<Case> cases = {
      {"many", "\"trials\" holds more than the 1 elements",
       [](nlohmann::ordered_json& s) {
         for (int k = 0; k < 1000; ++k) s["trials"].push_back(s["trials"][0]);
       }},
      {"time", "\"sim_time_s\"",
       [](nlohmann::ordered_json& s) { s["trials"][0]["sim_time_s"] = -1e308; }},
  };
  for (const Case& c : cases) {
    fs::remove_all(bad);
    fs::create_directories(bad);
    nlohmann::ordered_json edited = j;
    c.edit(edited);
    WriteText((bad / "shard-0-of-2.json").string(), edited.dump());
    const fs::path merged = ScratchPath("hostile_merged");
    fs::remove_all(merged);
    const CliRun run =
        RunCli("walk-merge " + Quote(bad.string()) + " --out " + Quote(merged.string()));
    EXPECT_EQ(run.status, 1) << c.name << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.name << ": " << run.err;
    EXPECT_FALSE(fs::exists(merged / "trials.json")) << c.name;
  }
}
#endif

}  // namespace
}  // namespace foothold
