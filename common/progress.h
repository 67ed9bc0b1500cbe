#pragma once
// The progress display of the long commands (`ferry plan`, `ferry verify`, `ferry run`): one
// implementation for all. A stage prints event lines ("plan: satisfied in 0.3 s ...") and, within a
// long stage, counter lines ("verify: 1,200 of 9,000 samples checked, ETA 12 s") that the next line
// supersedes. On a terminal a counter line is rewritten in place; otherwise every line is a plain
// line; --quiet shows nothing.
#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

namespace ferry {

/// A progress line's receiver (a stage line or a counter line).
using ProgressLine = std::function<void(const std::string&)>;

/// A duration in whole seconds for progress lines: "12 s", "3 min 5 s".
std::string duration_text(double seconds);

/// A remaining time for progress lines: "ETA 12 s", "ETA 3 min 5 s".
std::string eta_text(double seconds);

enum class ProgressMode {
  kQuiet,     ///< nothing is shown
  kPlain,     ///< every line, counter lines included, on a line of its own
  kTerminal,  ///< counter lines rewritten in place, cut to the terminal's width
  kJson,      ///< one JSON object {"progress": line} per line (counter lines included)
};

/// kQuiet when `quiet`, else kJson when `json`, else kTerminal when standard output is a terminal,
/// else kPlain.
ProgressMode progress_mode(bool quiet, bool json = false);

/// Shows progress lines on `out` (standard output by default) in one ProgressMode.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(ProgressMode mode);
  ProgressDisplay(ProgressMode mode, std::ostream& out);
  /// A counter line still shown is ended (kept on screen: an error may follow).
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  /// A stage line; on a terminal it replaces the counter line being shown.
  void line(const std::string& text);
  /// A counter line; on a terminal it replaces the one before, in place.
  void counter(const std::string& text);
  /// Erases the counter line being shown on a terminal (before the command's own output).
  void clear();
  /// `line` and `counter` as callbacks (empty in kQuiet mode, so that a stage can skip its work).
  ProgressLine line_callback();
  ProgressLine counter_callback();

 private:
  ProgressMode mode_;
  std::ostream& out_;
};

/// When a counter line is being rewritten on the terminal, ends it (a newline), so that an error
/// message printed next starts on a line of its own. The error boundary of main() calls this.
void end_counter_line();

/// The commands' interval between counter lines, s.
constexpr double kCounterInterval = 2.0;

/// At most one counter line per `interval` seconds of a stage, the first after that long (a stage
/// quicker than the interval shows none); interval 0: at every call.
class CounterThrottle {
 public:
  explicit CounterThrottle(double interval);
  /// Whether a line is due now (the caller then builds it and shows it).
  bool due();
  /// Seconds since the throttle was made (the stage's start).
  double elapsed() const;

 private:
  double interval_;
  std::chrono::steady_clock::time_point start_;
  double next_;
};

/// A stage's counter of work with a known total, as a callback taking (done, total): throttled
/// counter lines "STAGE: DONE of TOTAL WHAT, ETA …" to `say` (none once done == total, none at all
/// when `say` is empty). Never empty itself, so that it also converts to a callback of int counts.
std::function<void(std::uint64_t done, std::uint64_t total)> counted_progress(const std::string& stage, const std::string& what,
                                                                               double interval, const ProgressLine& say);

}  // namespace ferry
