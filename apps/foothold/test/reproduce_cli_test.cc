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
  EXPECT_EQ(j["model"], "both");
  EXPECT_LT(j["table6_max_error_m"].get<double>(), 0.005);  // Table 6 rounds to 1 cm
  EXPECT_LT(j["eq1_dh_max_difference_m"].get<double>(), 1e-12);
  // The four strategies of the linear cost and rect with the boosted one.
  EXPECT_EQ(j["failure_rates"].size(), 5u);
  for (const char* bar : {"static", "line", "rect", "rect (boosted)", "rect+check"}) {
    ASSERT_TRUE(j["failure_rates"].contains(bar)) << bar;
    const double rate = j["failure_rates"][bar];
    EXPECT_TRUE(rate == 0.0 || rate == 0.5 || rate == 1.0) << bar << " " << rate;  // of 2 trials
  }
  for (const char* set : {"paper", "extended"}) {
    for (const char* model : {"linear", "boosted"}) {
      for (const char* leg : {"LF", "RF", "LB", "RB"}) {
        const auto& r = j["table5"][set][model][leg];
        EXPECT_EQ(r["groups"], 10) << set << model << leg;
        for (const char* key : {"train_accuracy", "cv_accuracy"}) {
          ASSERT_TRUE(r[key].is_number()) << set << model << leg << key;
          EXPECT_GE(r[key].get<double>(), 0.0);
          EXPECT_LE(r[key].get<double>(), 1.0);
        }
        EXPECT_EQ(r.contains("C"), std::string(model) == "linear");
        EXPECT_EQ(r.contains("importance"), std::string(model) == "boosted");
      }
    }
  }
}

// Fig. 16's table: `strategies` rows, the paper's rates for the linear ones; the paired table:
// `pairs` rows.
void ExpectFailureTables(const std::string& failures, const std::string& paired,
                         std::size_t strategies, std::size_t pairs) {
  EXPECT_EQ(Between(failures, "<tr>", "</tr>").size(), 1u + strategies);
  EXPECT_EQ(Between(paired, "<tr>", "</tr>").size(), 1u + pairs);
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
  // Per leg the learned W, Table 4 and the boosted importance.
  EXPECT_EQ(Between(tables[1], "<th>", "</th>").size(), 1u + 4u * 3u);
  EXPECT_NE(tables[1].find("<th>LF boosted importance</th>"), std::string::npos);
  for (std::size_t t : {2u, 3u}) {  // Table 5: both models side by side
    EXPECT_NE(tables[t].find("<th>linear cross-validated</th><th>boosted train</th>"),
              std::string::npos);
    EXPECT_EQ(Between(tables[t], "<td>", "</td>").size(), 4u * 8u);
  }
  ExpectFailureTables(tables[4], tables[5], 5, 4);  // 3 consecutive pairs, rect vs rect (boosted)
  for (const char* paper : {"<td>69 %</td>", "<td>28 %</td>", "<td>5 %</td>"}) {
    EXPECT_NE(tables[4].find(paper), std::string::npos) << paper;  // Section 6.2
  }
  const std::size_t boosted_row = tables[4].find("<td>rect (boosted)</td>");
  ASSERT_NE(boosted_row, std::string::npos);
  EXPECT_NE(tables[4].find("<td>- (not in the paper)</td>", boosted_row), std::string::npos);
  EXPECT_NE(tables[5].find("<td>rect vs rect (boosted)</td>"), std::string::npos);
}

// The boosted ranker's accuracy in reproduce's JSON is the one `foothold evaluate` computes from
// the labels with the model file reproduce wrote; the same model on the labels in reversed order
// gets at most the pairs it got wrong: the number comes from the labels, not a constant.
void ExpectBoostedAccuracyFromTheLabels(const fs::path& dir, const std::string& summary) {
  const auto j = nlohmann::json::parse(summary);
  const auto eval = RunCli("evaluate '" + (dir / "labels.jsonl").string() + "' --weights '" +
                           (dir / "weights_boosted.json").string() + "' --json");
  ASSERT_EQ(eval.status, 0) << eval.err;
  const auto e = nlohmann::json::parse(eval.out);
  std::ostringstream reversed;
  std::istringstream labels(ReadFile(dir / "labels.jsonl"));
  for (std::string row; std::getline(labels, row);) {
    auto g = nlohmann::json::parse(row);
    std::reverse(g["order"].begin(), g["order"].end());
    reversed << g.dump() << "\n";
  }
  const fs::path reversed_path = dir.parent_path() / "reversed.jsonl";
  std::ofstream(reversed_path) << reversed.str();
  const auto flipped = RunCli("evaluate '" + reversed_path.string() + "' --weights '" +
                              (dir / "weights_boosted.json").string() + "' --json");
  ASSERT_EQ(flipped.status, 0) << flipped.err;
  const auto f = nlohmann::json::parse(flipped.out);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    const double train = j["table5"]["extended"]["boosted"][leg]["train_accuracy"];
    EXPECT_EQ(e["legs"][leg]["accuracy"].get<double>(), train) << leg;
    EXPECT_GT(train, 0.5) << leg;
    EXPECT_LE(f["legs"][leg]["correct"].get<int>(),
              e["legs"][leg]["pairs"].get<int>() - e["legs"][leg]["correct"].get<int>())
        << leg;
  }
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
  ExpectBoostedAccuracyFromTheLabels(first, run.out);
  const std::string page = ReadFile(first / "index.html");
  ExpectTablesFilled(page);
  ExpectFiguresInlineWithTheirPngs(first, page);
  ExpectDeviationLinks(first, page);
  const auto again = RunCli("reproduce --out '" + second.string() + "'" + kShortRun);
  ASSERT_EQ(again.status, 0) << again.err;
  // The text output: Table 5 of both sets with the models side by side, Fig. 16's five rows.
  const std::string columns =
      "leg  groups  linear train  linear cross-validated  boosted train  boosted cross-validated";
  EXPECT_NE(again.out.find("Table 5, paper features"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("Table 5, extended features"), std::string::npos) << again.out;
  EXPECT_EQ(Between(again.out, columns, "\n").size(), 2u) << again.out;
  for (const char* row :
       {"\nstatic ", "\nline ", "\nrect ", "\nrect (boosted) ", "\nrect+check "}) {
    EXPECT_NE(again.out.find(row), std::string::npos) << row << again.out;
  }
  EXPECT_EQ(ReadFile(second / "index.html"), page);
  for (const auto& entry : fs::directory_iterator(first.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos);
  }
}

// --model boosted alone: no linear cost, so Table 4 has Table 4's weights and the boosted
// importance only, Table 5 the boosted columns, and the walk static and rect (boosted).
TEST(Reproduce, BoostedAloneHasNoLinearColumns) {
  const fs::path dir = fs::path(ScratchPath("reproduce_boosted"));
  const auto run = RunCli("reproduce --out '" + dir.string() +
                          "' --model boosted --trials 1 --groups 10 --seed 7 --quiet --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["model"], "boosted");
  EXPECT_EQ(j["failure_rates"].size(), 2u);
  EXPECT_TRUE(j["failure_rates"].contains("static"));
  EXPECT_TRUE(j["failure_rates"].contains("rect (boosted)"));
  EXPECT_FALSE(j["table5"]["extended"].contains("linear"));
  EXPECT_EQ(j["table5"]["extended"]["boosted"]["RB"]["groups"], 10);
  EXPECT_FALSE(fs::exists(dir / "weights_linear.json"));
  EXPECT_TRUE(fs::exists(dir / "weights_boosted.json"));
  const std::string page = ReadFile(dir / "index.html");
  const auto tables = Between(page, "<table>", "</table>");
  ASSERT_EQ(tables.size(), 6u);
  EXPECT_EQ(Between(tables[1], "<th>", "</th>").size(), 1u + 4u * 2u);
  EXPECT_EQ(tables[1].find("learned W"), std::string::npos);
  EXPECT_EQ(tables[2].find("linear"), std::string::npos);
  ExpectFailureTables(tables[4], tables[5], 2, 1);
  EXPECT_NE(tables[5].find("<td>static vs rect (boosted)</td>"), std::string::npos);
}

TEST(ReproduceOptions, AnUnknownModelIsOneSentence) {
  const fs::path out = ScratchPath("reproduce_bad_model");
  const auto r = RunCli("reproduce --quiet --out '" + out.string() + "' --model tree");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "foothold: error: --model: unknown model 'tree'; give linear, boosted or both\n");
  EXPECT_FALSE(fs::exists(out));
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
