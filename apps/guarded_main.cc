#include "apps/guarded_main.h"

#include <exception>
#include <filesystem>
#include <new>
#include <system_error>

#include "apps/command_registry.h"
#include "common/errors.h"
#include "common/progress.h"

namespace ferry::app {
namespace {

bool needs_quotes(const std::string& word) {
  if (word.empty()) return true;
  for (const char c : word) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       std::string_view("_-./=:,+@%").find(c) != std::string_view::npos;
    if (!plain) return true;
  }
  return false;
}

void report_internal_error(const std::string& what, const std::vector<std::string>& command_line, std::ostream& err) {
  end_counter_line();  // an error starts on a line of its own, not after a progress counter
  std::error_code ignored;
  const std::filesystem::path folder = std::filesystem::current_path(ignored);
  err << "ferry: internal error: " << what << "\n"
      << "ferry: this is a bug in Ferry, not in your input; to reproduce it, run in " << shell_quoted({folder.string()})
      << ":\n  " << shell_quoted(command_line) << "\n";
}

}  // namespace

std::string shell_quoted(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& word : words) {
    if (!line.empty()) line += ' ';
    if (!needs_quotes(word)) {
      line += word;
      continue;
    }
    line += '\'';
    for (const char c : word) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

int run_guarded(const std::function<int()>& command, const std::vector<std::string>& command_line, std::ostream& err) {
  try {
    return command();
  } catch (const InputError& error) {
    end_counter_line();
    err << "ferry: error: " << error.what() << "\n";
    return kBadInput;
  } catch (const std::bad_alloc&) {
    report_internal_error("out of memory (std::bad_alloc)", command_line, err);
  } catch (const std::exception& error) {
    report_internal_error(error.what(), command_line, err);
  } catch (...) {
    report_internal_error("an exception that is not a std::exception", command_line, err);
  }
  return kInternalError;
}

}  // namespace ferry::app
