// `foothold compare-maps` run as the built program: two maps of the test floor compared cell by
// cell.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "foothold/perception/map_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

std::string Saved(const std::string& name, const ElevationMap& map) {
  const std::string path = ScratchPath(name);
  SaveElevationMap(path, map);
  return path;
}

// The floor against the floor raised by 3 cm beyond x = 2 m: the cells beyond disagree, the
// others agree, and the region counts only its own.
TEST(CompareMapsCli, CountsAgreeingCellsAndTheRegion) {
  const std::string flat =
      Saved("compare_flat.map", test::MapOfFunction([](double, double) { return 0.0; }));
  const std::string raised =
      Saved("compare_raised.map",
            test::MapOfFunction([](double x, double) { return x >= 2.0 ? 0.03 : 0.0; }));
  CliRun r = RunCli("compare-maps '" + flat + "' '" + raised + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reference_cells"].get<int>(), 300 * 200);
  EXPECT_EQ(j["shared_cells"].get<int>(), 300 * 200);
  EXPECT_EQ(j["agreeing_cells"].get<int>(), 200 * 200);
  EXPECT_NEAR(j["mean_error_m"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(j["max_abs_error_m"].get<double>(), 0.03, 1e-12);
  r = RunCli("compare-maps '" + flat + "' '" + raised + "' --region 2,3,0,2 --tolerance 0.05");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("20000 of the 20000 shared cells (100 %) lie within 0.05 m"),
            std::string::npos)
      << r.out;
}

TEST(CompareMapsCli, BadOptionsAndGridsAreErrors) {
  const std::string flat =
      Saved("compare_bad.map", test::MapOfFunction([](double, double) { return 0.0; }));
  CliRun r = RunCli("compare-maps '" + flat + "' '" + flat + "' --region 1,0,0,1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("region"), std::string::npos) << r.err;
  r = RunCli("compare-maps '" + flat + "' '" + flat + "' --region 1,2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--region"), std::string::npos) << r.err;
  r = RunCli("compare-maps '" + flat + "' '" + flat + "' --tolerance 0");
  EXPECT_EQ(r.status, 2);
  // A grid off the other's lattice: one sentence, exit 1.
  ElevationMap shifted = test::MapOfFunction([](double, double) { return 0.0; });
  GridGeometry g = shifted.geometry();
  g.origin.x() += 0.005;
  const std::string off = Saved("compare_off.map", ElevationMap(g, 0.0));
  r = RunCli("compare-maps '" + flat + "' '" + off + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("the maps do not share a grid"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace foothold
