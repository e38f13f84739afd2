// Where the shipped data is found (shipped_data.h): the order of the places searched, the
// environment override, and the build tree.
#include "foothold/base/shipped_data.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;
using ::foothold::testing::ScratchPath;

// A file below a scratch share folder, created.
std::string MakeShareFile(const std::string& share, const std::string& item) {
  const fs::path path = fs::path(share) / item;
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "{}\n";
  return path.string();
}

TEST(ShippedData, ThisTestRunsFromTheBuildTree) {
  const std::string module = LoadedModulePath();
  ASSERT_FALSE(module.empty());
  EXPECT_TRUE(fs::path(module).is_absolute()) << module;
  EXPECT_EQ(fs::path(module).filename(), "base_test");  // the executable: static libraries
  EXPECT_TRUE(RunningFromBuildTree()) << module;
}

TEST(ShippedData, PlacesAreSearchedInTheDocumentedOrder) {
  ASSERT_EQ(::unsetenv(kShareDirVariable), 0);
  const std::string build_file = MakeShareFile(ScratchPath("source_tree"), "weights/default.json");
  const auto places = ShippedDataPlaces("weights/default.json", build_file);
  ASSERT_GE(places.size(), 3u);
  // The build tree's copy first (this test runs from the build tree), then beside the module.
  EXPECT_EQ(places[0].origin, ShippedDataOrigin::kBuildTree);
  EXPECT_EQ(places[0].path, build_file);
  const fs::path module_dir = fs::path(LoadedModulePath()).parent_path();
  EXPECT_EQ(places[1].origin, ShippedDataOrigin::kModule);
  EXPECT_EQ(places[1].path, (module_dir / "share/foothold/weights/default.json").string());
  EXPECT_EQ(places[2].path,
            (module_dir.parent_path() / "share/foothold/weights/default.json").string());
  EXPECT_EQ(places.back().origin, ShippedDataOrigin::kConfigured);
  const auto found = FindShippedData("weights/default.json", build_file);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->path, build_file);
  // Nothing anywhere: none found, and the message names every place.
  EXPECT_FALSE(FindShippedData("no/such/item", "").has_value());
  const std::string text = ShippedDataPlacesText("no/such/item", "");
  EXPECT_NE(text.find((module_dir / "share/foothold/no/such/item").string()), std::string::npos)
      << text;
  EXPECT_NE(text.find("(the configured prefix)"), std::string::npos) << text;
}

TEST(ShippedData, TheEnvironmentVariableComesFirst) {
  const std::string share = ScratchPath("moved_share");
  const std::string file = MakeShareFile(share, "robots/go1.urdf");
  const std::string build_file = MakeShareFile(ScratchPath("source_tree2"), "robots/go1.urdf");
  ASSERT_EQ(::setenv(kShareDirVariable, share.c_str(), 1), 0);
  const auto found = FindShippedData("robots/go1.urdf", build_file);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->path, file);
  EXPECT_EQ(found->origin, ShippedDataOrigin::kEnvironment);
  EXPECT_EQ(ShippedDataOriginText(found->origin), "FOOTHOLD_SHARE_DIR");
  // An item the folder lacks is looked for in the next places.
  EXPECT_EQ(FindShippedData("robots/go1.urdf", build_file)->path, file);
  fs::remove(file);
  EXPECT_EQ(FindShippedData("robots/go1.urdf", build_file)->path, build_file);
  ASSERT_EQ(::unsetenv(kShareDirVariable), 0);
}

TEST(ShippedData, APackageFolderIsSearchedAfterTheModule) {
  const std::string share = ScratchPath("package_share");
  const std::string file = MakeShareFile(share, "weights/default.json");
  RegisterPackageShareDir(share);
  const auto places = ShippedDataPlaces("weights/default.json", "");
  ASSERT_GE(places.size(), 2u);
  EXPECT_EQ(places[places.size() - 2].origin, ShippedDataOrigin::kPackage);
  EXPECT_EQ(FindShippedData("weights/default.json", "")->path, file);
  RegisterPackageShareDir("");
}

}  // namespace
}  // namespace foothold
