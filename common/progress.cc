#include "common/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "common/count_text.h"

namespace ferry {
namespace {

// The stream on which a counter line is being rewritten (it has no newline yet), if any. One per
// process: the terminal is one.
std::ostream* pending_counter_stream = nullptr;

// The terminal's width in columns, 0 if unknown.
unsigned terminal_columns() {
  winsize size{};
  return ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 ? size.ws_col : 0u;
}

}  // namespace

std::string duration_text(double seconds) {
  const long whole = std::lround(std::max(0.0, std::min(seconds, 1e9)));
  if (whole < 60) return std::to_string(whole) + " s";
  return std::to_string(whole / 60) + " min " + std::to_string(whole % 60) + " s";
}

std::string eta_text(double seconds) { return "ETA " + duration_text(seconds); }

ProgressMode progress_mode(bool quiet, bool json) {
  if (quiet) return ProgressMode::kQuiet;
  if (json) return ProgressMode::kJson;
  return ::isatty(STDOUT_FILENO) == 1 ? ProgressMode::kTerminal : ProgressMode::kPlain;
}

ProgressDisplay::ProgressDisplay(ProgressMode mode) : ProgressDisplay(mode, std::cout) {}
ProgressDisplay::ProgressDisplay(ProgressMode mode, std::ostream& out) : mode_(mode), out_(out) {}
ProgressDisplay::~ProgressDisplay() {
  if (pending_counter_stream == &out_) end_counter_line();
}

void ProgressDisplay::line(const std::string& text) {
  switch (mode_) {
    case ProgressMode::kQuiet: return;
    case ProgressMode::kJson: out_ << nlohmann::json{{"progress", text}}.dump() << std::endl; return;
    case ProgressMode::kTerminal:
      // "\r", then erase to the end of the line: the counter line being shown is replaced.
      out_ << (pending_counter_stream == &out_ ? "\r\x1b[K" : "") << text << std::endl;
      pending_counter_stream = nullptr;
      return;
    case ProgressMode::kPlain: out_ << text << std::endl; return;
  }
}

void ProgressDisplay::counter(const std::string& text) {
  if (mode_ != ProgressMode::kTerminal) return line(text);
  // Cut to the terminal's width: a wrapped line could not be rewritten in place.
  const unsigned columns = terminal_columns();
  out_ << "\r\x1b[K" << (columns > 1 ? text.substr(0, columns - 1u) : text) << std::flush;
  pending_counter_stream = &out_;
}

void ProgressDisplay::clear() {
  if (pending_counter_stream != &out_) return;
  out_ << "\r\x1b[K" << std::flush;
  pending_counter_stream = nullptr;
}

ProgressLine ProgressDisplay::line_callback() {
  if (mode_ == ProgressMode::kQuiet) return {};
  return [this](const std::string& text) { line(text); };
}

ProgressLine ProgressDisplay::counter_callback() {
  if (mode_ == ProgressMode::kQuiet) return {};
  return [this](const std::string& text) { counter(text); };
}

void end_counter_line() {
  if (pending_counter_stream == nullptr) return;
  *pending_counter_stream << std::endl;
  pending_counter_stream = nullptr;
}

CounterThrottle::CounterThrottle(double interval)
    : interval_(interval), start_(std::chrono::steady_clock::now()), next_(interval) {}

bool CounterThrottle::due() {
  const double now = elapsed();
  if (now < next_) return false;
  next_ = now + interval_;
  return true;
}

double CounterThrottle::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::function<void(std::uint64_t, std::uint64_t)> counted_progress(const std::string& stage, const std::string& what, double interval,
                                                                   const ProgressLine& say) {
  auto throttle = std::make_shared<CounterThrottle>(interval);
  return [=](std::uint64_t done, std::uint64_t total) {
    if (!say || done == 0 || done >= total || !throttle->due()) return;
    const double seconds_per_item = throttle->elapsed() / static_cast<double>(done);
    say(stage + ": " + grouped(done) + " of " + grouped(total) + " " + what + ", " +
        eta_text(seconds_per_item * static_cast<double>(total - done)));
  };
}

}  // namespace ferry
