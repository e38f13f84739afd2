#pragma once
/// @file
/// The CLI's progress bar: the library's progress reports (foothold/base/progress.h) drawn on
/// stderr as one line per stage, "drawing poses [#######.............] 37/100 12 s", redrawn in
/// place with '\r' at most every kProgressRedrawInterval and ended with a newline when the stage
/// is done. It never writes to stdout. Commands draw it only when stderr is a terminal, unless
/// --quiet or the environment variable FOOTHOLD_PROGRESS says otherwise (ProgressWanted).

#include <CLI/CLI.hpp>
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "foothold/base/progress.h"

namespace foothold::cli {

/// Characters of the bar between the brackets ('#' done, '.' to do).
inline constexpr int kProgressBarWidth = 20;
/// Least time between two draws of one stage [s]: at most 10 draws a second, enough for a
/// person to see the count move, few enough for a slow terminal. The first and the final report
/// of a stage are always drawn.
inline constexpr double kProgressRedrawInterval = 0.1;

/// One line of the bar, "stage [####................] done/total S s": the bar filled in
/// proportion done/total (rounded down; full when done >= total), S the whole seconds elapsed
/// (`seconds` rounded down, negative read as 0).
std::string FormatProgressLine(std::string_view stage, std::size_t done, std::size_t total,
                               double seconds);

/// True when a command should draw its progress: never with `quiet` (--quiet); otherwise
/// FOOTHOLD_PROGRESS=1 forces it on and FOOTHOLD_PROGRESS=0 off (any other value is ignored);
/// otherwise only when stderr is a terminal (isatty(2)).
bool ProgressWanted(bool quiet);

/// Adds the flag --quiet to `app`, bound to `quiet`: no progress bar on stderr.
CLI::Option* AddQuietFlag(CLI::App& app, bool& quiet);

/// Draws progress reports. Not thread-safe by itself: the library serialises its reports.
class ProgressBar {
 public:
  /// Seconds on a steady clock (any fixed start).
  using Clock = std::function<double()>;

  /// The command's bar: on stderr with the steady clock when ProgressWanted(quiet), else silent.
  explicit ProgressBar(bool quiet);
  /// A bar drawing on `out` (null: silent) with `clock`; `out` must outlive the bar.
  ProgressBar(std::ostream* out, Clock clock);
  /// Ends a line left unfinished (a stage that threw), so an error message starts on its own.
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// One report (ProgressCallback's contract). A new stage ends an unfinished line first; within
  /// a stage, a report less than kProgressRedrawInterval after the last draw is skipped unless it
  /// is the stage's first or final (done >= total) one, which also ends the line.
  void Update(std::string_view stage, std::size_t done, std::size_t total);

  /// A callback forwarding to Update, for the library's options; empty when the bar is silent,
  /// so the library makes no reports at all. The bar must outlive the callback's use.
  ProgressCallback Callback();

  /// True when the bar draws (it has an output).
  bool enabled() const { return out_ != nullptr; }

 private:
  std::ostream* out_;
  Clock clock_;
  std::string stage_;        // the stage drawn on the open line, empty when none is open
  double stage_start_{0.0};  // clock at its first report [s]
  double last_draw_{0.0};    // clock at its last draw [s]
  std::size_t last_length_{0};
};

}  // namespace foothold::cli
