#pragma once
/// @file
/// Records the reports a library loop makes through a ProgressCallback, for tests that check a
/// stage counts 0, 1, ..., total.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "foothold/base/progress.h"

namespace foothold::testing {

/// Every report of one run, in order.
class ProgressRecorder {
 public:
  /// One report.
  struct Report {
    std::string stage;
    std::size_t done;
    std::size_t total;
  };

  /// The callback to put in the loop's options; `this` must outlive its use.
  ProgressCallback Callback() {
    return [this](std::string_view stage, std::size_t done, std::size_t total) {
      reports_.push_back({std::string(stage), done, total});
    };
  }

  /// The stage names in the order they started (consecutive repeats merged).
  std::vector<std::string> Stages() const {
    std::vector<std::string> stages;
    for (const Report& r : reports_) {
      if (stages.empty() || stages.back() != r.stage || r.done == 0) stages.push_back(r.stage);
    }
    return stages;
  }

  /// Expects the reports of `stage` to be exactly done = 0, 1, ..., `total`, each with `total`.
  void ExpectCountsUpTo(const std::string& stage, std::size_t total) const {
    std::vector<std::size_t> done;
    for (const Report& r : reports_) {
      if (r.stage != stage) continue;
      EXPECT_EQ(r.total, total) << stage;
      done.push_back(r.done);
    }
    std::vector<std::size_t> expected;
    for (std::size_t k = 0; k <= total; ++k) expected.push_back(k);
    EXPECT_EQ(done, expected) << stage;
  }

  /// All reports.
  const std::vector<Report>& reports() const { return reports_; }

 private:
  std::vector<Report> reports_;
};

}  // namespace foothold::testing
