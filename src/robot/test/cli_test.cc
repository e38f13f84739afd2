// Runs the built `foothold` program (FOOTHOLD_CLI) for fk, ik and footholds.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold_testing/cli_run.h"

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

}  // namespace
