#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace foothold::cli {

std::string FormatProgressLine(std::string_view stage, std::size_t done, std::size_t total,
                               double seconds) {
  const std::size_t width = kProgressBarWidth;
  const std::size_t filled =
      done >= total ? width : static_cast<std::size_t>(static_cast<double>(done) * width / total);
  std::string line(stage);
  line += " [";
  line.append(filled, '#');
  line.append(width - filled, '.');
  line += "] " + std::to_string(done) + "/" + std::to_string(total) + " ";
  const double whole = seconds > 0.0 ? std::floor(seconds) : 0.0;
  line += std::to_string(static_cast<long long>(whole)) + " s";
  return line;
}

bool ProgressWanted(bool quiet) {
  if (quiet) return false;
  if (const char* env = std::getenv("FOOTHOLD_PROGRESS")) {
    const std::string_view value(env);
    if (value == "1") return true;
    if (value == "0") return false;
  }
  return isatty(STDERR_FILENO) == 1;
}

CLI::Option* AddQuietFlag(CLI::App& app, bool& quiet) {
  return app.add_flag("--quiet", quiet,
                      "draw no progress bar on stderr (warnings and errors are still printed)");
}

namespace {
double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressBar::ProgressBar(bool quiet)
    : ProgressBar(ProgressWanted(quiet) ? &std::cerr : nullptr, SteadySeconds) {}

ProgressBar::ProgressBar(std::ostream* out, Clock clock) : out_(out), clock_(std::move(clock)) {}

ProgressBar::~ProgressBar() {
  if (out_ != nullptr && !stage_.empty()) *out_ << '\n' << std::flush;
}

void ProgressBar::Update(std::string_view stage, std::size_t done, std::size_t total) {
  if (out_ == nullptr) return;
  const double now = clock_();
  std::string text;
  bool first = false;
  if (stage_.empty() || stage != stage_) {
    if (!stage_.empty()) text += '\n';
    stage_ = std::string(stage);
    stage_start_ = now;
    last_length_ = 0;
    first = true;
  }
  const bool final = done >= total;
  if (!first && !final && now - last_draw_ < kProgressRedrawInterval) return;
  const std::string line = FormatProgressLine(stage, done, total, now - stage_start_);
  text += '\r';
  text += line;
  if (line.size() < last_length_) text.append(last_length_ - line.size(), ' ');
  last_length_ = line.size();
  last_draw_ = now;
  if (final) {
    text += '\n';
    stage_.clear();
  }
  out_->write(text.data(), static_cast<std::streamsize>(text.size()));
  out_->flush();
}

ProgressCallback ProgressBar::Callback() {
  if (out_ == nullptr) return {};
  return [this](std::string_view stage, std::size_t done, std::size_t total) {
    Update(stage, done, total);
  };
}

}  // namespace foothold::cli
