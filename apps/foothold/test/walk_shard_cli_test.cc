// Runs the built `foothold` program (FOOTHOLD_CLI) for `walk --shard` and `walk-merge`: merged
// shards give the bytes of one run, and bad options and bad shard files are refused with
// nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;
using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

// walk with `args` and --shard `shard` (none: the whole run) into `out`; checks it succeeded.
void Walk(const std::string& args, const std::string& shard, const std::string& out) {
  std::ostringstream command;
  command << "walk " << args << (shard.empty() ? "" : " --shard ") << shard << " --quiet --out "
          << Quote(out);
  const CliRun r = RunCli(command.str());
  ASSERT_EQ(r.status, 0) << shard << "\n" << r.err;
}

// Two strategies over the step, 5 trials, on the one scan before the walk: the shortest walks
// with failures of both strategies and a paired comparison.
constexpr const char* kWalk = "--strategy static,rect --trials 5 --map prior --threads 2";

TEST(WalkShardCli, MergingTwoOrThreeShardsGivesTheBytesOfOneRun) {
  const fs::path dir = ScratchPath("walk_shard_equal");
  Walk(kWalk, "", (dir / "one").string());
  for (const char* shard : {"0/2", "1/2"}) Walk(kWalk, shard, (dir / "two").string());
  for (const char* k : {"0", "1", "2"}) {
    Walk(kWalk, std::string(k) + "/3", (dir / ("three_" + std::string(k))).string());
  }
  // A shard file records the shard, the run's keys and its trials: i mod 3 = 1.
  std::ifstream in(dir / "three_1" / "shard-1-of-3.json");
  const auto shard = nlohmann::json::parse(in);
  EXPECT_EQ(shard["shard"]["index"], 1);
  EXPECT_EQ(shard["shard"]["count"], 3);
  EXPECT_EQ(shard["seed"], 1);
  EXPECT_EQ(shard["trials_per_strategy"], 5);
  EXPECT_EQ(shard["strategy_names"], nlohmann::json({"static", "rect"}));
  EXPECT_EQ(shard["map"], "prior");
  EXPECT_EQ(shard["weights_hash"].get<std::string>().rfind("fnv1a64:", 0), 0u);
  std::vector<int> indices;
  for (const auto& t : shard["trials"]) indices.push_back(t["index"].get<int>());
  EXPECT_EQ(indices, (std::vector<int>{1, 4, 1, 4}));

  const CliRun two = RunCli("walk-merge " + Quote((dir / "two").string()) + " --out " +
                            Quote((dir / "merged2").string()));
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(two.out.find("merged 2 shards: 5 trials per strategy, seed 1"), std::string::npos);
  const CliRun three = RunCli(
      "walk-merge " + Quote((dir / "three_2").string()) + " " + Quote((dir / "three_0").string()) +
      " " + Quote((dir / "three_1").string()) + " --out " + Quote((dir / "merged3").string()));
  ASSERT_EQ(three.status, 0) << three.err;
  for (const char* file : {"trials.json", "fig14_body_angles.png", "fig15_foot_heights.png",
                           "fig16_failure_rates.png"}) {
    const std::string one = ReadBytes(dir / "one" / file);
    EXPECT_GT(one.size(), 1000u) << file;
    EXPECT_TRUE(one == ReadBytes(dir / "merged2" / file)) << file << " of 2 shards differs";
    EXPECT_TRUE(one == ReadBytes(dir / "merged3" / file)) << file << " of 3 shards differs";
  }
  const auto all = nlohmann::json::parse(ReadBytes(dir / "one" / "trials.json"));
  EXPECT_EQ(all["trials"].size(), 10u);
  EXPECT_FALSE(all.contains("wall_time_s"));
  EXPECT_FALSE(all.contains("threads"));
}

TEST(WalkShardCli, BadShardOptionsNameTheOptionAndWriteNothing) {
  const std::string out = ScratchPath("walk_shard_bad_option");
  const std::string base = "walk --strategy static --trials 2 --out " + Quote(out);
  for (const char* bad : {"2", "a/b", "2/2", "0/0", "-1/2", "3/2", "0/3", "1/2/3", "0/ 2"}) {
    const CliRun r = RunCli(base + " --shard '" + bad + "'");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
  }
  const CliRun no_out = RunCli("walk --strategy static --trials 2 --shard 0/2");
  EXPECT_EQ(no_out.status, 2);
  EXPECT_NE(no_out.err.find("--shard needs --out"), std::string::npos) << no_out.err;
  const CliRun zero = RunCli(base + " --trials 0 --shard 0/2");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--trials"), std::string::npos) << zero.err;
  EXPECT_FALSE(fs::exists(out));
}

// The shards 0/2 (trials 0, 2) and 1/2 (trial 1) of a short walk on flat ground, made once per
// test.
fs::path CheapShards(const std::string& name) {
  const fs::path dir = ScratchPath(name);
  const char* walk = "--terrain flat --strategy static --trials 3 --map exact --noise none";
  for (const char* shard : {"0/2", "1/2"}) Walk(walk, shard, (dir / "shards").string());
  return dir;
}

// walk-merge of `folders` fails with `status`, its message holding every one of `needles`, and
// writes nothing.
void ExpectMergeFails(const std::vector<fs::path>& folders, int status,
                      const std::vector<std::string>& needles) {
  const fs::path out = ScratchPath("walk_merge_refused_out");
  std::ostringstream args;
  args << "walk-merge";
  for (const fs::path& f : folders) args << " " << Quote(f.string());
  args << " --out " << Quote(out.string());
  const CliRun r = RunCli(args.str());
  EXPECT_EQ(r.status, status) << r.err;
  for (const std::string& needle : needles) {
    EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " not in: " << r.err;
  }
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "merge wrote " << out;
}

// A copy of shard file `from` into `folder`, its JSON changed by `edit`.
template <class Edit>
fs::path EditedCopy(const fs::path& from, const fs::path& folder, Edit edit) {
  auto j = nlohmann::ordered_json::parse(ReadBytes(from));
  edit(j);
  const fs::path to = folder / from.filename();
  WriteBytes(to, j.dump(1) + "\n");
  return to;
}

TEST(WalkShardCli, MergeRefusesShardsOfDifferentRuns) {
  const fs::path dir = CheapShards("walk_merge_runs");
  const fs::path shard1 = dir / "shards" / "shard-1-of-2.json";
  const fs::path seed = EditedCopy(shard1, dir / "seed", [](auto& j) { j["seed"] = 7; });
  const fs::path zero = dir / "zero";
  fs::create_directories(zero);
  fs::copy_file(dir / "shards" / "shard-0-of-2.json", zero / "shard-0-of-2.json");
  ExpectMergeFails({zero, dir / "seed"}, 1,
                   {"come from different runs", "\"seed\" 1 and 7", seed.string()});
  EditedCopy(shard1, dir / "noise", [](auto& j) { j["noise"] = "range"; });
  ExpectMergeFails({zero, dir / "noise"}, 1, {"\"noise\" \"none\" and \"range\""});
  EditedCopy(shard1, dir / "weights", [](auto& j) { j["weights"] = "paper"; });
  ExpectMergeFails({zero, dir / "weights"}, 1, {"\"weights\" \"default\" and \"paper\""});
  // Both shards record weights other than those --weights default names now.
  for (const char* name : {"shard-0-of-2.json", "shard-1-of-2.json"}) {
    EditedCopy(dir / "shards" / name, dir / "hash",
               [](auto& j) { j["weights_hash"] = "fnv1a64:0123456789abcdef"; });
  }
  ExpectMergeFails({dir / "hash"}, 1,
                   {"weights 'default' are not the weights the shards ran with"});
}

TEST(WalkShardCli, MergeRefusesDuplicateAndMissingShards) {
  const fs::path dir = CheapShards("walk_merge_set");
  const fs::path zero = dir / "zero";
  fs::create_directories(zero);
  fs::copy_file(dir / "shards" / "shard-0-of-2.json", zero / "shard-0-of-2.json");
  ExpectMergeFails({dir / "shards", zero}, 1, {"shard 0 of 2 is given twice"});
  ExpectMergeFails({zero}, 1, {"shard 1 of 2 is missing"});
  // Shard 1 of the same run split in three.
  EditedCopy(dir / "shards" / "shard-1-of-2.json", dir / "count", [](auto& j) {
    j["shard"]["count"] = 3;
    j["trials"] = nlohmann::ordered_json::array({j["trials"][0]});
  });
  fs::rename(dir / "count" / "shard-1-of-2.json", dir / "count" / "shard-1-of-3.json");
  ExpectMergeFails({zero, dir / "count"}, 1, {"split the trials into 2 and 3 shards"});
}

TEST(WalkShardCli, MergeRefusesAFolderWithoutShardFile) {
  const fs::path empty = ScratchPath("walk_merge_empty");
  WriteBytes(empty / "trials.json", "{}\n");
  ExpectMergeFails({empty}, 1, {"folder '" + empty.string() + "' holds no shard file"});
  const fs::path missing = ScratchPath("walk_merge_no_such_folder");
  ExpectMergeFails({missing}, 1, {"folder '" + missing.string() + "' does not exist"});
  const CliRun no_out = RunCli("walk-merge " + Quote(empty.string()));
  EXPECT_EQ(no_out.status, 2);
  EXPECT_NE(no_out.err.find("--out"), std::string::npos) << no_out.err;
}

TEST(WalkShardCli, MergeRefusesATruncatedOrMalformedShardFile) {
  const fs::path dir = CheapShards("walk_merge_malformed");
  const fs::path zero = dir / "shards" / "shard-0-of-2.json";
  const fs::path one = dir / "shards" / "shard-1-of-2.json";
  const std::string bytes = ReadBytes(one);
  WriteBytes(dir / "cut" / "shard-1-of-2.json", bytes.substr(0, bytes.size() / 2));
  fs::copy_file(zero, dir / "cut" / "shard-0-of-2.json");
  const std::string cut = (dir / "cut" / "shard-1-of-2.json").string();
  ExpectMergeFails({dir / "cut"}, 1, {"walk shard file '" + cut + "'", "not valid JSON"});

  const fs::path index =
      EditedCopy(one, dir / "index", [](auto& j) { j["trials"][0]["index"] = 0; });
  fs::copy_file(zero, dir / "index" / "shard-0-of-2.json");
  ExpectMergeFails({dir / "index"}, 1, {index.string(), "is not the shard's next trial"});

  const fs::path cause =
      EditedCopy(one, dir / "cause", [](auto& j) { j["trials"][0]["cause"] = "slip"; });
  ExpectMergeFails({dir / "cause"}, 1, {cause.string(), "\"cause\""});

  const fs::path format = EditedCopy(one, dir / "format", [](auto& j) { j["format"] = "x"; });
  ExpectMergeFails({dir / "format"}, 1, {format.string(), "not a walk shard file"});

  // A file whose name is another shard than it holds.
  WriteBytes(dir / "renamed" / "shard-0-of-2.json", bytes);
  ExpectMergeFails({dir / "renamed"}, 1, {"its name says shard 0 of 2, it holds shard 1 of 2"});
}

}  // namespace
}  // namespace foothold
