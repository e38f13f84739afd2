// The CLI's progress bar: its line format, its redraw rate (a fake clock) and when it draws.
#include "progress_bar.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <string>

namespace foothold::cli {
namespace {

TEST(ProgressBarFormat, FillsInProportionAndShowsCountAndWholeSeconds) {
  EXPECT_EQ(FormatProgressLine("trials", 0, 100, 0.0), "trials [....................] 0/100 0 s");
  EXPECT_EQ(FormatProgressLine("trials", 37, 100, 12.9),
            "trials [#######.............] 37/100 12 s");
  EXPECT_EQ(FormatProgressLine("trials", 99, 100, 59.99),
            "trials [###################.] 99/100 59 s");  // rounded down: never full early
  EXPECT_EQ(FormatProgressLine("training LF", 5, 5, 125.0),
            "training LF [####################] 5/5 125 s");
  EXPECT_EQ(FormatProgressLine("x", 1, 3, -0.5), "x [######..............] 1/3 0 s");
}

// A clock the test moves by hand [s].
struct FakeClock {
  double now = 100.0;
  ProgressBar::Clock Function() {
    return [this] { return now; };
  }
};

TEST(ProgressBar, RedrawsAtMostEveryTenthOfASecondAndEndsTheLine) {
  std::ostringstream out;
  FakeClock clock;
  {
    ProgressBar bar(&out, clock.Function());
    bar.Update("scanning", 0, 4);  // first report: drawn
    clock.now += 0.05;
    bar.Update("scanning", 1, 4);  // 0.05 s after the last draw: skipped
    clock.now += 0.06;
    bar.Update("scanning", 2, 4);  // 0.11 s: drawn
    clock.now += 0.01;
    bar.Update("scanning", 3, 4);  // skipped
    clock.now += 0.01;
    bar.Update("scanning", 4, 4);  // final: always drawn, with the newline
  }
  EXPECT_EQ(out.str(),
            "\rscanning [....................] 0/4 0 s"
            "\rscanning [##########..........] 2/4 0 s"
            "\rscanning [####################] 4/4 0 s\n");
}

TEST(ProgressBar, TimesEachStageFromItsFirstReportAndPadsShorterLines) {
  std::ostringstream out;
  FakeClock clock;
  ProgressBar bar(&out, clock.Function());
  bar.Update("training LF", 0, 10);
  clock.now += 12.0;
  bar.Update("training LF", 10, 10);
  clock.now += 3.0;
  bar.Update("training LF", 0, 10);  // the same name again after its end: a new stage at 0 s
  clock.now += 1.0;
  bar.Update("training LF", 9, 10);
  EXPECT_EQ(out.str(),
            "\rtraining LF [....................] 0/10 0 s"
            "\rtraining LF [####################] 10/10 12 s\n"
            "\rtraining LF [....................] 0/10 0 s"
            "\rtraining LF [##################..] 9/10 1 s");
  // A shorter line (here from a total that shrank, against the contract) is padded with spaces
  // over the longer one before it.
  std::ostringstream padded;
  ProgressBar other(&padded, clock.Function());
  other.Update("s", 0, 1000);
  clock.now += 0.2;
  other.Update("s", 5, 10);
  EXPECT_EQ(padded.str(),
            "\rs [....................] 0/1000 0 s"
            "\rs [##########..........] 5/10 0 s  ");
}

TEST(ProgressBar, ANewStageOrTheEndEndsAnUnfinishedLine) {
  std::ostringstream out;
  FakeClock clock;
  {
    ProgressBar bar(&out, clock.Function());
    bar.Update("drawing poses", 0, 5);
    bar.Update("ordering groups", 0, 20);  // the poses stage never finished (it threw)
  }  // the bar is destroyed with its line open: a newline, so an error starts on its own line
  EXPECT_EQ(out.str(),
            "\rdrawing poses [....................] 0/5 0 s\n"
            "\rordering groups [....................] 0/20 0 s\n");
}

TEST(ProgressBar, SilentBarHasNoCallbackAndWritesNothing) {
  ProgressBar bar(nullptr, [] { return 0.0; });
  EXPECT_FALSE(bar.enabled());
  EXPECT_FALSE(static_cast<bool>(bar.Callback()));
  bar.Update("trials", 0, 1);  // no output to write to: nothing happens

  std::ostringstream out;
  ProgressBar drawing(&out, [] { return 0.0; });
  const ProgressCallback callback = WithStagePrefix(drawing.Callback(), "step: ");
  callback("scanning", 1, 1);
  EXPECT_EQ(out.str(), "\rstep: scanning [####################] 1/1 0 s\n");
  EXPECT_FALSE(static_cast<bool>(WithStagePrefix(bar.Callback(), "step: ")));
}

TEST(ProgressWanted, QuietWinsThenTheEnvironmentThenTheTerminal) {
  // The tests' stderr is not a terminal under ctest; FOOTHOLD_PROGRESS decides.
  ASSERT_EQ(setenv("FOOTHOLD_PROGRESS", "1", 1), 0);
  EXPECT_TRUE(ProgressWanted(false));
  EXPECT_FALSE(ProgressWanted(true));
  ASSERT_EQ(setenv("FOOTHOLD_PROGRESS", "0", 1), 0);
  EXPECT_FALSE(ProgressWanted(false));
  ASSERT_EQ(setenv("FOOTHOLD_PROGRESS", "yes", 1), 0);  // ignored: the terminal decides
  EXPECT_EQ(ProgressWanted(false), isatty(2) == 1);
  ASSERT_EQ(unsetenv("FOOTHOLD_PROGRESS"), 0);
  EXPECT_EQ(ProgressWanted(false), isatty(2) == 1);
}

}  // namespace
}  // namespace foothold::cli
