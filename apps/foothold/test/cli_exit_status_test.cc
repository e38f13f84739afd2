// The exit-status rule of the `foothold` program, run as a user runs it: 2 for bad usage (an
// unknown subcommand or option, a missing required option, a bad option value), the message
// naming the option; 1 for bad input data (a file missing, malformed, inconsistent), the message
// naming the file. Nothing is written on an error, and no output may overwrite an input.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "foothold/learning/label_group.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/feature_set.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::RunCli;
using testing::ScratchPath;

std::string Quote(const std::string& path) {
  return "'" + path + "'";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The inputs every case needs, written once per test process.
struct Inputs {
  std::string labels, map, weights_bad, map_bad, labels_bad, labels_empty, robot_bad;
  std::string weights_unknown_feature, weights_extended, labels_short;
};

const Inputs& TestInputs() {
  static const Inputs inputs = [] {
    Inputs in;
    in.labels = ScratchPath("labels.jsonl");
    // 40 groups per leg ordered by a fixed linear cost of random features.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    WeightVector w(kFeatureCount);
    for (int k = 0; k < kFeatureCount; ++k) w(k) = 1.0 + k;
    std::vector<LabelGroup> groups;
    for (Leg leg : kAllLegs) {
      for (int g = 0; g < 40; ++g) {
        LabelGroup group;
        group.leg = leg;
        for (auto& xi : group.features) {
          for (int k = 0; k < kFeatureCount; ++k) xi(k) = u(rng);
        }
        std::sort(group.order.begin(), group.order.end(), [&](int a, int b) {
          return w.dot(group.features[a]) < w.dot(group.features[b]);
        });
        groups.push_back(group);
      }
    }
    WriteLabelGroups(in.labels, groups);
    // A flat 2.2 m x 2.2 m map at 1 cm: the robot of Table 1 fits anywhere near its middle.
    in.map = ScratchPath("flat.map");
    const auto terrain = MakeBoxTerrain({}, {0.0, 2.2, 0.0, 2.2}, 0.0, "flat");
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    SaveElevationMap(in.map, BuildElevationMap(SampleTerrain(*terrain), options, "flat").map);
    in.weights_bad = ScratchPath("bad_weights.json");
    WriteText(in.weights_bad, "{\"legs\": [1, 2");
    in.map_bad = ScratchPath("bad.map");
    WriteText(in.map_bad, "this is not an elevation map\n");
    in.labels_bad = ScratchPath("bad.jsonl");
    WriteText(in.labels_bad, "{\"leg\":\"LF\",\"order\":[0,1,2,3],\"features\":[[1]]}\n");
    in.labels_empty = ScratchPath("empty.jsonl");
    WriteText(in.labels_empty, "");
    in.robot_bad = ScratchPath("bad_robot.yaml");
    WriteText(in.robot_bad, "legs: [unterminated\n");
    // A weights file whose 4th feature has an unknown name (it stands on line 6 of the file).
    std::string text = WeightsToJson(PaperWeights()).dump(2);
    text.replace(text.find("\"uphill_2cm\""), 12, "\"knee_angle\"");
    in.weights_unknown_feature = ScratchPath("unknown_feature.json");
    WriteText(in.weights_unknown_feature, text);
    in.weights_extended = ScratchPath("extended.json");
    SaveWeights(in.weights_extended, CostWeights::Zero(FeatureSet::Extended()));
    // A label line of the extended set whose vectors hold only the paper's 11 numbers.
    in.labels_short = ScratchPath("short.jsonl");
    std::string line = LabelGroupToJson(groups.front()).dump();
    line.insert(1, "\"feature_set\":\"extended\",");
    WriteText(in.labels_short, line + "\n");
    return in;
  }();
  return inputs;
}

bool HaveLabelCommand() {
  static const bool have = RunCli("label --help").status == 0;
  return have;
}

// scan, walk and demo are built with the simulation part (FOOTHOLD_WITH_SIM).
bool HaveSimCommands() {
  static const bool have = RunCli("walk --help").status == 0;
  return have;
}

struct Case {
  std::string args;    // after `foothold`
  std::string needle;  // the option (exit 2) or file (exit 1) the message must name
};

// Runs every case, expecting `status`, the needle in stderr, nothing on stdout and no file at
// `never` (the output every case names).
void ExpectAll(const std::vector<Case>& cases, int status, const std::string& never) {
  for (const Case& c : cases) {
    const CliRun r = RunCli(c.args);
    EXPECT_EQ(r.status, status) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("foothold: error: "), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(never)) << c.args;
  }
}

TEST(CliExitStatus, BadOptionValuesExitWith2AndNameTheOption) {
  const Inputs& in = TestInputs();
  const std::string out = ScratchPath("never_written");
  const std::string pcd = Quote(out + ".pcd");
  const std::string o = " -o " + Quote(out);
  const std::string train = "train " + Quote(in.labels) + o;
  const std::string study = "study " + Quote(in.map) + " --out " + Quote(out);
  const std::string expert = "expert " + Quote(in.map) + o;
  const std::string select =
      "select " + Quote(in.map) + " --center 1.5,1.0 --heading 0 --png " + Quote(out);
  std::vector<Case> cases = {
      {"nosuch", "'nosuch' is not a subcommand"},
      {"", "a subcommand is required"},
      {train + " --c-grid 1e8", "--c-grid"},
      {train + " --features all", "--features must be paper, extended or rules, got 'all'"},
      {expert + " --groups 10 --features eleven", "--features"},
      {study + " --features x", "--features"},
      {train + " --c-grid 0", "--c-grid"},
      {train + " --c-grid 1,inf", "--c-grid"},
      {train + " --folds 1", "--folds"},
      {train + " --seed -1", "--seed"},
      {train + " --legs LF,LF --base paper", "--legs"},
      {train + " --min-groups 0", "--min-groups"},
      {train + " --legs LF", "--base"},
      {"evaluate " + Quote(in.labels), "--weights"},
      {study + " --group-counts 5000000", "--group-counts"},
      {study + " --group-counts 10,abc", "--group-counts"},
      {study + " --noise-levels 2", "--noise-levels"},
      {study + " --test-groups 5", "--test-groups"},
      {study + " --seed -1", "--seed"},
      {expert + " --groups 0", "--groups"},
      {expert + " --groups 10 --noise 1.5", "--noise"},
      {expert + " --groups 10 --pool nowhere", "--pool"},
      {expert + " --groups 10 --heading-range 10,-10", "--heading-range"},
      {expert + " --groups 10 --seed 18446744073709551616", "--seed"},
      {"fk --leg XX --joints 0,0,0", "--leg"},
      {"fk --leg LF --joints 0,nan,0", "--joints"},
      {"ik --leg LF --foot 1e999,0,0", "--foot"},
      {"footholds --center 0,0 --heading 0 --resolution -1", "--resolution"},
      {select + " --pitch 50", "--pitch"},
      {select + " --roll -45.5", "--roll"},
      {select + " --pitch nan", "--pitch"},
      {select + " --max-slope 0", "--max-slope"},
      {select + " --max-slope 91", "--max-slope"},
      {select + " --max-height-spread -0.01", "--max-height-spread"},
      {select + " --spread-radius 2", "--spread-radius"},
      {select + " --body-z inf", "--body-z"},
      {"map " + Quote(in.map) + o + " --fill-holes -0.1", "--fill-holes"},
      {"map " + Quote(in.map) + o + " --fill-holes nan", "--fill-holes"},
      {"map " + Quote(in.map) + o + " --origin mini", "--origin"},
  };
  if (HaveSimCommands()) {
    const std::vector<Case> sim = {
        {"scan --scene flat -o " + pcd + " --frames 2000000000", "--frames"},
        {"scan --scene flat -o " + pcd + " --frames 0", "--frames"},
        {"scan --scene flat -o " + pcd + " --lanes 600", "--lanes"},
        {"scan --scene flat -o " + pcd + " --seed -1", "--seed"},
        {"scan --scene flat -o " + pcd + " --scene-seed 1.5", "--scene-seed"},
        {"scan --scene flat -o " + pcd + " --pose-sigma nan", "--pose-sigma"},
        {"scan --scene flat -o " + pcd + " --pose-sigma-deg 1e400", "--pose-sigma-deg"},
        {"scan --scene flat -o " + pcd + " --noise speckle", "--noise"},
        {"scan --scene moon -o " + pcd, "--scene"},
        {"scan --scene flat -o " + Quote(out + ".txt"), "-o"},
        {"scan --scene flat -o " + pcd + " --frobnicate", "--frobnicate"},
        {"scan -o " + pcd, "--scene"},
        {"walk --strategy sprint --trials 1", "--strategy"},
        {"walk --strategy rect --trials 0", "--trials"},
        {"walk --strategy rect --trials 1 --threads -1", "--threads"},
        {"walk --strategy static --trials 1 --seed -5", "--seed"},
        {"walk --strategy static --trials 1 --map lidar", "--map"},
        {"demo --out " + Quote(out) + " --groups 5", "--groups"},
        {"demo --out " + Quote(out) + " --seed -1", "--seed"},
    };
    cases.insert(cases.end(), sim.begin(), sim.end());
  }
  if (HaveLabelCommand()) {
    const std::string label = "label " + Quote(in.map) + o;
    cases.push_back({label + " --port 70000", "--port"});
    cases.push_back({label + " --seed -1", "--seed"});
    cases.push_back({label + " --groups 0", "--groups"});
  }
  ExpectAll(cases, 2, out);
  EXPECT_FALSE(fs::exists(out + ".pcd"));
}

TEST(CliExitStatus, BadInputFilesExitWith1AndNameTheFile) {
  const Inputs& in = TestInputs();
  const std::string out = ScratchPath("never_written.json");
  const std::string o = " -o " + Quote(out);
  const std::string missing = ScratchPath("missing/file");
  const std::string fifo = ScratchPath("a_fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::vector<Case> cases = {
      {"train " + Quote(missing + ".jsonl") + o, missing + ".jsonl"},
      {"train " + Quote(in.labels_bad) + o, in.labels_bad},
      {"train " + Quote(in.labels_empty) + o, in.labels_empty},
      {"evaluate " + Quote(in.labels) + " --weights " + Quote(missing + ".json"),
       missing + ".json"},
      {"evaluate " + Quote(in.labels) + " --weights " + Quote(in.weights_bad), in.weights_bad},
      {"expert " + Quote(missing + ".map") + " --groups 10" + o, missing + ".map"},
      {"expert " + Quote(in.map_bad) + " --groups 10" + o, in.map_bad},
      {"study " + Quote(in.map_bad) + " --out " + Quote(out), in.map_bad},
      {"fk --leg LF --joints 0,0,0 --robot " + Quote(in.robot_bad), in.robot_bad},
      {"train " + Quote(in.labels) + " -o " + Quote(fifo), "is not a regular file"},
      // Feature sets: the file, the line and the feature are named.
      {"evaluate " + Quote(in.labels) + " --weights " + Quote(in.weights_unknown_feature),
       in.weights_unknown_feature + "' line 6: feature 4 'knee_angle' is not a known feature"},
      {"evaluate " + Quote(in.labels) + " --weights " + Quote(in.weights_extended),
       in.labels + "' line 1: the group holds the paper set's 11 features, the extended set "
                   "needs 'stance_clearance'"},
      {"train " + Quote(in.labels) + " --features extended" + o,
       in.labels + "' line 1: the group holds the paper set's 11 features"},
      {"train " + Quote(in.labels_short) + o,
       in.labels_short + "' line 1: feature vector 0 has 11 numbers, the extended feature set "
                         "16 (feature 'stance_clearance' and on missing)"},
  };
  if (HaveSimCommands()) {
    cases.push_back({"walk --strategy static --trials 1 --weights " + Quote(missing + ".json"),
                     missing + ".json"});
    cases.push_back({"walk --strategy static --trials 1 --robot " + Quote(missing + ".yaml"),
                     missing + ".yaml"});
  }
  ExpectAll(cases, 1, out);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the fifo was replaced";
}

TEST(CliExitStatus, AnOutputThatIsAnInputIsRefused) {
  const Inputs& in = TestInputs();
  // A copy and a symbolic link to it: the same file under two names.
  const std::string labels = ScratchPath("own_labels.jsonl");
  fs::copy_file(in.labels, labels, fs::copy_options::overwrite_existing);
  const std::string link = ScratchPath("own_labels_link.jsonl");
  fs::remove(link);
  fs::create_symlink(labels, link);
  const std::string map = ScratchPath("own.map");
  fs::copy_file(in.map, map, fs::copy_options::overwrite_existing);
  const std::string labels_before = ReadText(labels);
  const std::string map_before = ReadText(map);
  std::vector<Case> cases = {
      {"train " + Quote(labels) + " -o " + Quote(labels), "LABELS"},
      {"train " + Quote(labels) + " -o " + Quote(link), "LABELS"},
      {"expert " + Quote(map) + " --groups 10 -o " + Quote(map), "MAP"},
  };
  if (HaveLabelCommand()) cases.push_back({"label " + Quote(map) + " -o " + Quote(map), "MAP"});
  for (const Case& c : cases) {
    const CliRun r = RunCli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("is the same file as " + c.needle), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("-o '"), std::string::npos) << r.err;
  }
  EXPECT_EQ(ReadText(labels), labels_before);
  EXPECT_EQ(ReadText(map), map_before);
  EXPECT_TRUE(fs::is_symlink(link));

  if (!HaveSimCommands()) return;
  // walk --out: a figure or trials.json that would overwrite --weights.
  const std::string folder = ScratchPath("walk_out");
  fs::create_directories(folder);
  const std::string weights = folder + "/trials.json";
  WriteText(weights, "{}");
  const CliRun walk = RunCli("walk --strategy static --trials 1 --weights " + Quote(weights) +
                             " --out " + Quote(folder));
  EXPECT_EQ(walk.status, 2) << walk.err;
  EXPECT_NE(walk.err.find("--out '"), std::string::npos) << walk.err;
  EXPECT_NE(walk.err.find("the same file as --weights"), std::string::npos) << walk.err;
  EXPECT_EQ(ReadText(weights), "{}");
}

TEST(CliExitStatus, SeedRangeIsInTheHelp) {
  std::vector<std::string> commands = {"train", "study", "expert"};
  if (HaveSimCommands()) commands.insert(commands.end(), {"scan", "walk", "demo"});
  for (const std::string& command : commands) {
    const CliRun r = RunCli(command + " --help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("0 to 18446744073709551615"), std::string::npos) << command << r.out;
  }
  // The largest seed is accepted (the command goes on to its next check).
  const CliRun max = RunCli("expert no_such.map --groups 0 -o x.jsonl --seed 18446744073709551615");
  EXPECT_NE(max.err.find("--groups"), std::string::npos) << max.err;
}

TEST(CliExitStatus, UnknownSubcommandListsTheSubcommands) {
  const CliRun r = RunCli("nosuch");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'nosuch' is not a subcommand; the subcommands are fk, ik"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("train"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
}

// A subcommand this build leaves out (its part configured off) names the option that builds it.
TEST(CliExitStatus, LeftOutSubcommandNamesTheOptionThatBuildsIt) {
  std::vector<std::pair<std::string, std::string>> left_out;
  if (!HaveSimCommands()) {
    for (const char* sub : {"scan", "walk", "demo"})
      left_out.emplace_back(sub, "FOOTHOLD_WITH_SIM");
  }
  if (!HaveLabelCommand()) left_out.emplace_back("label", "FOOTHOLD_WITH_LABEL");
  if (left_out.empty()) GTEST_SKIP() << "every optional part is built";
  for (const auto& [sub, option] : left_out) {
    const CliRun r = RunCli(sub + " --trials 3");
    EXPECT_EQ(r.status, 2) << sub;
    EXPECT_NE(r.err.find("foothold: error: '" + sub + "' is left out of this build of foothold " +
                         "(configured with -D" + option + "=OFF); configure with -D" + option +
                         "=ON to build it"),
              std::string::npos)
        << r.err;
  }
}

TEST(CliExitStatus, HugeNumbersPrintEveryDigit) {
  // A foot 1e63 m away: the message keeps all 64 digits and its end.
  const CliRun r = RunCli("ik --leg LF --foot 0,0,-1e63");
  EXPECT_EQ(r.status, 1);
  const std::string prefix = "the foot is ";
  const std::size_t begin = r.err.find(prefix);
  ASSERT_NE(begin, std::string::npos) << r.err;
  const std::size_t end = r.err.find(" m from the hip joint", begin);
  ASSERT_NE(end, std::string::npos) << r.err;
  const std::string number = r.err.substr(begin + prefix.size(), end - begin - prefix.size());
  EXPECT_EQ(number.size(), 64u + 5u) << number;  // 64 digits, ".", 4 decimals
  EXPECT_EQ(number.substr(0, 16), "1000000000000000") << number;
  EXPECT_NE(r.err.find("c + d + e ="), std::string::npos) << r.err;
  // A joint at -1e300 deg: the limit note keeps the sign, all 301 digits and the range after.
  const CliRun fk = RunCli("fk --leg LF --joints -1e300,0,0");
  EXPECT_EQ(fk.status, 0) << fk.err;
  const std::size_t alpha = fk.out.find("alpha = -1");
  ASSERT_NE(alpha, std::string::npos) << fk.out;
  const std::size_t outside = fk.out.find(" deg outside [", alpha);
  ASSERT_NE(outside, std::string::npos) << fk.out;
  EXPECT_EQ(outside - alpha - 8, 1u + 301u + 5u) << fk.out;  // "-", 301 digits, ".0000"
}

}  // namespace
}  // namespace foothold
