// docs/JSON.md against the real output: runs map, compare-maps, probe, view, select (plain and
// --check-legs), expert, train and evaluate through the built program and checks that every key
// the doc's tables mark "always" is in the output and that no top-level key is undocumented.
// The tables are parsed from the doc, so the doc and this test cannot drift apart.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/perception/map_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/png_bytes.h"
#include "foothold_testing/recording_writers.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

struct DocKey {
  std::string path;  // e.g. "legs.<leg>.excluded.off_map"
  bool always{false};
};

// Section title ("foothold select --check-legs") -> its table's keys.
std::map<std::string, std::vector<DocKey>> ParseJsonDoc() {
  std::ifstream in(std::string(FOOTHOLD_SOURCE_DIR) + "/docs/JSON.md");
  EXPECT_TRUE(in.good()) << "docs/JSON.md";
  std::map<std::string, std::vector<DocKey>> doc;
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.rfind("## `", 0) == 0) {
      section = line.substr(4, line.rfind('`') - 4);
      continue;
    }
    if (section.empty() || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t k = 1; k < line.size(); ++k) {
      if (line[k] == '|' && line[k - 1] != '\\') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += line[k];
      }
    }
    if (cells.size() < 5) continue;
    const auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" `"));
      s.erase(s.find_last_not_of(" `") + 1);
      return s;
    };
    doc[section].push_back({trim(cells[0]), trim(cells[3]) == "always"});
  }
  return doc;
}

bool IsLeg(const std::string& key) {
  return key == "LF" || key == "RF" || key == "LB" || key == "RB";
}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else if (c == '[') {
      parts.push_back(part);
      part = "[]";
      parts.push_back(part);
      part.clear();
    } else if (c != ']') {
      part += c;
    }
  }
  parts.push_back(part);
  std::vector<std::string> out;
  for (auto& p : parts) {
    if (!p.empty()) out.push_back(p);
  }
  return out;
}

// Checks that `parts[k..]` exists in `j` for every leg / array element; adds misses to `missing`.
void RequirePath(const nlohmann::json& j, const std::vector<std::string>& parts, std::size_t k,
                 const std::string& where, std::vector<std::string>& missing) {
  if (k == parts.size()) return;
  const std::string& p = parts[k];
  if (p == "[]") {
    if (!j.is_array()) {
      missing.push_back(where + " (not an array)");
      return;
    }
    for (const auto& e : j) RequirePath(e, parts, k + 1, where + "[]", missing);
    return;
  }
  if (!j.is_object()) {
    missing.push_back(where + "." + p + " (parent not an object)");
    return;
  }
  if (p == "<leg>") {
    int legs = 0;
    for (const auto& [key, value] : j.items()) {
      if (!IsLeg(key)) continue;
      ++legs;
      RequirePath(value, parts, k + 1, where + "." + key, missing);
    }
    if (legs == 0) missing.push_back(where + ".<leg> (no leg)");
    return;
  }
  if (!j.contains(p)) {
    missing.push_back(where + "." + p);
    return;
  }
  RequirePath(j[p], parts, k + 1, where + "." + p, missing);
}

// Every "always" key of `section` is in `j`, and every top-level key of `j` is documented.
void ExpectJsonMatchesDoc(const std::string& section, const nlohmann::json& j) {
  static const auto doc = ParseJsonDoc();
  const auto it = doc.find(section);
  ASSERT_NE(it, doc.end()) << "docs/JSON.md has no section ## `" << section << "`";
  std::set<std::string> top;
  std::vector<std::string> missing;
  for (const DocKey& key : it->second) {
    const auto parts = Split(key.path);
    if (parts.size() == 1) top.insert(parts[0]);
    if (key.always) RequirePath(j, parts, 0, "", missing);
  }
  EXPECT_TRUE(missing.empty()) << section
                               << ": documented but missing: " << nlohmann::json(missing).dump();
  for (const auto& [key, value] : j.items()) {
    EXPECT_TRUE(top.count(key) || (IsLeg(key) && top.count("<leg>")))
        << section << ": top-level key '" << key << "' is not in docs/JSON.md";
  }
}

void ExpectMatchesDoc(const std::string& section, const std::string& args) {
  const CliRun run = RunCli(args + " --json");
  ASSERT_EQ(run.status, 0) << args << "\n" << run.err;
  ExpectJsonMatchesDoc(section, nlohmann::json::parse(run.out));
}

// A 10 cm riser at x = 1.5 m on the 3 m x 2 m floor, and its cloud as an .xyz file.
const std::string& RiserMap() {
  static const std::string path = [] {
    const std::string p = ScratchPath("json_doc.map");
    SaveElevationMap(p, test::MapOfFunction([](double x, double) { return x >= 1.5 ? 0.1 : 0.0; }));
    return p;
  }();
  return path;
}

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

TEST(JsonDoc, MapProbeViewSelectExportMatchTheDoc) {
  const std::string cloud = ScratchPath("json_doc.xyz");
  {
    std::ofstream out(cloud);
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) out << 0.01 * i << " " << 0.01 * j << " 0.0\n";
    }
  }
  ExpectMatchesDoc("foothold map",
                   "map " + Quote(cloud) + " -o " + Quote(ScratchPath("json_doc_cloud.map")));
  const std::string image = ScratchPath("json_doc.png");
  {
    std::ofstream out(image, std::ios::binary);
    out << testing::MakePng(3, 2, 16, testing::kPngGrayAlpha,
                            {0, 65535, 9, 0, 300, 65535, 1, 65535, 2, 65535, 65535, 65535});
  }
  ExpectMatchesDoc("foothold map IMAGE.png", "map " + Quote(image) +
                                                 " --resolution 0.02 --height-range 0,1 -o " +
                                                 Quote(ScratchPath("json_doc_image.map")));
  ExpectMatchesDoc("foothold export", "export " + Quote(RiserMap()) + " --out " +
                                          Quote(ScratchPath("json_doc_layers")) +
                                          " --layers elevation,slope_2cm --format npy");
  ExpectMatchesDoc("foothold compare-maps",
                   "compare-maps " + Quote(RiserMap()) + " " + Quote(RiserMap()));
  ExpectMatchesDoc("foothold probe", "probe " + Quote(RiserMap()) + " --at 1.2,1.0");
  ExpectMatchesDoc("foothold probe", "probe " + Quote(RiserMap()) +
                                         " --at 2.0,1.3 --heading 0 --leg LF --center 1.5,1.0");
  ExpectMatchesDoc("foothold view", "view " + Quote(RiserMap()) + " --png " +
                                        Quote(ScratchPath("json_doc.png")) + " --layer slope");
  ExpectMatchesDoc("foothold select --no-check-legs",
                   "select " + Quote(RiserMap()) + " --center 1.5,1.0 --heading 0 --no-check-legs");
  ExpectMatchesDoc("foothold select",
                   "select " + Quote(RiserMap()) + " --center 1.5,1.0 --heading 0");
  ExpectMatchesDoc("foothold select",
                   "select " + Quote(RiserMap()) + " --center 1.5,1.0 --heading 0 --check-legs");
  ExpectMatchesDoc("foothold select",
                   "select " + Quote(RiserMap()) + " --center 1.5,1.0 --heading 0 --fit-body");
}

TEST(JsonDoc, ExpertTrainEvaluateMatchTheDoc) {
  const std::string labels = ScratchPath("json_doc_labels.jsonl");
  const std::string weights = ScratchPath("json_doc_weights.json");
  ExpectMatchesDoc("foothold expert",
                   "expert " + Quote(RiserMap()) + " --groups 12 -o " + Quote(labels));
  ExpectMatchesDoc("foothold train", "train " + Quote(labels) + " -o " + Quote(weights));
  ExpectMatchesDoc("foothold evaluate",
                   "evaluate " + Quote(labels) + " --weights " + Quote(weights));
  ExpectMatchesDoc("foothold train --model boosted",
                   "train " + Quote(labels) + " -o " + Quote(weights) +
                       " --model boosted --trees 5 --folds 2 --min-groups 2");
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

// The files of walk --out and walk --shard, from one short walk on flat ground.
TEST(JsonDoc, WalkFilesMatchTheDoc) {
  if (RunCli("walk --help").status != 0) GTEST_SKIP() << "walk is not built (FOOTHOLD_WITH_SIM)";
  const std::string dir = ScratchPath("json_doc_walk");
  const std::string walk = "walk --terrain flat --strategy static --trials 2 --map exact --quiet";
  ASSERT_EQ(RunCli(walk + " --out " + Quote(dir)).status, 0);
  ExpectJsonMatchesDoc("foothold walk --out", ReadJsonFile(dir + "/trials.json"));
  ASSERT_EQ(RunCli(walk + " --shard 1/2 --out " + Quote(dir)).status, 0);
  ExpectJsonMatchesDoc("foothold walk --shard", ReadJsonFile(dir + "/shard-1-of-2.json"));
}

// map RECORDING and --list-topics, from a ROS 1 bag of two clouds and a static transform.
TEST(JsonDoc, MapRecordingMatchesTheDoc) {
  using testing::MessageWriter;
  const std::int64_t t0 = 1600000000LL * 1000000000LL;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 30; ++i) points.emplace_back(0.02 * i, 0.01 * (i % 5), 0.0);
  const Eigen::Isometry3d up(Eigen::Translation3d(0, 0, 0.5));
  std::vector<testing::BagMessage> m{
      {1, t0, testing::TfMessageBytes(MessageWriter::Kind::kRos1, {{"base", "lidar", t0, up}})}};
  for (int k = 0; k < 2; ++k) {
    m.push_back({0, t0 + k,
                 testing::CloudMessageBytes(MessageWriter::Kind::kRos1, points, "lidar", t0 + k)});
  }
  const std::string bag = ScratchPath("json_doc.bag");
  std::ofstream(bag, std::ios::binary) << testing::WriteRos1Bag(
      {{0, "/points", "sensor_msgs/PointCloud2"}, {1, "/tf_static", "tf2_msgs/TFMessage"}}, {m});
  ExpectMatchesDoc("foothold map RECORDING", "map " + Quote(bag) +
                                                 " --topic /points --frame base -o " +
                                                 Quote(ScratchPath("json_doc_bag.map")));
  ExpectMatchesDoc("foothold map RECORDING --list-topics", "map " + Quote(bag) + " --list-topics");
}

// map --frames-dir, from three frames of the step scene.
TEST(JsonDoc, MapFramesMatchesTheDoc) {
  if (RunCli("scan --help").status != 0) GTEST_SKIP() << "scan is not built (FOOTHOLD_WITH_SIM)";
  const std::string dir = ScratchPath("json_doc_frames");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(
      RunCli("scan --scene step --lanes 1 --frames 3 --quiet --frames-dir " + Quote(dir)).status,
      0);
  ExpectMatchesDoc("foothold map --frames-dir",
                   "map --frames-dir " + Quote(dir) + " --register -o " +
                       Quote(ScratchPath("json_doc_frames.map")) + " --poses-out " +
                       Quote(ScratchPath("json_doc_frames_poses.json")));
  std::filesystem::remove_all(dir);
}

TEST(JsonDoc, RobotMatchesTheDoc) {
  ExpectMatchesDoc("foothold robot", "robot anymal_c");
  ExpectMatchesDoc("foothold robot", "robot paper");
}

TEST(JsonDoc, EverySubcommandWithJsonHasASection) {
  const auto doc = ParseJsonDoc();
  for (const char* name :
       {"footholds", "fk", "ik", "map", "compare-maps", "probe", "view", "select", "export", "scan",
        "expert", "train", "evaluate", "study", "walk", "walk-merge", "demo", "reproduce"}) {
    EXPECT_TRUE(doc.count(std::string("foothold ") + name)) << name;
  }
  EXPECT_TRUE(doc.count("foothold select --no-check-legs"));
  EXPECT_TRUE(doc.count("foothold train --model boosted"));
}

}  // namespace
}  // namespace foothold
