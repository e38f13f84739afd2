// Runs the built `foothold` program (FOOTHOLD_CLI) for `select` with and without the leg check.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/cost_weights.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

// The map of a 10 cm riser at x = 1.09 (LB's default foothold 7 cm before it with the body at
// (1.5, 1.0) facing +x, as in leg_check_test.cc) and distance-only weights, written once.
struct Files {
  std::string map, weights;
};

const Files& RiserFiles() {
  static const Files files = [] {
    Files f;
    f.map = ScratchPath("select_cli_riser.map");
    SaveElevationMap(f.map,
                     test::MapOfFunction([](double x, double) { return x >= 1.09 ? 0.10 : 0.0; }));
    CostWeights w;
    for (Leg leg : kAllLegs) w.ForLeg(leg)[kDistance] = 1.0;
    f.weights = ScratchPath("select_cli_distance.json");
    SaveWeights(f.weights, w);
    return f;
  }();
  return files;
}

std::string SelectArgs() {
  return "select '" + RiserFiles().map + "' --center 1.5,1.0 --heading 0 --weights '" +
         RiserFiles().weights + "'";
}

// A flat 3 m x 3 m map of 4 cm cells with one point per cell (as from an elevation image), written
// once: the paper's 2 cm radius reaches no neighbour cell there.
const std::string& CoarseMapFile() {
  static const std::string path = [] {
    const std::string file = ScratchPath("select_cli_coarse.map");
    ElevationMap map({{0.0, 0.0}, 0.04, 75, 75}, 0.0);
    for (int i = 0; i < 75; ++i)
      for (int j = 0; j < 75; ++j) map.AddPoint({0.02 + 0.04 * i, 0.02 + 0.04 * j, 0.0});
    SaveElevationMap(file, map);
    return file;
  }();
  return path;
}

TEST(SelectCli, CoarseMapWarnsAndNamesTheRadiiPerLeg) {
  const std::string args = "select '" + CoarseMapFile() + "' --center 1.5,1.5 --heading 0";
  const CliRun r = RunCli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  // One warning naming --radii and radii suited to the map.
  EXPECT_NE(r.err.find("foothold: warning: map '" + CoarseMapFile() +
                       "': the 2 cm PCA radius reaches no neighbour of a 4 cm cell"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--radii 0.04,0.1 (1 and 2.5 cells)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning", r.err.find("warning") + 1), std::string::npos) << r.err;
  // Every leg's line says why it has no foothold.
  std::size_t hints = 0;
  for (std::size_t at = 0;
       (at = r.out.find("too few points within the 2 cm radius on a 4 cm map: try --radii "
                        "0.04,0.1",
                        at)) != std::string::npos;
       ++at) {
    ++hints;
  }
  EXPECT_EQ(hints, 4u) << r.out;

  // Radii of 1 and 2.5 cells: no warning, and footholds on the flat map.
  const CliRun fixed = RunCli(args + " --radii 0.04,0.1 --json");
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  EXPECT_EQ(fixed.err.find("warning"), std::string::npos) << fixed.err;
  const auto j = nlohmann::json::parse(fixed.out);
  for (const char* leg : {"LF", "RF", "LB", "RB"})
    EXPECT_FALSE(j["legs"][leg]["chosen"].is_null()) << leg;

  // probe and export compute the same features and warn the same way.
  const CliRun probe = RunCli("probe '" + CoarseMapFile() + "' --at 1.5,1.5");
  ASSERT_EQ(probe.status, 0) << probe.err;
  EXPECT_NE(probe.err.find("--radii 0.04,0.1"), std::string::npos) << probe.err;
  EXPECT_EQ(RunCli("probe '" + CoarseMapFile() + "' --at 1.5,1.5 --radii 0.04,0.1").err, "");
  const CliRun exported =
      RunCli("export '" + CoarseMapFile() + "' --out '" + ScratchPath("select_cli_coarse_layers") +
             "' --layers curvature_2cm");
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_NE(exported.err.find("--radii 0.04,0.1"), std::string::npos) << exported.err;
}

TEST(SelectCli, CheckLegsJsonReportsTheCheckPerLeg) {
  const CliRun plain = RunCli(SelectArgs() + " --no-check-legs --json");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const auto p = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(p["check_legs"].get<bool>());
  EXPECT_FALSE(p["legs"]["LB"].contains("leg_check"));
  // The leg check is the default: without either option, the output of --check-legs.
  const CliRun by_default = RunCli(SelectArgs() + " --json");
  ASSERT_EQ(by_default.status, 0) << by_default.err;
  EXPECT_EQ(by_default.out, RunCli(SelectArgs() + " --check-legs --json").out);
  EXPECT_TRUE(nlohmann::json::parse(by_default.out)["check_legs"].get<bool>());

  const std::string png = ScratchPath("select_cli_check.png");
  const CliRun checked = RunCli(SelectArgs() + " --check-legs --png '" + png + "' --json");
  ASSERT_EQ(checked.status, 0) << checked.err;
  const auto j = nlohmann::json::parse(checked.out);
  EXPECT_TRUE(j["check_legs"].get<bool>());
  EXPECT_DOUBLE_EQ(j["stance_travel"].get<double>(), 0.20);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    const auto& lc = j["legs"][leg]["leg_check"];
    ASSERT_TRUE(lc.is_object()) << leg;
    int by_reason = 0;
    for (const char* reason : {"support", "unreachable", "thigh", "shank"}) {
      ASSERT_TRUE(lc["by_reason"].contains(reason)) << leg << " " << reason;
      by_reason += lc["by_reason"][reason].get<int>();
    }
    EXPECT_EQ(lc["rejected"].get<int>(), by_reason) << leg;
    EXPECT_FALSE(lc["fallback"].get<bool>()) << leg;
    EXPECT_EQ(lc["outcome"], "cleared") << leg;
    // The unchecked choice is the plain selection's.
    EXPECT_EQ(lc["unchecked"], p["legs"][leg]["chosen"]) << leg;
  }
  // LB: the plain choice 6.5 cm before the riser is rejected for its shank; the checked one lies
  // at least 8.5 cm before it.
  const auto& lb = j["legs"]["LB"];
  EXPECT_GT(lb["leg_check"]["rejected"].get<int>(), 0);
  EXPECT_EQ(lb["leg_check"]["by_reason"]["shank"].get<int>(),
            lb["leg_check"]["rejected"].get<int>());
  EXPECT_LE(lb["chosen"][0].get<double>(), 1.09 - 0.085 + 1e-9);
  EXPECT_NE(lb["chosen"], p["legs"]["LB"]["chosen"]);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);

  // Text: one line per leg on the check.
  const CliRun text = RunCli(SelectArgs() + " --check-legs --stance-travel 0.1");
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* leg :
       {"LF   leg check: ", "RF   leg check: ", "LB   leg check: cleared, ", "RB   leg check: "}) {
    EXPECT_NE(text.out.find(leg), std::string::npos) << leg << "\n" << text.out;
  }
  EXPECT_NE(text.out.find("shank clearance"), std::string::npos) << text.out;
}

// --fit-body on a plane rising 0.2 along x: the pose the JSON reports is the fit's, the text
// says what was chosen, and the options it replaces cannot be given with it.
TEST(SelectCli, FitBodyTiltsTheTrunkToTheSupportPlane) {
  const std::string map = ScratchPath("select_cli_plane.map");
  SaveElevationMap(map, test::MapOfFunction([](double x, double) { return 0.2 * x; }));
  const std::string args = "select '" + map + "' --center 1.5,1.0 --heading 0 --fit-body";
  const CliRun r = RunCli(args + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& fit = j["body_fit"];
  EXPECT_NEAR(fit["slope"][0].get<double>(), 0.2, 5e-3);
  EXPECT_NEAR(fit["pitch_deg"].get<double>(), -std::atan(0.2) * 180.0 / M_PI, 0.3);
  EXPECT_DOUBLE_EQ(j["pitch_deg"].get<double>(), fit["pitch_deg"].get<double>());
  EXPECT_DOUBLE_EQ(j["body_z"].get<double>(), fit["body_z"].get<double>());
  EXPECT_EQ(fit["legs_on_plane"].get<int>(), 4);
  const CliRun text = RunCli(args);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out.rfind("body fitted: z ", 0), 0u) << text.out;
  for (const char* other : {" --pitch 5", " --roll 5", " --body-z 1"}) {
    const CliRun both = RunCli(args + other);
    EXPECT_EQ(both.status, 2) << other;
    EXPECT_NE(both.err.find("--fit-body"), std::string::npos) << both.err;
    EXPECT_EQ(both.out, "");
  }
}

TEST(SelectCli, BadStanceTravelNamesTheOption) {
  // Exit status 2 for a bad option value, as for one that is no number.
  for (const auto& [bad, status] : {std::pair<std::string, int>{"--stance-travel=-0.1", 2},
                                    {"--stance-travel nan", 2},
                                    {"--stance-travel inf", 2},
                                    {"--stance-travel abc", 2}}) {
    const CliRun r = RunCli(SelectArgs() + " --check-legs " + bad);
    EXPECT_EQ(r.status, status) << bad;
    EXPECT_NE(r.err.find("--stance-travel"), std::string::npos) << bad << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << bad;
  }
  const CliRun negative = RunCli(SelectArgs() + " --check-legs --stance-travel=-0.1");
  EXPECT_NE(negative.err.find("-0.1"), std::string::npos) << negative.err;
  const CliRun without = RunCli(SelectArgs() + " --no-check-legs --stance-travel 0.1");
  EXPECT_EQ(without.status, 2);
  EXPECT_NE(without.err.find("--stance-travel is the leg check's; it cannot be given with "
                             "--no-check-legs"),
            std::string::npos)
      << without.err;
}

// --support-spread on widens each cell's height by its points' spread (docs/LEG_CHECK.md); on
// the riser map every cell's points lie at one height, so the choices are those of off.
TEST(SelectCli, TheSupportSpreadIsRecordedAndChangesNothingOnCellsOfOneHeight) {
  const CliRun off = RunCli(SelectArgs() + " --json");
  const CliRun on = RunCli(SelectArgs() + " --support-spread on --json");
  ASSERT_EQ(off.status, 0) << off.err;
  ASSERT_EQ(on.status, 0) << on.err;
  const auto j_off = nlohmann::json::parse(off.out);
  const auto j_on = nlohmann::json::parse(on.out);
  EXPECT_EQ(j_off["support_spread"], "off");
  EXPECT_EQ(j_on["support_spread"], "on");
  EXPECT_EQ(j_on["legs"], j_off["legs"]);
  const CliRun bad = RunCli(SelectArgs() + " --support-spread 2");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--support-spread"), std::string::npos) << bad.err;
  const CliRun without = RunCli(SelectArgs() + " --no-check-legs --support-spread on");
  EXPECT_EQ(without.status, 2);
  EXPECT_NE(without.err.find("--support-spread is the leg check's"), std::string::npos)
      << without.err;
  EXPECT_TRUE(without.out.empty());
}

TEST(SelectCli, OptionValuesBeyondTheirLimitsExit2NamingTheOption) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--side 1e6", "--side: '1e6' is not a finite number in [0, 1]"},
      {"--ahead 2", "--ahead: '2' is not a finite number in [0, 1]"},
      {"--behind nan", "--behind: 'nan' is not a finite number in [0, 1]"},
      {"--side=-0.1", "--side: '-0.1' is not a finite number in [0, 1]"},
      {"--average-radius 1e6", "--average-radius: '1e6' is not a finite number in [0, 1]"},
      {"--curvature-limit 0", "--curvature-limit: '0' is not a finite number > 0"},
  };
  for (const auto& [option, message] : cases) {
    SCOPED_TRACE(option);
    const CliRun r = RunCli(SelectArgs() + " " + option);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  // --heading is replaced in SelectArgs' position: a later --heading is a second value.
  for (const std::string heading : {"nan", "inf", "-inf"}) {
    const CliRun r = RunCli("select '" + RiserFiles().map + "' --center 1.5,1.0 --heading " +
                            heading + " --weights '" + RiserFiles().weights + "'");
    EXPECT_EQ(r.status, 2) << heading;
    EXPECT_NE(r.err.find("--heading: '" + heading + "' is not a finite number"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("off the map"), std::string::npos) << r.err;
  }
  EXPECT_EQ(RunCli(SelectArgs() + " --side 1 --ahead 1 --behind 1 --json").status, 0);
}

TEST(SelectCli, PngOverAnInputIsRefused) {
  const std::string copy = ScratchPath("select_cli_png_copy.map");
  std::filesystem::copy_file(RiserFiles().map, copy,
                             std::filesystem::copy_options::overwrite_existing);
  const auto size = std::filesystem::file_size(copy);
  const CliRun r =
      RunCli("select '" + copy + "' --center 1.5,1.0 --heading 0 --png '" + copy + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--png '" + copy + "' is the same file as MAP '" + copy + "'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::filesystem::file_size(copy), size);
  const CliRun w = RunCli(SelectArgs() + " --png '" + RiserFiles().weights + "'");
  EXPECT_EQ(w.status, 2);
  EXPECT_NE(w.err.find("is the same file as --weights"), std::string::npos) << w.err;
}

TEST(SelectCli, ImplausibleRobotModelNamesTheFileAndField) {
  // a = 1e6 used to pass validation and make select scan a 2e6 m trunk at 1 cm (a hang).
  const std::string robot = ScratchPath("select_cli_huge_robot.json");
  {
    std::ofstream out(robot);
    out << "{\"a\": 1e6}";
  }
  const CliRun r = RunCli(SelectArgs() + " --robot '" + robot + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("robot model file '" + robot +
                       "': robot model: a must be a positive length of at most 5 m, got 1000000"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace foothold
