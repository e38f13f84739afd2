// ProgressCounter: the reports a long loop makes through ProgressCallback.
#include "foothold/base/progress.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace foothold {
namespace {

struct Report {
  std::string stage;
  std::size_t done;
  std::size_t total;
};

// A callback recording every report.
ProgressCallback Recorder(std::vector<Report>* reports) {
  return [reports](std::string_view stage, std::size_t done, std::size_t total) {
    reports->push_back({std::string(stage), done, total});
  };
}

TEST(ProgressCounter, ReportsZeroThenEachItemUpToTotal) {
  std::vector<Report> reports;
  const ProgressCallback callback = Recorder(&reports);
  {
    ProgressCounter counter(callback, "drawing poses", 3);
    EXPECT_EQ(counter.total(), 3u);
    for (int i = 0; i < 3; ++i) counter.Advance();
    counter.Finish();   // already complete: no second final report
    counter.Advance();  // beyond the total: ignored
  }
  ASSERT_EQ(reports.size(), 4u);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].stage, "drawing poses");
    EXPECT_EQ(reports[k].done, k);
    EXPECT_EQ(reports[k].total, 3u);
  }
}

TEST(ProgressCounter, AdvanceByManyIsCappedAndFinishCompletes) {
  std::vector<Report> reports;
  const ProgressCallback callback = Recorder(&reports);
  ProgressCounter a(callback, "a", 10);
  a.Advance(4);
  a.Advance(100);
  ProgressCounter b(callback, "b", 0);  // an empty stage is one item
  b.Finish();
  ASSERT_EQ(reports.size(), 5u);
  EXPECT_EQ(reports[1].done, 4u);
  EXPECT_EQ(reports[2].done, 10u);
  EXPECT_EQ(reports[3].stage, "b");
  EXPECT_EQ(reports[3].total, 1u);
  EXPECT_EQ(reports[4].done, 1u);
}

TEST(ProgressCounter, WithoutCallbackReportsNothing) {
  const ProgressCallback none;
  ProgressCounter counter(none, "quiet", 5);
  counter.Advance(3);
  counter.Finish();
  SUCCEED();  // nothing to call; must not crash
}

TEST(ProgressCounter, ParallelAdvanceIsSerialisedAndCountsEveryItem) {
  constexpr int kThreads = 8;
  constexpr int kPerThread = 500;
  std::atomic<int> inside{0};
  std::atomic<bool> overlapped{false};
  std::vector<std::size_t> seen;
  const ProgressCallback callback = [&](std::string_view, std::size_t done, std::size_t) {
    if (inside.fetch_add(1) != 0) overlapped = true;
    seen.push_back(done);  // unsafe unless the calls are serialised
    inside.fetch_sub(1);
  };
  ProgressCounter counter(callback, "trials", kThreads * kPerThread);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&counter] {
      for (int i = 0; i < kPerThread; ++i) counter.Advance();
    });
  }
  for (std::thread& t : pool) t.join();
  EXPECT_FALSE(overlapped.load());
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(kThreads * kPerThread + 1));
  for (std::size_t k = 0; k < seen.size(); ++k) ASSERT_EQ(seen[k], k);
}

TEST(ProgressCounter, NestedStagesCountAsItemsOfTheOuterStage) {
  std::vector<Report> reports;
  const ProgressCallback callback = Recorder(&reports);
  ProgressCounter outer(callback, "training", 6);
  const ProgressCallback nested = outer.Nested();
  for (int stage = 0; stage < 2; ++stage) {
    ProgressCounter inner(nested, "training LF", 3);
    inner.Advance();
    inner.Advance(2);
  }
  std::vector<std::size_t> done;
  for (const Report& r : reports) {
    EXPECT_EQ(r.stage, "training");
    EXPECT_EQ(r.total, 6u);
    done.push_back(r.done);
  }
  EXPECT_EQ(done, (std::vector<std::size_t>{0, 1, 3, 4, 6}));
}

}  // namespace
}  // namespace foothold
