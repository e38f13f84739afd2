// The progress bars of the long subcommands, run as a user runs them: drawn on stderr only
// (FOOTHOLD_PROGRESS=1 forces them on, since the tests' stderr is a file, not a terminal),
// silenced by --quiet, absent by default when stderr is not a terminal, and the standard output
// is the same with and without them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

// The training terrain's map, saved once.
const std::string& TrainingMapPath() {
  static const std::string path = [] {
    const auto terrain = MakeTrainingTerrain(7);
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    const ElevationMap map =
        BuildElevationMap(SampleTerrain(*terrain), options, "training terrain").map;
    const std::string p = ScratchPath("progress_cli_training.map");
    SaveElevationMap(p, map);
    return p;
  }();
  return path;
}

// `json` without the keys that hold a time ("seconds", "*_ms"), which differ between runs.
nlohmann::json WithoutTimes(nlohmann::json json) {
  if (json.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = json.begin(); it != json.end(); ++it) {
      const std::string& key = it.key();
      const bool is_time =
          key == "seconds" || (key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0);
      if (!is_time) out[key] = WithoutTimes(it.value());
    }
    return out;
  }
  if (json.is_array()) {
    for (auto& item : json) item = WithoutTimes(item);
  }
  return json;
}

// One stage the command reports and its item count.
using Stage = std::pair<std::string, int>;

// Which runs ExpectProgress makes besides the one with the bar forced on.
enum class Runs {
  kAll,         // also with --quiet and with FOOTHOLD_PROGRESS unset
  kQuiet,       // also with --quiet
  kForcedOnly,  // none (a slow command)
};

// Runs `args` with the bar forced on and checks each stage's first and final draw on stderr and
// nothing of the bar on stdout; then, per `runs`, with --quiet (stderr empty) and with
// FOOTHOLD_PROGRESS unset (stderr is a file here, so no bar). Returns the standard output of the
// forced and the quiet run (empty when not run).
std::pair<std::string, std::string> ExpectProgress(const std::string& args,
                                                   const std::vector<Stage>& stages,
                                                   Runs runs = Runs::kAll) {
  const CliRun drawn = RunCli(args, "FOOTHOLD_PROGRESS=1");
  EXPECT_EQ(drawn.status, 0) << args << "\n" << drawn.err;
  for (const auto& [stage, total] : stages) {
    const std::string n = std::to_string(total);
    // The stage's first and final draws, each at the start of a line; the final one ends it.
    EXPECT_NE(drawn.err.find("\r" + stage + " [....................] 0/" + n + " 0 s"),
              std::string::npos)
        << args << ": " << stage << "\n"
        << drawn.err;
    const std::size_t final_at =
        drawn.err.find("\r" + stage + " [####################] " + n + "/" + n + " ");
    EXPECT_NE(final_at, std::string::npos) << args << ": " << stage << "\n" << drawn.err;
    if (final_at == std::string::npos) continue;
    const std::size_t end = drawn.err.find_first_of("\r\n", final_at + 1);
    EXPECT_TRUE(end != std::string::npos && drawn.err[end] == '\n') << drawn.err;
  }
  // Nothing of the bar on stdout.
  EXPECT_EQ(drawn.out.find('\r'), std::string::npos) << drawn.out;
  EXPECT_EQ(drawn.out.find("[####"), std::string::npos) << drawn.out;

  if (runs == Runs::kForcedOnly) return {drawn.out, ""};
  const CliRun quiet = RunCli(args + " --quiet", "FOOTHOLD_PROGRESS=1");
  EXPECT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "") << args;
  if (runs == Runs::kAll) {
    const CliRun plain = RunCli(args, "-u FOOTHOLD_PROGRESS");
    EXPECT_EQ(plain.status, 0) << plain.err;
    EXPECT_EQ(plain.err.find('\r'), std::string::npos) << args << "\n" << plain.err;
    EXPECT_EQ(plain.err.find("[...."), std::string::npos) << args << "\n" << plain.err;
  }
  return {drawn.out, quiet.out};
}

// `out` parsed as JSON without its times.
nlohmann::json Json(const std::string& out) {
  return WithoutTimes(nlohmann::json::parse(out));
}

// The label file of 12 groups per leg written by `foothold expert`, once.
const std::string& LabelsPath() {
  static const std::string path = [] {
    const std::string p = ScratchPath("progress_cli_labels.jsonl");
    const CliRun r =
        RunCli("expert '" + TrainingMapPath() + "' --groups 12 --seed 2 -o '" + p + "' --quiet");
    EXPECT_EQ(r.status, 0) << r.err;
    return p;
  }();
  return path;
}

TEST(ProgressCli, ExpertDrawsPosesThenGroups) {
  const std::string out = ScratchPath("progress_cli_expert.jsonl");
  const auto [drawn, quiet] =
      ExpectProgress("expert '" + TrainingMapPath() + "' --groups 6 -o '" + out + "' --json",
                     {{"drawing poses", 6}, {"ordering groups", 24}});
  EXPECT_EQ(Json(drawn), Json(quiet));
}

TEST(ProgressCli, TrainDrawsOneStagePerLeg) {
  const std::string out = ScratchPath("progress_cli_weights.json");
  // 2 C values x 2 folds and the final fit per leg.
  const auto [drawn, quiet] = ExpectProgress(
      "train '" + LabelsPath() + "' -o '" + out + "' --folds 2 --c-grid 1,10",
      {{"training LF", 5}, {"training RF", 5}, {"training LB", 5}, {"training RB", 5}});
  EXPECT_EQ(drawn, quiet);  // the text output, byte for byte
}

TEST(ProgressCli, StudyCountsEverySvmFit) {
  const std::string dir = ScratchPath("progress_cli_study");
  // 2 points x 4 legs x (7 C values x 5 folds + the final fit).
  const auto [drawn, quiet] = ExpectProgress(
      "study '" + TrainingMapPath() + "' --out '" + dir +
          "' --group-counts 10 --noise-levels 0 --test-groups 10 --noise-groups 10",
      {{"drawing poses", 20}, {"ordering groups", 80}, {"training", 2 * 4 * 36}}, Runs::kQuiet);
  EXPECT_EQ(drawn, quiet);
  std::filesystem::remove_all(dir);
}

#ifdef FOOTHOLD_TEST_SIM_COMMANDS
TEST(ProgressCli, ScanCountsFrames) {
  const std::string out = ScratchPath("progress_cli_scan.pcd");
  const auto [drawn, quiet] =
      ExpectProgress("scan --scene flat --frames 3 --lanes 1 -o '" + out + "'", {{"scanning", 3}});
  EXPECT_EQ(drawn, quiet);
}

TEST(ProgressCli, WalkCountsTrialsAndQuietAlsoDropsTheTimingLine) {
  const auto [drawn, quiet] =
      ExpectProgress("walk --strategy static --trials 1 --threads 1 --json", {{"trials", 1}},
                     Runs::kQuiet);  // a trial takes most of a second
  EXPECT_EQ(Json(drawn), Json(quiet));
}

TEST(ProgressCli, DemoDrawsEveryStageOfThePipeline) {
  const std::string dir = ScratchPath("progress_cli_demo");
  // One run (the slowest command); --quiet and stdout are checked on the others, which share
  // the bar.
  const std::string out = ExpectProgress("demo --groups 10 --out '" + dir + "' --json",
                                         {{"training terrain: scanning", 90},
                                          {"drawing poses", 10},
                                          {"ordering groups", 40},
                                          {"training LF", 36},
                                          {"training RB", 36},
                                          {"step: scanning", 100}},
                                         Runs::kForcedOnly)
                              .first;
  EXPECT_EQ(Json(out)["training"]["groups_per_leg"], 10);  // stdout is the JSON object alone
  std::filesystem::remove_all(dir);
}
#endif

}  // namespace
}  // namespace foothold
