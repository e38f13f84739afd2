// Runs the built `foothold` program (FOOTHOLD_CLI) for `walk`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

TEST(WalkCli, JsonSummaryAndOutputFolder) {
  const std::string dir = ScratchPath("walk_cli_out");
  const CliRun r =
      RunCli("walk --strategy static --trials 2 --seed 3 --threads 2 --out '" + dir + "' --json",
             "FOOTHOLD_PROGRESS=1");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["strategy"], "static");
  EXPECT_EQ(j["trials"].get<int>(), 2);
  const int failures = j["failures"].get<int>();
  EXPECT_DOUBLE_EQ(j["failure_rate"].get<double>(), failures / 2.0);
  ASSERT_EQ(j["ci95"].size(), 2u);
  EXPECT_LE(j["ci95"][0].get<double>(), failures / 2.0);
  EXPECT_GE(j["ci95"][1].get<double>(), failures / 2.0);
  int by_cause = 0;
  for (const char* cause : {"edge", "collision", "fall", "stuck"}) {
    ASSERT_TRUE(j["by_cause"].contains(cause)) << cause;
    by_cause += j["by_cause"][cause].get<int>();
  }
  EXPECT_EQ(by_cause, failures);
  EXPECT_DOUBLE_EQ(j["paper_failure_rate"].get<double>(), 0.69);
  // The progress bar went to stderr and ends at 2/2.
  EXPECT_NE(r.err.find("trials [####################] 2/2 "), std::string::npos) << r.err;

  for (const char* png :
       {"fig14_body_angles.png", "fig15_foot_heights.png", "fig16_failure_rates.png"}) {
    EXPECT_GT(std::filesystem::file_size(std::filesystem::path(dir) / png), 1000u) << png;
  }
  std::ifstream in(std::filesystem::path(dir) / "trials.json");
  const auto all = nlohmann::json::parse(in);
  ASSERT_EQ(all["trials"].size(), 2u);
  EXPECT_EQ(all["trials"][1]["index"].get<int>(), 1);
  EXPECT_EQ(all["strategies"][0]["failures"].get<int>(), failures);
  // The page: the settings, the failures by cause, the three figures inline with their PNGs.
  std::ifstream page_in(std::filesystem::path(dir) / "index.html");
  const std::string page((std::istreambuf_iterator<char>(page_in)), {});
  EXPECT_NE(page.find("<title>foothold walk</title>"), std::string::npos);
  for (const std::string row : {"<td>seed</td><td>3</td>", "<td>trials_per_strategy</td><td>2</td>",
                                "<td>localisation</td><td>truth</td>"}) {
    EXPECT_NE(page.find(row), std::string::npos) << row;
  }
  const std::string failed = "<td>static</td><td>" + std::to_string(failures) + "/2</td>";
  EXPECT_NE(page.find(failed), std::string::npos) << failed;
  for (const char* head : {"<th>edge</th>", "<th>collision</th>", "<th>fall</th>", "<th>stuck</th>",
                           "<th>paper</th>"}) {
    EXPECT_NE(page.find(head), std::string::npos) << head;
  }
  for (const char* png :
       {"fig14_body_angles.png", "fig15_foot_heights.png", "fig16_failure_rates.png"}) {
    EXPECT_NE(page.find("<a href=\"" + std::string(png) + "\">PNG</a>"), std::string::npos) << png;
  }
  std::size_t svgs = 0;
  for (std::size_t at = page.find("<svg "); at != std::string::npos;
       at = page.find("<svg ", at + 1))
    ++svgs;
  EXPECT_EQ(svgs, 3u);
  EXPECT_NE(page.find("t1: the first lift-off of a front foot"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(WalkCli, BadOptionsNameTheOption) {
  // Bad option values exit with 2, a missing file with 1.
  const CliRun a = RunCli("walk --strategy sprint --trials 1");
  EXPECT_EQ(a.status, 2);
  EXPECT_NE(a.err.find("--strategy"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("sprint"), std::string::npos) << a.err;
  const CliRun b = RunCli("walk --strategy rect --trials 0");
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("--trials"), std::string::npos) << b.err;
  const CliRun c = RunCli("walk --strategy rect --trials 1 --weights /nonexistent/w.json");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("/nonexistent/w.json"), std::string::npos) << c.err;
  const CliRun d = RunCli("walk --strategy rect --trials 1 --map lidar");
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("--map"), std::string::npos) << d.err;
  const CliRun e = RunCli("walk --strategy static --trials 1 --terrain ice");
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("--terrain"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("ice"), std::string::npos) << e.err;
  const CliRun f = RunCli("walk --strategy static --trials 1 --localisation gps");
  EXPECT_EQ(f.status, 2);
  EXPECT_NE(f.err.find("--localisation: unknown localisation 'gps'"), std::string::npos) << f.err;
  const CliRun g = RunCli("walk --strategy static --trials 1 --localisation camera --map exact");
  EXPECT_EQ(g.status, 2);
  EXPECT_NE(g.err.find("--localisation camera needs --map camera, not --map exact"),
            std::string::npos)
      << g.err;
}

// A camera-localised walk reports its localisation error and never fails for a rejected frame.
TEST(WalkCli, CameraLocalisationReportsItsError) {
  const CliRun r = RunCli(
      "walk --terrain flat --strategy static --trials 1 --threads 1 --localisation camera --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["pose_error_max_m"].get<double>(), 0.0);
  EXPECT_GE(j["pose_error_max_m"].get<double>(), j["pose_error_mean_m"].get<double>());
  EXPECT_GE(j["rejected_frames"].get<int>(), 0);
}

// --trunk fitted tilts the trunk to its feet on the step (it pitches more than a level trunk,
// which pitches only by the servos' give) and is recorded among the run keys.
TEST(WalkCli, AFittedTrunkPitchesOverTheStepAndIsRecorded) {
  double pitch[2] = {0.0, 0.0};
  for (const int k : {0, 1}) {
    const std::string trunk = k == 0 ? "level" : "fitted";
    const std::string out = ScratchPath("walk_trunk_" + trunk);
    std::filesystem::remove_all(out);
    const CliRun r = RunCli("walk --strategy rect+check --trials 1 --seed 31 --threads 1 --trunk " +
                            trunk + " --out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(out + "/trials.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["trunk"], trunk);
    pitch[k] = j["trials"][0]["max_abs_pitch_deg"].get<double>();
  }
  EXPECT_LT(pitch[0], 2.0);
  EXPECT_GT(pitch[1], pitch[0] + 2.0);
  const CliRun bad = RunCli("walk --strategy static --trials 1 --trunk tilted");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--trunk"), std::string::npos) << bad.err;
}

// Go1, walked with the gait numbers its body height and mass give (no gait key in its stance
// file), crosses the scaled step on the exact map whether the trunk shift balances the trunk's
// centre or the whole robot's centre of mass (docs/SIMULATION.md, "Balance"); the run key is
// recorded.
TEST(WalkCli, Go1CrossesTheStepWithEitherBalance) {
  int failures = 0;
  for (const std::string balance : {"centre", "com"}) {
    const std::string out = ScratchPath("walk_balance_" + balance);
    std::filesystem::remove_all(out);
    const CliRun r = RunCli(
        "walk --robot go1 --strategy rect+check --trials 3 --seed 31 --map exact --threads 2 "
        "--quiet --balance " +
        balance + " --out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(out + "/trials.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["balance"], balance);
    for (const auto& t : j["trials"]) failures += t["success"].get<bool>() ? 0 : 1;
  }
  EXPECT_LE(failures, 1);
  const CliRun bad = RunCli("walk --strategy static --trials 1 --balance middle");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--balance"), std::string::npos) << bad.err;
}

// --mixed-filter on removes mixed pixels from the camera's frames over the step, counts them per
// trial and records the run key; off removes none. --support-spread's run key is recorded too.
TEST(WalkCli, TheMixedPixelFilterIsCountedAndRecorded) {
  for (const std::string filter : {"off", "on"}) {
    const std::string out = ScratchPath("walk_mixed_" + filter);
    std::filesystem::remove_all(out);
    const CliRun r = RunCli(
        "walk --strategy rect+check --trials 1 --seed 1 --threads 1 --quiet "
        "--mixed-filter " +
        filter + " --support-spread " + filter + " --out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(out + "/trials.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["mixed_filter"], filter);
    EXPECT_EQ(j["support_spread"], filter);
    const int removed = j["trials"][0]["mixed_pixels_removed"].get<int>();
    if (filter == "on")
      EXPECT_GT(removed, 100);
    else
      EXPECT_EQ(removed, 0);
  }
  const CliRun bad = RunCli("walk --strategy static --trials 1 --mixed-filter yes");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--mixed-filter"), std::string::npos) << bad.err;
  const CliRun bad_spread = RunCli("walk --strategy static --trials 1 --support-spread 2");
  EXPECT_EQ(bad_spread.status, 2);
  EXPECT_NE(bad_spread.err.find("--support-spread"), std::string::npos) << bad_spread.err;
}

TEST(WalkCli, Go1WalksOnFlatGround) {
  const CliRun r =
      RunCli("walk --robot go1 --terrain flat --strategy static --trials 1 --threads 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["trials"].get<int>(), 1);
  EXPECT_EQ(j["failures"].get<int>(), 0) << r.out;
}

}  // namespace
}  // namespace foothold
