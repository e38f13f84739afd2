// foothold reproduce: a short run (2 trials per strategy, 10 expert groups per leg) fills every
// table and writes every image the page shows; the page is the same bytes for the same seed;
// bad options are usage errors that write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/output/image.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every substring of `text` between `open` and `close`, in order.
std::vector<std::string> Between(const std::string& text, const std::string& open,
                                 const std::string& close) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while ((at = text.find(open, at)) != std::string::npos) {
    const std::size_t end = text.find(close, at + open.size());
    if (end == std::string::npos) break;
    out.push_back(text.substr(at + open.size(), end - at - open.size()));
    at = end + close.size();
  }
  return out;
}

const char* kShortRun = " --trials 2 --groups 10 --seed 7 --quiet";

void ExpectSummary(const std::string& out) {
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["trials_per_strategy"], 2);
  EXPECT_EQ(j["groups_per_leg"], 10);
  EXPECT_LT(j["table6_max_error_m"].get<double>(), 0.005);  // Table 6 rounds to 1 cm
  EXPECT_LT(j["eq1_dh_max_difference_m"].get<double>(), 1e-12);
  EXPECT_EQ(j["failure_rates"].size(), 4u);
}

void ExpectTablesFilled(const std::string& page) {
  const auto tables = Between(page, "<table>", "</table>");
  // Table 6, Table 4, Table 5 twice, the failure rates, the paired comparisons.
  ASSERT_EQ(tables.size(), 6u);
  for (const std::string& table : tables) {
    const auto rows = Between(table, "<tr>", "</tr>");
    EXPECT_GE(rows.size(), 2u) << table;  // the header and at least one row
    EXPECT_EQ(table.find("<td></td>"), std::string::npos) << table;
  }
  EXPECT_EQ(Between(tables[0], "<td>", "</td>").size(), 4u * 5u);  // Table 6: 4 legs
  EXPECT_NE(tables[0].find("<td>(198, 173)</td><td>(198, 173)</td>"), std::string::npos);
  EXPECT_NE(tables[0].find("<td>(99, 113)</td><td>(99, 113)</td>"), std::string::npos);
  EXPECT_EQ(Between(tables[1], "<tr>", "</tr>").size(), 1u + 11u);  // 11 features of Eq. 20
  EXPECT_EQ(Between(tables[4], "<tr>", "</tr>").size(), 1u + 4u);   // 4 strategies
  for (const char* paper : {"<td>69 %</td>", "<td>28 %</td>", "<td>5 %</td>"}) {
    EXPECT_NE(tables[4].find(paper), std::string::npos) << paper;  // Section 6.2
  }
  EXPECT_EQ(Between(tables[5], "<tr>", "</tr>").size(), 1u + 3u);  // 3 consecutive pairs
}

// Every figure is inline SVG with its text, linking its PNG file beside the page; the MuJoCo
// pictures (renderings, not drawings) are PNGs the page shows as images.
void ExpectFiguresInlineWithTheirPngs(const fs::path& dir, const std::string& page) {
  const auto links = Between(page, "<a href=\"", "\"");
  const std::vector<std::string> expected{
      "elevation.png",          "cost_map.png",           "cost_map_zoom.png",
      "cost_map_paper.png",     "fig12_top.png",          "fig12_side.png",
      "fig13_top.png",          "fig13_side.png",         "fig14_body_angles.png",
      "fig15_foot_heights.png", "fig16_failure_rates.png"};
  for (const std::string& name : expected) {
    EXPECT_NE(std::find(links.begin(), links.end(), name), links.end()) << name;
    const fs::path file = dir / name;
    ASSERT_TRUE(fs::exists(file)) << name;
    const foothold::Image image = foothold::Image::LoadPng(file.string());
    EXPECT_GE(image.width(), 300) << name;
    EXPECT_GE(image.height(), 300) << name;
  }
  EXPECT_EQ(Between(page, "<svg role=\"img\"", "</svg>").size(), expected.size());
  for (const char* text : {">Fig. 16: failures, 2 trials each</text>", ">t1</text>",
                           ">normalised cost</text>", ">elevation [m]</text>"}) {
    EXPECT_NE(page.find(text), std::string::npos) << text;
  }
  for (const std::string& src : Between(page, "<img src=\"", "\"")) {
    EXPECT_NE(src.find("_mujoco.png"), std::string::npos) << src;
    EXPECT_TRUE(fs::exists(dir / src)) << src;
  }
  // Nothing is loaded from the network: the only URLs are the SVG's XML namespaces.
  for (std::size_t at = page.find("http"); at != std::string::npos;
       at = page.find("http", at + 1)) {
    const std::string_view url = std::string_view(page).substr(at, 30);
    EXPECT_TRUE(url.starts_with("http://www.w3.org/2000/svg") ||
                url.starts_with("http://www.w3.org/1999/xlink"))
        << url;
  }
  EXPECT_EQ(page.find("<script"), std::string::npos);
}

void ExpectDeviationLinks(const fs::path& dir, const std::string& page) {
  std::vector<std::string> docs;
  for (const std::string& href : Between(page, "<a href=\"", "\"")) {
    EXPECT_TRUE(fs::exists(dir / href)) << href;
    if (!href.ends_with(".png")) docs.push_back(href);
  }
  ASSERT_GE(docs.size(), 4u);
  for (const std::string& href : docs) EXPECT_NE(href.find("docs/"), std::string::npos) << href;
}

// The demo's page says why Table 4's weights score about chance beside the paper's 93 %, and
// draws its four figures inline.
TEST(Demo, ThePageExplainsTable4AtChanceAndInlinesItsFigures) {
  const fs::path dir = fs::path(ScratchPath("demo_page"));
  const auto run = RunCli("demo --out '" + dir.string() + "' --groups 10 --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string page = ReadFile(dir / "index.html");
  EXPECT_NE(page.find("<th>Table 4 weights on these labels</th>"), std::string::npos);
  for (const char* why :
       {"Why Table 4&#39;s weights score about 50 % here beside the paper&#39;s 93 %",
        "units and a scaling the paper does not state",
        "their forward weights are positive for all four legs",
        "RB&#39;s distance weight is negative"}) {
    EXPECT_NE(page.find(why), std::string::npos) << why;
  }
  EXPECT_EQ(Between(page, "<svg role=\"img\"", "</svg>").size(), 4u);
  EXPECT_NE(page.find(">robot paper, body centre ("), std::string::npos);
}

// One short run checked in full, then a second one beside it: the same bytes of the page.
TEST(Reproduce, ShortRunFillsThePageAndRepeatsIt) {
  const fs::path first = fs::path(ScratchPath("reproduce")) / "a";
  const fs::path second = fs::path(ScratchPath("reproduce")) / "b";
  fs::create_directories(first.parent_path());
  const auto run = RunCli("reproduce --out '" + first.string() + "'" + kShortRun + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  ExpectSummary(run.out);
  const std::string page = ReadFile(first / "index.html");
  ExpectTablesFilled(page);
  ExpectFiguresInlineWithTheirPngs(first, page);
  ExpectDeviationLinks(first, page);
  const auto again = RunCli("reproduce --out '" + second.string() + "'" + kShortRun);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(ReadFile(second / "index.html"), page);
  for (const auto& entry : fs::directory_iterator(first.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos);
  }
}

TEST(ReproduceOptions, BadOptionsWriteNothing) {
  const fs::path out = ScratchPath("reproduce_bad");
  for (const std::string& bad : {std::string("--trials 0"), std::string("--trials -3"),
                                 std::string("--groups 5"), std::string("--seed -1")}) {
    const auto r = RunCli("reproduce --quiet --out '" + out.string() + "' " + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find(bad.substr(0, bad.find(' '))), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  const auto missing = RunCli("reproduce --trials 2");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("--out"), std::string::npos) << missing.err;
}

TEST(ReproduceOptions, RefusesAFolderThatIsNotEmpty) {
  const fs::path out = ScratchPath("reproduce_full");
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "mine\n";
  const auto r = RunCli("reproduce --quiet --trials 1 --groups 10 --out '" + out.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(out / "keep.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
}

TEST(ReproduceOptions, AFailureLeavesNothing) {
  const fs::path file = ScratchPath("reproduce_parent_is_a_file");
  std::ofstream(file) << "x\n";
  const auto r =
      RunCli("reproduce --quiet --trials 1 --groups 10 --out '" + (file / "out").string() + "'");
  EXPECT_EQ(r.status, 1) << r.err;
  for (const auto& entry : fs::directory_iterator(file.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos);
  }
}

}  // namespace
