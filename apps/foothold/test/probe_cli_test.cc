// Runs the built `foothold probe` (FOOTHOLD_CLI) on a saved map and checks it against the library.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/feature_vector.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"
#include "foothold_testing/test_clouds.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;

// A plane rising 15 degrees along +y, 2x2 points per 1 cm cell over [0, 3] x [0, 3] m, saved.
class ProbeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const double t = std::tan(DegToRad(15.0));
    PointCloud cloud =
        test::LatticeCloud([&](double, double y) { return 0.1 + t * y; }, 0.0, 0.0, 300, 300, 0.01);
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    map_ = new ElevationMap(BuildElevationMap(cloud, options, "plane").map);
    path_ = ::foothold::testing::ScratchPath("probe_cli_plane.map");
    SaveElevationMap(path_, *map_);
  }
  static void TearDownTestSuite() {
    std::remove(path_.c_str());
    delete map_;
  }
  static ElevationMap* map_;
  static std::string path_;
};
ElevationMap* ProbeCli::map_ = nullptr;
std::string ProbeCli::path_;

TEST_F(ProbeCli, CellAndRadiiAsJson) {
  const CliRun r = RunCli("probe '" + path_ + "' --at 1.234,0.987 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cell"], nlohmann::json::array({123, 98}));
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_EQ(j["points"].get<int>(), 4);
  EXPECT_NEAR(j["elevation"].get<double>(), *map_->elevation({123, 98}), 1e-12);
  ASSERT_EQ(j["radii"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const auto& radius = j["radii"][static_cast<std::size_t>(k)];
    EXPECT_NEAR(radius["radius"].get<double>(), k == 0 ? 0.02 : 0.05, 1e-15);
    EXPECT_TRUE(radius["valid"].get<bool>());
    EXPECT_EQ(radius["points"].get<int>(), k == 0 ? 13 * 4 : 81 * 4);
    EXPECT_NEAR(radius["slope_deg"].get<double>(), 15.0, 1e-9);
    EXPECT_NEAR(radius["concavity_deg"].get<double>(), 90.0, 1e-9);
    EXPECT_NEAR(radius["curvature"].get<double>(), 0.0, 1e-12);
    EXPECT_TRUE(radius["uphill_deg"].is_null());  // no heading given
    EXPECT_NEAR(radius["normal"][1].get<double>(), -std::sin(DegToRad(15.0)), 1e-12);
  }
  EXPECT_FALSE(j.contains("features"));
}

TEST_F(ProbeCli, FeatureVectorWithPose) {
  // Body at (1.5, 1.0) walking along +y (uphill): LF's default foothold is
  // O_c + R(90 deg) (d_l / 2, b + delta_b) = (1.5 - 0.3, 1.0 + 0.48) (docs/ROBOT.md, "The default
  // stance").
  const CliRun r =
      RunCli("probe '" + path_ + "' --at 1.2,1.5 --heading 90 --leg LF --center 1.5,1.0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["features"].size(), 11u);
  EXPECT_EQ(j["feature_names"][8], "distance");
  const Eigen::Vector2d p_d(1.2, 1.48);
  EXPECT_NEAR(j["default_foothold"][0].get<double>(), p_d.x(), 1e-12);
  EXPECT_NEAR(j["default_foothold"][1].get<double>(), p_d.y(), 1e-12);
  const auto xi = ComputeFeatureVector(*map_, {120, 150}, p_d, DegToRad(90.0));
  ASSERT_TRUE(xi.has_value());
  for (int k = 0; k < 11; ++k) {
    EXPECT_NEAR(j["features"][static_cast<std::size_t>(k)].get<double>(), (*xi)(k), 1e-9) << k;
  }
  EXPECT_NEAR((*xi)(kUphill2cm), 105.0, 1e-9);  // 90 + 15: uphill along D
  EXPECT_NEAR((*xi)(kForward), 0.025, 1e-9);    // cell centre 1.505 vs p_d 1.48
  EXPECT_NEAR((*xi)(kLateral), -0.005, 1e-9);   // centre x 1.205 is to the right of +y
  EXPECT_TRUE(j["features_complete"].get<bool>());
}

TEST_F(ProbeCli, InvalidFeaturesAreNull) {
  // Next to the map's edge the f3 circle leaves the map: null, not a number.
  const CliRun r =
      RunCli("probe '" + path_ + "' --at 0.005,1.5 --heading 0 --leg RB --center 0.5,1.6 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["features"][kConcavity2cm].is_null());
  EXPECT_TRUE(j["features"][kConcavity5cm].is_null());
  EXPECT_FALSE(j["features"][kSlope5cm].is_null());
  EXPECT_FALSE(j["features_complete"].get<bool>());
  EXPECT_EQ(j["invalid_reason"], "circle");
  EXPECT_EQ(j["source"], "measured");
  EXPECT_TRUE(j["filled_elevation"].is_null());
}

TEST_F(ProbeCli, FilledAndUnknownCellsSayWhatTheyAre) {
  // A 3 cm hole (filled) and a 30 cm hole (left unknown) in the plane.
  const double t = std::tan(DegToRad(15.0));
  PointCloud cloud =
      test::LatticeCloud([&](double, double y) { return 0.1 + t * y; }, 0.0, 0.0, 100, 100, 0.01);
  std::erase_if(cloud.points, [](const Eigen::Vector3d& p) {
    return (p.head<2>() - Eigen::Vector2d(0.3, 0.3)).norm() < 0.015 ||
           (p.head<2>() - Eigen::Vector2d(0.7, 0.7)).norm() < 0.15;
  });
  MapOptions options;
  options.origin = Eigen::Vector2d(0.0, 0.0);
  const std::string path = ::foothold::testing::ScratchPath("probe_cli_holes.map");
  SaveElevationMap(path, BuildElevationMap(cloud, options, "holes").map);
  const auto probe = [&](const std::string& at) {
    const CliRun r = RunCli("probe '" + path + "' --at " + at + " --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto filled = probe("0.305,0.305");
  EXPECT_EQ(filled["source"], "filled");
  EXPECT_FALSE(filled["valid"].get<bool>());
  EXPECT_TRUE(filled["elevation"].is_null());
  EXPECT_NEAR(filled["filled_elevation"].get<double>(), 0.1 + t * 0.305, 0.01);
  EXPECT_TRUE(filled["invalid_reason"].is_null());  // its features use the filled height
  const auto unknown = probe("0.705,0.705");
  EXPECT_EQ(unknown["source"], "unknown");
  EXPECT_TRUE(unknown["filled_elevation"].is_null());
  EXPECT_EQ(unknown["invalid_reason"], "no_height");
  const CliRun text = RunCli("probe '" + path + "' --at 0.705,0.705");
  EXPECT_NE(text.out.find("unknown"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("features invalid: no_height"), std::string::npos) << text.out;
}

TEST_F(ProbeCli, TextOutput) {
  const CliRun r = RunCli("probe '" + path_ + "' --at 1.234,0.987");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("cell (123, 98)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("slope 15.000 deg"), std::string::npos) << r.out;
}

TEST_F(ProbeCli, Errors) {
  CliRun r = RunCli("probe '" + path_ + "' --at 5.0,1.0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--at"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside the map"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  // Bad option values exit 2.
  r = RunCli("probe '" + path_ + "' --at 1.0,1.0 --heading 0 --leg LF");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--center"), std::string::npos) << r.err;
  r = RunCli("probe '" + path_ + "' --at 1.0,x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--at"), std::string::npos) << r.err;
  r = RunCli("probe '" + path_ + "' --at 1,1 --heading 0 --leg XX --center 1,1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--leg"), std::string::npos) << r.err;
  r = RunCli("probe '" + path_ + "' --at 1,1 --heading nan --leg LF --center 1,1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--heading: 'nan' is not a finite number"), std::string::npos) << r.err;
  r = RunCli("probe '" + path_ + "' --at 1,1 --heading 0 --leg LF --center 1,inf");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--center"), std::string::npos) << r.err;
  r = RunCli("probe /nonexistent/file.map --at 1,1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("/nonexistent/file.map"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace foothold
