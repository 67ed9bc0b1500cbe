// The progress display shared by `ferry plan`, `ferry verify` and `ferry run` (common/progress.h):
// what each mode writes, counter lines rewritten in place on a terminal and ended before an error,
// and the throttled counter of a stage with a known total.
#include "common/progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace ferry {
namespace {

const std::string kRewrite = "\r\x1b[K";  // back to the line's start, erase to its end

TEST(ProgressDisplay, TerminalRewritesCounterLinesInPlaceUntilTheNextStageLine) {
  std::ostringstream out;
  {
    ProgressDisplay display(ProgressMode::kTerminal, out);
    display.line("plan: start");
    display.counter("plan: 10 states");
    display.counter("plan: 20 states");
    display.line("plan: satisfied");
  }
  EXPECT_EQ(out.str(), "plan: start\n" + kRewrite + "plan: 10 states" + kRewrite + "plan: 20 states" + kRewrite + "plan: satisfied\n");
}

TEST(ProgressDisplay, ClearErasesTheCounterLineBeforeTheCommandsOwnOutput) {
  std::ostringstream out;
  ProgressDisplay display(ProgressMode::kTerminal, out);
  display.counter("verify: 5 of 10 samples checked");
  display.clear();
  display.clear();  // nothing left to erase
  EXPECT_EQ(out.str(), kRewrite + "verify: 5 of 10 samples checked" + kRewrite);
}

TEST(ProgressDisplay, AnErrorAfterACounterLineStartsOnANewLine) {
  std::ostringstream out;
  ProgressDisplay display(ProgressMode::kTerminal, out);
  display.counter("plan: 10 states");
  end_counter_line();  // what the error boundary of main() does before printing
  EXPECT_EQ(out.str(), kRewrite + "plan: 10 states\n");
  end_counter_line();  // no counter line left: nothing more
  display.line("next");
  EXPECT_EQ(out.str(), kRewrite + "plan: 10 states\nnext\n");
}

TEST(ProgressDisplay, ADisplayGoneWhileACounterIsShownLeavesItOnALineOfItsOwn) {
  std::ostringstream out;
  { ProgressDisplay(ProgressMode::kTerminal, out).counter("plan: 10 states"); }
  EXPECT_EQ(out.str(), kRewrite + "plan: 10 states\n");
  end_counter_line();
  EXPECT_EQ(out.str(), kRewrite + "plan: 10 states\n");
}

TEST(ProgressDisplay, PlainJsonAndQuietModes) {
  std::ostringstream plain, json, quiet;
  ProgressDisplay plain_display(ProgressMode::kPlain, plain), json_display(ProgressMode::kJson, json),
      quiet_display(ProgressMode::kQuiet, quiet);
  for (ProgressDisplay* display : {&plain_display, &json_display, &quiet_display}) {
    display->counter("a \"b\"");
    display->line("c");
    display->clear();
  }
  EXPECT_EQ(plain.str(), "a \"b\"\nc\n");
  EXPECT_EQ(json.str(), "{\"progress\":\"a \\\"b\\\"\"}\n{\"progress\":\"c\"}\n");
  EXPECT_EQ(quiet.str(), "");
  EXPECT_FALSE(quiet_display.line_callback());
  EXPECT_FALSE(quiet_display.counter_callback());
  ASSERT_TRUE(plain_display.counter_callback());
  plain_display.counter_callback()("d");
  EXPECT_EQ(plain.str(), "a \"b\"\nc\nd\n");
}

TEST(ProgressMode, QuietWinsThenJson) {
  EXPECT_EQ(progress_mode(true, true), ProgressMode::kQuiet);
  EXPECT_EQ(progress_mode(false, true), ProgressMode::kJson);
  const ProgressMode shown = progress_mode(false);
  EXPECT_TRUE(shown == ProgressMode::kPlain || shown == ProgressMode::kTerminal);
}

TEST(CountedProgress, SaysDoneOfTotalWithAnEtaAndNothingOnceDone) {
  std::vector<std::string> lines;
  const auto counter = counted_progress("verify", "samples checked", 0, [&](const std::string& line) { lines.push_back(line); });
  counter(0, 9000);  // no rate yet
  counter(1200, 9000);
  counter(9000, 9000);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("verify: 1,200 of 9,000 samples checked, ETA ", 0), 0u) << lines[0];
  // Without a receiver it is still callable (it converts to the verifier's int callback).
  const std::function<void(int, int)> silent = counted_progress("verify", "samples checked", 0, {});
  silent(1, 2);
}

TEST(CounterThrottle, AnIntervalLongerThanTheStageShowsNoLine) {
  CounterThrottle never(1e9), always(0);
  EXPECT_FALSE(never.due());
  EXPECT_TRUE(always.due());
  EXPECT_TRUE(always.due());
  EXPECT_GE(always.elapsed(), 0.0);
}

TEST(ProgressText, DurationsInWholeSecondsAndMinutes) {
  EXPECT_EQ(duration_text(59.4), "59 s");
  EXPECT_EQ(duration_text(185), "3 min 5 s");
  EXPECT_EQ(eta_text(-3), "ETA 0 s");
}

}  // namespace
}  // namespace ferry
