#pragma once
// The outermost error boundary of `ferry`: whatever a command throws ends in an exit code and one
// message, never in std::terminate.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace ferry::app {

/// Runs `command` and turns what escapes it into an exit code:
/// - ferry::InputError: "ferry: error: WHAT" and kBadInput (2), the user's input is at fault;
/// - any other exception: "ferry: internal error: WHAT", then the folder and the shell-quoted
///   `command_line` that reproduce it, and kInternalError (3): Ferry itself is at fault.
/// Otherwise returns what `command` returns.
int run_guarded(const std::function<int()>& command, const std::vector<std::string>& command_line, std::ostream& err);

/// `words` as one line a POSIX shell reads back as the same words (single quotes where needed).
std::string shell_quoted(const std::vector<std::string>& words);

}  // namespace ferry::app
