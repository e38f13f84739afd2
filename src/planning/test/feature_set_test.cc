// The feature registry and its three sets.
#include "foothold/planning/feature_set.h"

#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "foothold/base/error.h"

namespace foothold {
namespace {

TEST(FeatureSet, PaperIsTheElevenOfEquationTwentyInOrder) {
  const FeatureSet& paper = FeatureSet::Paper();
  ASSERT_EQ(paper.size(), kFeatureCount);  // Eq. 20: 11-dimensional
  for (int k = 0; k < kFeatureCount; ++k) {
    EXPECT_EQ(paper.at(k).name, kFeatureNames[static_cast<std::size_t>(k)]);
    EXPECT_EQ(paper.at(k).paper_symbol, "lambda_" + std::to_string(k + 1));  // Eq. 21
  }
  EXPECT_FALSE(paper.needs_leg_features());
  EXPECT_EQ(paper.name(), "paper");
}

TEST(FeatureSet, ExtendedIsThePaperSetThenTheLegFeatures) {
  const FeatureSet& ext = FeatureSet::Extended();
  ASSERT_EQ(ext.size(), 16);
  for (int k = 0; k < kFeatureCount; ++k) EXPECT_EQ(ext.at(k).name, FeatureSet::Paper().at(k).name);
  const std::vector<std::string> leg{"stance_clearance", "reach_margin", "edge_ahead",
                                     "support_area", "support_margin"};
  for (std::size_t k = 0; k < leg.size(); ++k) {
    EXPECT_EQ(ext.at(kFeatureCount + static_cast<int>(k)).name, leg[k]);
    EXPECT_EQ(ext.at(kFeatureCount + static_cast<int>(k)).group, FeatureGroup::kLeg);
    EXPECT_TRUE(ext.at(kFeatureCount + static_cast<int>(k)).paper_symbol.empty());
  }
  EXPECT_TRUE(ext.needs_leg_features());
  EXPECT_TRUE(ext.Contains(FeatureSet::Paper()));
  EXPECT_FALSE(FeatureSet::Paper().Contains(ext));
}

TEST(FeatureSet, RulesIsTheExtendedSetThenTheThresholdFeatures) {
  const FeatureSet& rules = FeatureSet::Rules();
  ASSERT_EQ(rules.size(), 20);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(rules.at(k).name, FeatureSet::Extended().at(k).name);
  EXPECT_EQ(rules.at(16).name, "stance_collides");
  EXPECT_EQ(rules.at(17).name, "unreachable");
  EXPECT_EQ(rules.at(18).name, "shank_sweep");
  EXPECT_EQ(rules.at(19).name, "distance_steps");
  EXPECT_TRUE(rules.Contains(FeatureSet::Extended()));
  EXPECT_FALSE(FeatureSet::Extended().Contains(rules));
  EXPECT_EQ(&FeatureSet::ByName("rules", "--features"), &rules);
  EXPECT_EQ(&FeatureSet::FromNames(rules.names(), "w"), &rules);
}

// Each threshold feature on both sides of its threshold.
TEST(FeatureSet, RulesFeaturesReadTheirThresholds) {
  FeatureVector xi;
  LegFeatures leg;
  leg.reachable = true;
  const FeatureSet& rules = FeatureSet::Rules();
  const auto value = [&](std::string_view name) {
    return rules.Values({&xi, &leg})(rules.IndexOf(name));
  };
  leg.stance_clearance_m = 0.0;  // the margin kept exactly
  EXPECT_EQ(value("stance_collides"), 0.0);
  leg.stance_clearance_m = -1e-4;
  EXPECT_EQ(value("stance_collides"), 1.0);
  EXPECT_EQ(value("unreachable"), 0.0);
  leg.reachable = false;
  EXPECT_EQ(value("unreachable"), 1.0);
  leg.edge_distance_ahead_m = 0.30;  // no riser within the search range
  EXPECT_EQ(value("shank_sweep"), 0.0);
  leg.edge_distance_ahead_m = 0.10;
  EXPECT_EQ(value("shank_sweep"), 0.0);
  leg.edge_distance_ahead_m = 0.04;
  EXPECT_NEAR(value("shank_sweep"), 0.06, 1e-15);
  xi(kDistanceIndex) = 0.0199;
  EXPECT_EQ(value("distance_steps"), 0.0);
  xi(kDistanceIndex) = 0.02;
  EXPECT_EQ(value("distance_steps"), 1.0);
  xi(kDistanceIndex) = 0.071;
  EXPECT_EQ(value("distance_steps"), 3.0);
  EXPECT_EQ(kFeatureNames[kDistanceIndex], std::string_view("distance"));
}

TEST(FeatureSet, RegistryNamesAreUniqueAndEveryFeatureHasAUnit) {
  std::set<std::string_view> names;
  for (const FeatureDefinition& f : FeatureRegistry()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_TRUE(f.unit == "1" || f.unit == "deg" || f.unit == "m" || f.unit == "m^2") << f.name;
    EXPECT_FALSE(f.description.empty()) << f.name;
    EXPECT_EQ(FindFeature(f.name), &f);
  }
  EXPECT_EQ(FindFeature("nosuch"), nullptr);
}

TEST(FeatureSet, ValuesReadTheRightFieldAndProjectByName) {
  FeatureVector xi;
  for (int k = 0; k < kFeatureCount; ++k) xi(k) = 100.0 + k;
  LegFeatures leg;
  leg.stance_clearance_m = 0.01;
  leg.reach_margin_deg = 12.0;
  leg.edge_distance_ahead_m = 0.3;
  leg.support.area_m2 = 0.05;
  leg.support.com_margin_m = -0.02;
  const Eigen::VectorXd v = FeatureSet::Extended().Values({&xi, &leg});
  ASSERT_EQ(v.size(), 16);
  for (int k = 0; k < kFeatureCount; ++k) EXPECT_EQ(v(k), 100.0 + k);
  EXPECT_EQ(v(11), 0.01);
  EXPECT_EQ(v(12), 12.0);
  EXPECT_EQ(v(13), 0.3);
  EXPECT_EQ(v(14), 0.05);
  EXPECT_EQ(v(15), -0.02);
  const Eigen::VectorXd p = FeatureSet::Extended().Project(v, FeatureSet::Paper());
  EXPECT_EQ(p, FeatureSet::Paper().Values({&xi, nullptr}));
  EXPECT_THROW(FeatureSet::Paper().Project(p, FeatureSet::Extended()), InternalError);
}

TEST(FeatureSet, NamesGiveTheSetOrOneSentenceNamingTheFeature) {
  EXPECT_EQ(&FeatureSet::FromNames(FeatureSet::Paper().names(), "w"), &FeatureSet::Paper());
  EXPECT_EQ(&FeatureSet::FromNames(FeatureSet::Extended().names(), "w"), &FeatureSet::Extended());
  std::vector<std::string> unknown = FeatureSet::Extended().names();
  unknown[12] = "knee_angle";
  try {
    FeatureSet::FromNames(unknown, "weights file 'w.json'");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "weights file 'w.json': feature 13 'knee_angle' is not a known feature (the "
                 "extended set has 'reach_margin' there)");
  }
  unknown[14] = "foo";  // the first unknown is named, with its line
  const std::vector<int> lines{3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  try {
    FeatureSet::FromNames(unknown, "weights file 'w.json'", lines);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "weights file 'w.json' line 15: feature 13 'knee_angle' is not a known feature "
                 "(the extended set has 'reach_margin' there)");
  }
  std::vector<std::string> swapped = FeatureSet::Extended().names();
  std::swap(swapped[11], swapped[12]);
  try {
    FeatureSet::FromNames(swapped, "w");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "w: the features are in no set's order: feature 12 is 'reach_margin' where the "
                 "extended set has 'stance_clearance'");
  }
  std::vector<std::string> short_list = FeatureSet::Extended().names();
  short_list.resize(13);
  try {
    FeatureSet::FromNames(short_list, "w");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "w: the features are in no set's order: the extended set has 16 features, only "
                 "13 are listed (feature 14 'edge_ahead' is missing)");
  }
  EXPECT_EQ(&FeatureSet::ByName("extended", "--features"), &FeatureSet::Extended());
  try {
    FeatureSet::ByName("all", "--features");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--features must be paper, extended or rules, got 'all'");
  }
}

// docs/FEATURES.md's table of the feature sets lists the registry: every row's name, unit and
// symbol in the registry's order, so the page a user reads is the list the code uses.
TEST(FeatureSet, TheDocsTableIsTheRegistry) {
  std::ifstream in(std::string(FOOTHOLD_SOURCE_DIR) + "/docs/FEATURES.md");
  ASSERT_TRUE(in) << "docs/FEATURES.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t at = doc.find("## Feature sets");
  ASSERT_NE(at, std::string::npos);
  // Rows "| k | `name` | unit | group | symbol | meaning |": cells split on '|' (std::regex is
  // avoided: GCC 12 warns inside <regex> under the sanitizer build's flags).
  std::vector<std::vector<std::string>> rows;
  const std::string section = doc.substr(at, doc.find("\n## ", at + 3) - at);
  std::istringstream lines(section);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| ", 0) != 0 || line.find("| `") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::size_t from = 1;
    for (std::size_t bar; (bar = line.find('|', from)) != std::string::npos; from = bar + 1) {
      std::string cell = line.substr(from, bar - from);
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(' ') + 1);
      cells.push_back(cell);
    }
    if (cells.size() == 6 && !cells[0].empty() &&
        std::isdigit(static_cast<unsigned char>(cells[0][0]))) {
      rows.push_back(cells);
    }
  }
  const auto registry = FeatureRegistry();
  ASSERT_EQ(rows.size(), registry.size());
  const char* groups[] = {"terrain", "position", "leg"};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const FeatureDefinition& f = registry[k];
    EXPECT_EQ(rows[k][0], std::to_string(k + 1));
    EXPECT_EQ(rows[k][1], "`" + std::string(f.name) + "`");
    EXPECT_EQ(rows[k][2], f.unit) << f.name;
    EXPECT_EQ(rows[k][3], groups[static_cast<int>(f.group)]) << f.name;
    EXPECT_EQ(rows[k][4], f.paper_symbol.empty() ? "-" : std::string(f.paper_symbol)) << f.name;
  }
}

}  // namespace
}  // namespace foothold
