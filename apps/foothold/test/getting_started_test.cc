// docs/GETTING_STARTED.md as a test: its ```bash blocks run, in order, in a scratch folder with
// FOOTHOLD_DATA set to the test data folder and the built `foothold` first on PATH; every command
// must succeed and every --png file it names must exist.
// GCC 12 with the sanitizers warns of uninitialised members inside std::regex that are
// initialised (a known false positive of sanitized builds); the release build keeps the warning.
#if defined(__SANITIZE_ADDRESS__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

// The contents of the ```bash blocks of `markdown`, in order.
std::vector<std::string> BashBlocks(const std::string& markdown) {
  std::vector<std::string> blocks;
  std::istringstream in(markdown);
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```bash") {
      inside = true;
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      blocks.push_back(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  EXPECT_FALSE(inside) << "an unclosed ```bash block";
  return blocks;
}

TEST(GettingStarted, EveryCommandRunsAndWritesItsPngs) {
  const std::string cloud =
      std::string(FOOTHOLD_SHARED_DATA_DIR) + "/plane_seg/anymal_ori_entrance_stair_climb_06.pcd";
  if (!fs::exists(cloud)) GTEST_SKIP() << "test data not found: " << cloud;
  std::ifstream in(std::string(FOOTHOLD_SOURCE_DIR) + "/docs/GETTING_STARTED.md");
  ASSERT_TRUE(in.good());
  std::stringstream doc;
  doc << in.rdbuf();
  const std::vector<std::string> blocks = BashBlocks(doc.str());
  ASSERT_GE(blocks.size(), 5u);

  const fs::path dir = testing::ScratchDir() / "getting_started";
  fs::create_directories(dir);
  std::string script = "set -eu\n";
  for (const std::string& b : blocks) script += b;
  // The doc's commands name `foothold`; a `build/foothold` would also be this program.
  script = std::regex_replace(script, std::regex("build/foothold"), "foothold");
  const fs::path script_path = dir / "getting_started.sh";
  std::ofstream(script_path) << script;
  const std::string cli_dir = fs::path(FOOTHOLD_CLI).parent_path().string();
  const std::string cmd = "cd '" + dir.string() + "' && FOOTHOLD_DATA='" +
                          std::string(FOOTHOLD_SHARED_DATA_DIR) + "' PATH='" + cli_dir +
                          "':\"$PATH\" bash '" + script_path.string() + "' > run.log 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream log(dir / "run.log");
  std::stringstream log_text;
  log_text << log.rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log_text.str();

  const std::regex png(R"(--png\s+(\S+\.png))");
  int pngs = 0;
  for (std::sregex_iterator it(script.begin(), script.end(), png), end; it != end; ++it) {
    const fs::path file = dir / (*it)[1].str();
    EXPECT_TRUE(fs::exists(file)) << file;
    if (fs::exists(file)) {
      EXPECT_GT(fs::file_size(file), 1000u) << file;
    }
    ++pngs;
  }
  EXPECT_GE(pngs, 4);
  EXPECT_TRUE(fs::exists(dir / "stairs_select.json"));
}

}  // namespace
}  // namespace foothold
