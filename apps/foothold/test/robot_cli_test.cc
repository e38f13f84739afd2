// Runs the built `foothold` program (FOOTHOLD_CLI) for fk, ik and footholds.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/robot/urdf_robot.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;

TEST(RobotCliTest, FootholdsJsonIsTable6) {
  const CliRun r = RunCli("footholds --center 1.5,1.43 --heading 0 --resolution 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Table 6: metres and grid cells.
  const struct {
    const char* leg;
    double x, y;
    int i, j;
  } table6[] = {{"LF", 1.98, 1.73, 198, 173},
                {"RF", 2.01, 1.13, 201, 113},
                {"LB", 1.02, 1.73, 102, 173},
                {"RB", 0.99, 1.13, 99, 113}};
  for (const auto& row : table6) {
    ASSERT_TRUE(j.contains(row.leg)) << r.out;
    EXPECT_NEAR(j[row.leg]["xy"][0].get<double>(), row.x, 1e-12) << row.leg;
    EXPECT_NEAR(j[row.leg]["xy"][1].get<double>(), row.y, 1e-12) << row.leg;
    EXPECT_EQ(j[row.leg]["cell"][0].get<int>(), row.i) << row.leg;
    EXPECT_EQ(j[row.leg]["cell"][1].get<int>(), row.j) << row.leg;
  }
}

TEST(RobotCliTest, FootholdsTextAndOrigin) {
  const CliRun r = RunCli("footholds --center 1.5,1.43 --heading 0 --origin 0.5,0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("RB: (0.9900, 1.1300) m, cell (49, 63)"), std::string::npos) << r.out;
}

TEST(RobotCliTest, FkJsonForKnownJoints) {
  // alpha = 0, beta = 90, gamma = 180: straight leg, Z = -(c + d + e) = -0.7509 m.
  const CliRun r = RunCli("fk --leg RB --joints 0,90,180 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\n  \"leg\": \"RB\",\n  \"foot\": [", 0), 0u) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["leg"], "RB");
  EXPECT_NEAR(j["foot"][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["foot"][1].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["foot"][2].get<double>(), -0.7509, 1e-12);
  EXPECT_EQ(j["within_limits"], true);
  // Body frame of RB: hip (-a, -b, 0).
  EXPECT_NEAR(j["foot_body"][0].get<double>(), -0.5007, 1e-12);
  EXPECT_NEAR(j["foot_body"][1].get<double>(), -0.175, 1e-12);
}

TEST(RobotCliTest, FkOutsideLimitsIsFlagged) {
  const CliRun json = RunCli("fk --leg LF --joints 40,60,110 --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)["within_limits"], false);
  const CliRun text = RunCli("fk --leg LF --joints 40,60,110");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("outside the Table 2 limits"), std::string::npos) << text.out;
}

TEST(RobotCliTest, IkRoundTripAndUnreachable) {
  const CliRun fk = RunCli("fk --leg RF --joints -11.4,53.5,110.4 --json");
  ASSERT_EQ(fk.status, 0) << fk.err;
  const auto foot = nlohmann::json::parse(fk.out)["foot"];
  char arg[160];
  std::snprintf(arg, sizeof(arg), "ik --leg RF --foot %.17g,%.17g,%.17g --json",
                foot[0].get<double>(), foot[1].get<double>(), foot[2].get<double>());
  const CliRun ik = RunCli(arg);
  ASSERT_EQ(ik.status, 0) << ik.err;
  const auto j = nlohmann::json::parse(ik.out);
  EXPECT_EQ(j["reachable"], true);
  EXPECT_NEAR(j["joints_deg"][0].get<double>(), -11.4, 1e-9);
  EXPECT_NEAR(j["joints_deg"][1].get<double>(), 53.5, 1e-9);
  EXPECT_NEAR(j["joints_deg"][2].get<double>(), 110.4, 1e-9);

  const CliRun far = RunCli("ik --leg RB --foot 0,0,-0.9 --json");
  EXPECT_EQ(far.status, 1);
  const auto jf = nlohmann::json::parse(far.out);
  EXPECT_EQ(jf["reachable"], false);
  EXPECT_NE(jf["reason"].get<std::string>().find("out of reach"), std::string::npos);
  const CliRun far_text = RunCli("ik --leg RB --foot 0,0,-0.9");
  EXPECT_EQ(far_text.status, 1);
  EXPECT_NE(far_text.err.find("out of reach"), std::string::npos) << far_text.err;
}

TEST(RobotCliTest, BadInputNamesTheOption) {
  const CliRun center = RunCli("footholds --center 1.5,abc --heading 0 --json");
  EXPECT_EQ(center.status, 2);  // a bad option value
  EXPECT_NE(center.err.find("--center"), std::string::npos) << center.err;
  const CliRun heading = RunCli("footholds --center 1.5,1.43 --heading north");
  EXPECT_EQ(heading.status, 2);  // a bad option value
  EXPECT_NE(heading.err.find("--heading"), std::string::npos) << heading.err;
  const CliRun res = RunCli("footholds --center 1.5,1.43 --heading 0 --resolution 0");
  EXPECT_EQ(res.status, 2);  // a bad option value
  EXPECT_NE(res.err.find("--resolution"), std::string::npos) << res.err;
  const CliRun joints = RunCli("fk --leg RB --joints 1,2");
  EXPECT_EQ(joints.status, 2);  // a bad option value
  EXPECT_NE(joints.err.find("--joints"), std::string::npos) << joints.err;
  const CliRun leg = RunCli("fk --leg XX --joints 0,90,180");
  EXPECT_EQ(leg.status, 2);  // a bad option value
  EXPECT_NE(leg.err.find("--leg"), std::string::npos) << leg.err;
  EXPECT_NE(leg.err.find("XX"), std::string::npos) << leg.err;
  const CliRun robot = RunCli("fk --leg RB --joints 0,90,180 --robot /nonexistent/robot.yaml");
  EXPECT_EQ(robot.status, 1);  // a missing input file
  EXPECT_NE(robot.err.find("/nonexistent/robot.yaml"), std::string::npos) << robot.err;
}

// ---------------------------------------------------------------------------------------------
// URDF robots: the command-line contract of fk and ik (docs/ROBOT.md, "fk and ik").

double Component(const nlohmann::json& v, int k) {
  return v.at(k).get<double>();
}

TEST(RobotCliUrdf, FkPrintsTheFootLinkOriginInTheRootFrame) {
  // Go1's FL leg at hip 0, thigh 51.5662, calf -103.1324 deg: the foot straight under the thigh
  // joint (0.1881, 0.04675 + 0.08, 0) at 2 x 0.213 cos(51.5662 deg).
  const CliRun r = RunCli("fk --robot go1 --leg LF --joints 0,51.5662,-103.1324 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["within_limits"].get<bool>());
  EXPECT_NEAR(Component(j["foot_body"], 0), 0.1881, 1e-12);
  EXPECT_NEAR(Component(j["foot_body"], 1), 0.12675, 1e-12);
  EXPECT_NEAR(Component(j["foot_body"], 2), -2 * 0.213 * std::cos(51.5662 * M_PI / 180), 1e-12);
  EXPECT_EQ(j["joint_names"][2].get<std::string>(), "FL_calf_joint");
  // Outside the calf's range [-161.46, -50.88] deg.
  const CliRun out = RunCli("fk --robot go1 --leg RB --joints 0,40,-20 --json");
  ASSERT_EQ(out.status, 0) << out.err;
  const auto o = nlohmann::json::parse(out.out);
  EXPECT_FALSE(o["within_limits"].get<bool>());
  EXPECT_NE(o["limit_violations"].get<std::string>().find("RR_calf_joint"), std::string::npos);
}

TEST(RobotCliUrdf, IkRoundTripsInTheBodyFrameAndNamesTheFailingLimit) {
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    const CliRun fk =
        RunCli(std::string("fk --robot anymal_c --leg ") + leg + " --joints 5,-30,50 --json");
    ASSERT_EQ(fk.status, 0) << fk.err;
    const auto f = nlohmann::json::parse(fk.out)["foot_body"];
    char foot[128];
    std::snprintf(foot, sizeof foot, "%.17g,%.17g,%.17g", Component(f, 0), Component(f, 1),
                  Component(f, 2));
    const CliRun ik = RunCli(std::string("ik --robot anymal_c --leg ") + leg + " --foot " + foot +
                             " --frame body --json");
    ASSERT_EQ(ik.status, 0) << ik.err;
    const auto j = nlohmann::json::parse(ik.out);
    ASSERT_TRUE(j["reachable"].get<bool>());
    // The round trip lands on the same foot (the chosen branch is the stance's, maybe not
    // 5,-30,50).
    bool found = false;
    for (const auto& s : j["all_solutions"]) {
      if (std::abs(Component(s["joints_deg"], 0) - 5) < 1e-6 &&
          std::abs(Component(s["joints_deg"], 1) + 30) < 1e-6 &&
          std::abs(Component(s["joints_deg"], 2) - 50) < 1e-6) {
        found = true;
      }
    }
    EXPECT_TRUE(found) << ik.out;
  }
  // Straight down at full stretch: the calf would be at 0 deg, outside its range.
  const CliRun straight =
      RunCli("ik --robot go1 --leg RF --foot 0.1881,-0.12675,-0.4259 --frame body --json");
  EXPECT_EQ(straight.status, 1);
  const auto s = nlohmann::json::parse(straight.out);
  EXPECT_FALSE(s["reachable"].get<bool>());
  EXPECT_NE(s["reason"].get<std::string>().find("FR_calf_joint"), std::string::npos) << s;
  const CliRun far = RunCli("ik --robot go1 --leg RF --foot 0.2,-0.1,-0.9");
  EXPECT_EQ(far.status, 1);
  EXPECT_NE(far.err.find("out of reach"), std::string::npos) << far.err;
  // The hip frame is Eq. 1's.
  const CliRun hip = RunCli("ik --robot go1 --leg RF --foot 0.2,-0.1,-0.3 --frame hip");
  EXPECT_EQ(hip.status, 2);
  EXPECT_NE(hip.err.find("--frame hip"), std::string::npos) << hip.err;
}

TEST(RobotCliUrdf, ThePapersRobotStaysInTheHipFrameByDefault) {
  const CliRun hip = RunCli("ik --robot paper --leg RB --foot 0.05,0.0,-0.6 --json");
  const CliRun body = RunCli("ik --leg RB --foot -0.4507,-0.175,-0.6 --frame body --json");
  ASSERT_EQ(hip.status, 0) << hip.err;
  ASSERT_EQ(body.status, 0) << body.err;
  const auto h = nlohmann::json::parse(hip.out), b = nlohmann::json::parse(body.out);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(Component(h["foot_body"], k), Component(b["foot_body"], k), 1e-12);
    EXPECT_NEAR(Component(h["joints_deg"], k), Component(b["joints_deg"], k), 1e-9);
  }
}

TEST(RobotCliUrdf, TheUrdfCommandWritesThePapersRobot) {
  const std::string out = ::foothold::testing::ScratchPath("written_paper.urdf");
  const CliRun r = RunCli("urdf -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const CliRun fk = RunCli("fk --robot " + out + " --leg LB --joints -10,50,110 --json");
  const CliRun eq1 = RunCli("fk --leg LB --joints -10,50,110 --json");
  ASSERT_EQ(fk.status, 0) << fk.err;
  const auto a = nlohmann::json::parse(fk.out)["foot_body"];
  const auto b = nlohmann::json::parse(eq1.out)["foot_body"];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(Component(a, k), Component(b, k), 1e-12);
  const CliRun bad = RunCli("urdf -o " + ::foothold::testing::ScratchPath("x.xml"));
  EXPECT_EQ(bad.status, 2);
  const CliRun twice = RunCli("urdf -o " + out + " --robot go1");
  EXPECT_EQ(twice.status, 2);
}

TEST(RobotCliUrdf, ABrokenUrdfIsOneLineAndExitOne) {
  const std::string urdf = ::foothold::testing::ScratchPath("broken.urdf");
  FILE* f = std::fopen(urdf.c_str(), "w");
  std::fputs("<robot name='x'><link name='a'>", f);
  std::fclose(f);
  f = std::fopen(::foothold::testing::ScratchPath("broken.stance.yaml").c_str(), "w");
  std::fputs("urdf: broken.urdf\nnominal_joints_deg: [0, 45, -90]\n", f);
  std::fclose(f);
  const CliRun r = RunCli("fk --robot " + urdf + " --leg LF --joints 0,0,0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("broken.urdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not XML"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

// ---------------------------------------------------------------------------------------------
// A URDF alone (docs/ROBOT.md, "A stance from the URDF alone") and `foothold robot`.

// A copy of a shipped URDF, alone in a fresh folder.
std::string BareCopy(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path folder = ::foothold::testing::ScratchPath("bare_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  const fs::path to = folder / (name + ".urdf");
  fs::copy_file(fs::path(::foothold::ShippedRobotsDir()) / (name + ".urdf"), to);
  return to.string();
}

TEST(RobotCliBareUrdf, FkOfABareCopyOfGo1IsGo1s) {
  const std::string urdf = BareCopy("go1");
  for (const char* leg : {"LF", "RB"}) {
    const std::string args = std::string(" --leg ") + leg + " --joints 3,45,-95 --json";
    const CliRun bare = RunCli("fk --robot " + urdf + args);
    const CliRun go1 = RunCli("fk --robot go1" + args);
    ASSERT_EQ(bare.status, 0) << bare.err;
    ASSERT_EQ(go1.status, 0) << go1.err;
    EXPECT_NE(bare.err.find("the stance is proposed from the URDF"), std::string::npos) << bare.err;
    const auto a = nlohmann::json::parse(bare.out)["foot_body"];
    const auto b = nlohmann::json::parse(go1.out)["foot_body"];
    for (int k = 0; k < 3; ++k) EXPECT_EQ(Component(a, k), Component(b, k)) << leg;
  }
  const CliRun ik = RunCli("ik --robot " + urdf + " --leg LF --foot 0.19,0.13,-0.28 --frame body");
  EXPECT_EQ(ik.status, 0) << ik.err;
  // select needs a stance the user stands behind, and says how to write one.
  const CliRun select = RunCli("footholds --center 0,0 --heading 0 --robot " + urdf);
  EXPECT_EQ(select.status, 1);
  EXPECT_NE(select.err.find("--stance-out"), std::string::npos) << select.err;
  EXPECT_EQ(select.out, "");
}

TEST(RobotCliBareUrdf, TheRobotCommandSaysWhatItReadAndWritesAStanceToEdit) {
  const std::string urdf = BareCopy("anymal_c");
  const std::string stance = std::filesystem::path(urdf).replace_extension(".stance.yaml");
  const CliRun r = RunCli("robot " + urdf + " --json --stance-out " + stance);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["stance_proposed"].get<bool>());
  EXPECT_EQ(j["legs"]["LB"]["foot_link"], "LH_FOOT");
  EXPECT_EQ(j["legs"]["LB"]["joints"].size(), 3u);
  EXPECT_EQ(j["legs"]["LB"]["joints"][0]["name"], "LH_HAA");
  EXPECT_NEAR(j["mass_kg"].get<double>(), 52.1, 0.1);
  // Written beside the URDF, the stance is the robot's from now on.
  const CliRun footholds = RunCli("footholds --center 0,0 --heading 0 --json --robot " + urdf);
  ASSERT_EQ(footholds.status, 0) << footholds.err;
  const auto f = nlohmann::json::parse(footholds.out);
  EXPECT_NEAR(f["LF"]["xy"][0].get<double>(),
              j["legs"]["LF"]["default_foothold_B"][0].get<double>(), 1e-4);
  EXPECT_NEAR(f["LF"]["xy"][0].get<double>(), -f["LB"]["xy"][0].get<double>(), 1e-4);
  const CliRun text = RunCli("robot " + urdf);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("stance: '" + stance + "'"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("LH_KFE ["), std::string::npos) << text.out;
}

TEST(RobotCliBareUrdf, BadRobotsAreOneErrorAndWriteNothing) {
  const std::string out = ::foothold::testing::ScratchPath("never.stance.yaml");
  std::filesystem::remove(out);
  const CliRun missing = RunCli("robot nowhere/robot.urdf --stance-out " + out);
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("URDF 'nowhere/robot.urdf': not found"), std::string::npos)
      << missing.err;
  const CliRun paper = RunCli("robot paper --stance-out " + out);
  EXPECT_EQ(paper.status, 2);
  EXPECT_NE(paper.err.find("--stance-out"), std::string::npos) << paper.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CliRun shipped = RunCli("robot go1");
  ASSERT_EQ(shipped.status, 0) << shipped.err;
  EXPECT_NE(shipped.out.find("FL_calf_joint [-161.46, -50.88] deg"), std::string::npos)
      << shipped.out;
}

}  // namespace
