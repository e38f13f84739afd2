// The walk's files without the simulator: shard arithmetic, the shard file's writer and reader,
// and the merge, on made-up trial results.
#include "foothold/simulation/walk_files.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "foothold/base/error.h"

namespace foothold {
namespace {

TEST(WalkFiles, ShardTrialsAreIModN) {
  EXPECT_EQ(ShardTrialIndices(7, {0, 3}), (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(ShardTrialIndices(7, {2, 3}), (std::vector<int>{2, 5}));
  EXPECT_EQ(ShardTrialIndices(3, {0, 1}), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(ParseShardSpec("4/10", "--shard"), (ShardSpec{4, 10}));
  EXPECT_EQ(ParseShardSpec("0/1", "--shard"), (ShardSpec{0, 1}));
  for (const char* bad : {"", "3", "/3", "3/", "3/3", "0/0", "-1/3", "1/-3", "1.0/3", "1/3/5",
                          " 1/3", "99999999999/3"}) {
    EXPECT_THROW(ParseShardSpec(bad, "--shard"), InputError) << bad;
  }
  EXPECT_EQ(ShardFileName({2, 5}), "shard-2-of-5.json");
  EXPECT_EQ(ShardOfFileName("shard-2-of-5.json"), (ShardSpec{2, 5}));
  for (const char* other : {"shard-5-of-5.json", "shard-2-of-5.json~", "trials.json",
                            "shard--of-5.json", "shard-2-5.json"}) {
    EXPECT_FALSE(ShardOfFileName(other).has_value()) << other;
  }
}

// A made-up result of `trials` trials of static and rect: static fails every third trial.
ExperimentResult MadeUpResult(int trials) {
  ExperimentResult r;
  for (const Strategy s : {Strategy::kStatic, Strategy::kRect}) {
    auto& list = r.trials.emplace_back();
    for (int i = 0; i < trials; ++i) {
      TrialResult t;
      t.index = i;
      t.seed = 0xFFFFFFFFFFFFFFF0ull + static_cast<unsigned>(i);
      t.strategy = s;
      t.success = !(s == Strategy::kStatic && i % 3 == 0);
      if (!t.success) t.failure = {FailureCause::kEdge, 1.25 + i, Leg::kRF, "RF on the edge"};
      if (i % 2 == 0) t.step = StepPlacement{0.8 + 0.01 * i, -0.02, 0.1 / (i + 1)};
      t.sim_time_s = 10.0 / 3.0 + i;
      t.swings = 10 + i;
      list.push_back(t);
    }
    r.summaries.push_back(Summarize(s, list));
  }
  return r;
}

// The shard `shard` of a made-up whole result, as RunExperiment would give it.
ExperimentResult ShardOf(const ExperimentResult& whole, ShardSpec shard) {
  ExperimentResult r;
  for (const auto& list : whole.trials) {
    auto& out = r.trials.emplace_back();
    for (const int i : ShardTrialIndices(static_cast<int>(list.size()), shard)) {
      out.push_back(list[static_cast<std::size_t>(i)]);
    }
  }
  return r;
}

WalkRunKeys MadeUpRun(int trials) {
  WalkRunKeys run;
  run.seed = 42;
  run.trials_per_strategy = trials;
  run.strategies = {Strategy::kStatic, Strategy::kRect};
  run.weights_hash = WeightsHash(CostWeights{});
  return run;
}

TEST(WalkFiles, ShardsWrittenReadAndMergedGiveTheWholeDocument) {
  const ExperimentResult whole = MadeUpResult(7);
  const WalkRunKeys run = MadeUpRun(7);
  const std::string expected = ExperimentDocument(MakeWalkShard(run, {}, whole)).dump(1);
  for (const int n : {1, 2, 3, 7}) {
    std::vector<std::pair<std::string, WalkShard>> shards;
    for (int k = n - 1; k >= 0; --k) {  // any order
      const std::string text =
          WalkShardToJson(MakeWalkShard(run, {k, n}, ShardOf(whole, {k, n}))).dump(1);
      shards.emplace_back(ShardFileName({k, n}), ParseWalkShard(text, "test shard"));
      EXPECT_EQ(WalkShardToJson(shards.back().second).dump(1), text) << k << "/" << n;
    }
    EXPECT_EQ(ExperimentDocument(MergeWalkShards(shards)).dump(1), expected) << n << " shards";
  }
}

TEST(WalkFiles, TrialObjectsReadBack) {
  const ExperimentResult r = MadeUpResult(3);
  for (const TrialResult& t : r.trials[0]) {
    const TrialResult back = TrialFromJson(TrialToJson(t), "trial");
    EXPECT_EQ(back.index, t.index);
    EXPECT_EQ(back.seed, t.seed);
    EXPECT_EQ(back.success, t.success);
    EXPECT_EQ(back.failure.cause, t.failure.cause);
    EXPECT_EQ(back.failure.leg, t.failure.leg);
    EXPECT_EQ(back.sim_time_s, t.sim_time_s);
    EXPECT_EQ(back.step.has_value(), t.step.has_value());
    if (t.step) {
      EXPECT_NEAR(back.step->yaw_rad, t.step->yaw_rad, 1e-15);
    }
  }
  auto j = TrialToJson(r.trials[0][1]);
  j["cause"] = "edge";  // a success with a failure's cause
  EXPECT_THROW(TrialFromJson(j, "trial"), InputError);
  auto extra = TrialToJson(r.trials[0][1]);
  extra["extra"] = 1;
  EXPECT_THROW(TrialFromJson(extra, "trial"), InputError);
  auto negative = TrialToJson(r.trials[0][1]);
  negative["swings"] = -1;
  EXPECT_THROW(TrialFromJson(negative, "trial"), InputError);
}

TEST(WalkFiles, RunKeysDifferenceNamesTheKey) {
  WalkRunKeys a = MadeUpRun(7), b = MadeUpRun(7);
  EXPECT_EQ(DescribeDifference(a, b), "");
  b.terrain = "flat";
  EXPECT_EQ(DescribeDifference(a, b), "\"terrain\" \"step\" and \"flat\"");
  b = a;
  b.weights_hash.clear();
  EXPECT_EQ(DescribeDifference(a, b), "\"weights_hash\" \"" + a.weights_hash + "\" and null");
}

}  // namespace
}  // namespace foothold
