// What a new user reads: every subcommand's --help shows each option's default and unit, the
// same option has the same type everywhere, and messages explain their numbers.
// GCC 12 with the sanitizers warns of uninitialised members inside std::regex that are
// initialised (a known false positive of sanitized builds); the release build keeps the warning.
#if defined(__SANITIZE_ADDRESS__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using testing::CliRun;
using testing::RunCli;
using testing::ScratchPath;

// The subcommands, from the message for an unknown one ("... the subcommands are fk, ik, ...").
std::vector<std::string> Subcommands() {
  const CliRun r = RunCli("nosuch");
  const std::string marker = "the subcommands are ";
  const std::size_t at = r.err.find(marker);
  EXPECT_NE(at, std::string::npos) << r.err;
  if (at == std::string::npos) return {};
  std::string list = r.err.substr(at + marker.size());
  list = list.substr(0, list.find(" ("));
  std::vector<std::string> names;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    names.push_back(name.substr(name.find_first_not_of(' ')));
  }
  return names;
}

// The option lines of a --help text ("  --ahead FLOAT=0.1  ..."), by long option name. A long
// name column puts the description on the next, deeply indented line: it is joined on.
std::map<std::string, std::string> OptionLines(const std::string& help) {
  std::map<std::string, std::string> lines;
  const std::regex option(R"(^  (-\w,)?(--[\w-]+)(.*)$)");
  std::stringstream in(help);
  std::string last;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, option)) {
      last = m[2];
      lines[last] = m[3];
    } else if (!last.empty() && line.rfind("          ", 0) == 0) {
      lines[last] += "  " + line.substr(line.find_first_not_of(' '));
    } else {
      last.clear();
    }
  }
  return lines;
}

// The "TYPE:CHECK=DEFAULT REQUIRED" part of an option line, before its description.
std::string TypePart(const std::string& rest) {
  return rest.substr(0, rest.find("  ", 1));
}

// An option line's "TYPE=DEFAULT" (CLI11's form) or a "default" in its description.
bool ShowsDefault(const std::string& rest) {
  return TypePart(rest).find('=') != std::string::npos || rest.find("default") != std::string::npos;
}

// A flag or a required option has no default to show: "TYPE" after the name marks a value.
bool TakesOptionalValue(const std::string& rest) {
  return std::regex_search(rest, std::regex(R"(^ [A-Z]+)")) &&
         rest.find("REQUIRED") == std::string::npos;
}

TEST(CliHelp, EveryOptionShowsItsDefault) {
  const std::vector<std::string> subcommands = Subcommands();
  ASSERT_GE(subcommands.size(), 10u);
  int checked = 0;
  for (const std::string& sub : subcommands) {
    const CliRun r = RunCli(sub + " --help");
    ASSERT_EQ(r.status, 0) << sub;
    for (const auto& [name, rest] : OptionLines(r.out)) {
      if (name == "--help" || !TakesOptionalValue(rest)) continue;
      ++checked;
      EXPECT_TRUE(ShowsDefault(rest)) << sub << " " << name << ":" << rest;
    }
  }
  EXPECT_GE(checked, 50);
}

TEST(CliHelp, SelectShowsDefaultsAndUnits) {
  const CliRun r = RunCli("select --help");
  ASSERT_EQ(r.status, 0);
  const auto lines = OptionLines(r.out);
  for (const char* name : {"--ahead", "--behind", "--side", "--average-radius"}) {
    ASSERT_EQ(lines.count(name), 1u) << name << "\n" << r.out;
    EXPECT_TRUE(std::regex_search(TypePart(lines.at(name)), std::regex(R"(^ FLOAT.*=[0-9.]+$)")))
        << name << lines.at(name);
    EXPECT_NE(lines.at(name).find("[m]"), std::string::npos) << name << lines.at(name);
  }
  EXPECT_NE(lines.at("--heading").find("[deg]"), std::string::npos) << lines.at("--heading");
  EXPECT_NE(lines.at("--mode").find("=rect"), std::string::npos) << lines.at("--mode");
  EXPECT_NE(lines.at("--curvature-limit").find("=0.16"), std::string::npos)
      << lines.at("--curvature-limit");
}

// A default outside the option's own range ("from 1 to 1000=0") reads as a contradiction: scan's
// computed frame and lane counts show "auto".
TEST(CliHelp, ComputedDefaultsReadAuto) {
  if (RunCli("scan --help").status != 0) GTEST_SKIP() << "scan is not built (FOOTHOLD_WITH_SIM)";
  const auto lines = OptionLines(RunCli("scan --help").out);
  for (const char* name : {"--frames", "--lanes"}) {
    EXPECT_NE(TypePart(lines.at(name)).find("=auto"), std::string::npos) << lines.at(name);
  }
}

TEST(CliHelp, HeadingIsAFloatEverywhere) {
  int seen = 0;
  for (const std::string& sub : Subcommands()) {
    const auto lines = OptionLines(RunCli(sub + " --help").out);
    const auto heading = lines.find("--heading");
    if (heading == lines.end()) continue;
    ++seen;
    EXPECT_EQ(heading->second.rfind(" FLOAT", 0), 0u) << sub << heading->second;
    EXPECT_NE(heading->second.find("[deg]"), std::string::npos) << sub << heading->second;
  }
  EXPECT_GE(seen, 3);  // select, probe, footholds
}

// A mistyped preset is named as a missing file, with the presets listed.
TEST(CliHelp, MistypedWeightsPresetNamesThePresets) {
  const CliRun r = RunCli("evaluate no_such_labels.jsonl --weights papr");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("weights file 'papr' does not exist; the presets are: paper, default"),
            std::string::npos)
      << r.err;
}

// expert's --groups is per leg, said in the help and the output, and the conflict count says
// what it counts.
TEST(CliHelp, ExpertSaysGroupsArePerLegAndExplainsConflicts) {
  const CliRun help = RunCli("expert --help");
  EXPECT_NE(help.out.find("groups of 4 candidates PER LEG (4 legs: the file gets 4 times as many)"),
            std::string::npos)
      << help.out;
  // A flat 2.2 m x 2.2 m map at 1 cm: the robot of Table 1 fits anywhere near its middle.
  const std::string map = ScratchPath("flat.map");
  const auto terrain = MakeBoxTerrain({}, {0.0, 2.2, 0.0, 2.2}, 0.0, "flat");
  MapOptions options;
  options.origin = Eigen::Vector2d(0.0, 0.0);
  SaveElevationMap(map, BuildElevationMap(SampleTerrain(*terrain), options, "flat").map);
  const CliRun r = RunCli("expert '" + map + "' --groups 3 -o '" + ScratchPath("l.jsonl") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 12 groups (3 per leg, 4 legs)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("decided but reversed in the chosen order (their \"similar\" judgements "
                       "form a cycle): "),
            std::string::npos)
      << r.out;
}

// docs/ROBOT.md names exactly the subcommands whose --help lists --robot.
TEST(CliHelp, RobotDocListsTheSubcommandsTakingRobot) {
  std::string taking, expected;
  const std::vector<std::string> built = Subcommands();
  for (const std::string& sub : built) {
    if (OptionLines(RunCli(sub + " --help").out).count("--robot") == 1) {
      taking += (taking.empty() ? "`" : "`, `") + sub;
    }
  }
  // The eleven, less those this build leaves out (label, walk with their parts off).
  for (const char* sub : {"fk", "ik", "footholds", "urdf", "probe", "export", "expert", "select",
                          "study", "label", "walk"}) {
    if (std::find(built.begin(), built.end(), sub) == built.end()) continue;
    expected += (expected.empty() ? "`" : "`, `") + std::string(sub);
  }
  EXPECT_EQ(taking, expected);
  std::ifstream in(std::string(FOOTHOLD_SOURCE_DIR) + "/docs/ROBOT.md");
  std::stringstream doc;
  doc << in.rdbuf();
  // The doc's list (in its own order) names the same eleven.
  std::string text = doc.str();
  for (auto& c : text) c = c == '\n' ? ' ' : c;
  EXPECT_NE(text.find("is taken by the commands that use the robot's geometry: `fk`, `ik`, `urdf`, "
                      "`footholds`, `probe`, `select`, `export`, `expert`, `label`, `study` and "
                      "`walk`"),
            std::string::npos);
}

}  // namespace
}  // namespace foothold
