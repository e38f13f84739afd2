#pragma once
/// @file
/// Progress reports of the long library loops (the synthetic expert, the ranking SVM's
/// cross-validation, the expert study, the simulated TOF scan, the walking experiment): an
/// optional callback in the loop's options struct, called as work items finish. An empty
/// callback (the default) costs one test per item and reports nothing.

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace foothold {

/// Receives the progress of one stage of a long loop: `done` of `total` items of `stage` (a
/// short name such as "drawing poses" or "training LF") are finished, total >= 1. A stage reports
/// done = 0 first, then a growing count, and done == total exactly once, when its last item
/// finishes (a stage that throws stops early). Stages of one run follow each other; calls never
/// overlap, even when the loop runs on threads (they are serialised, from the thread that
/// finished the item), so the callback needs no lock of its own. It should be quick and must not
/// throw. An empty function: no reports.
using ProgressCallback =
    std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

/// The item counter of one stage, reporting to a ProgressCallback. Advance may be called from
/// several threads at once.
class ProgressCounter {
 public:
  /// Starts stage `stage` of `total` items (0 is counted as 1 item, finished by Finish) and
  /// reports (stage, 0, total) when `callback` is set. `callback` must outlive the counter.
  ProgressCounter(const ProgressCallback& callback, std::string stage, std::size_t total);
  ProgressCounter(const ProgressCounter&) = delete;
  ProgressCounter& operator=(const ProgressCounter&) = delete;

  /// Counts `n` more finished items and reports the new count (never beyond total: the count
  /// is capped there). Thread-safe; the reports are serialised.
  void Advance(std::size_t n = 1);

  /// Counts every item not yet counted: done == total.
  void Finish();

  /// A callback that counts the items another loop reports (a nested stage, e.g. the SVM fits
  /// of one TrainLegWeights inside the expert study) as items of this stage: each report
  /// advances this counter by how far the nested count grew since its last report (a nested
  /// stage restarts at done = 0). For nested stages run one after the other; the counter must
  /// outlive the callback's use.
  ProgressCallback Nested();

  /// Items of the stage (>= 1).
  std::size_t total() const { return total_; }

 private:
  const ProgressCallback& callback_;
  std::string stage_;
  std::size_t total_;
  std::size_t done_{0};
  std::mutex mutex_;
};

/// `callback` with every stage name prefixed by `prefix` ("step: " + "scanning"); empty when
/// `callback` is.
ProgressCallback WithStagePrefix(ProgressCallback callback, std::string prefix);

}  // namespace foothold
