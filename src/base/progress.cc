#include "foothold/base/progress.h"

#include <algorithm>
#include <memory>
#include <utility>

namespace foothold {

ProgressCounter::ProgressCounter(const ProgressCallback& callback, std::string stage,
                                 std::size_t total)
    : callback_(callback), stage_(std::move(stage)), total_(std::max<std::size_t>(total, 1)) {
  if (callback_) callback_(stage_, 0, total_);
}

void ProgressCounter::Advance(std::size_t n) {
  if (!callback_ || n == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_ == total_) return;
  done_ = std::min(total_, done_ + n);
  callback_(stage_, done_, total_);
}

void ProgressCounter::Finish() {
  Advance(total_);
}

ProgressCallback ProgressCounter::Nested() {
  auto last = std::make_shared<std::size_t>(0);
  return [this, last](std::string_view, std::size_t done, std::size_t) {
    if (done < *last) *last = 0;  // a new nested stage
    Advance(done - *last);
    *last = done;
  };
}

ProgressCallback WithStagePrefix(ProgressCallback callback, std::string prefix) {
  if (!callback) return {};
  return [callback = std::move(callback), prefix = std::move(prefix)](
             std::string_view stage, std::size_t done, std::size_t total) {
    callback(prefix + std::string(stage), done, total);
  };
}

}  // namespace foothold
