#pragma once
// Error types shared by every module. Input a user can get wrong raises InputError (exit code 2 at
// the command line); an expected bad outcome (unsatisfiable task, stuck robot) is a status value, not
// an exception.
#include <stdexcept>
#include <string>

namespace ferry {

/// Bad user input: a file, field or value that cannot be accepted. The message names all three,
/// e.g. "scenario.yaml: regions[2].radius must be > 0 (got -1)".
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Throws InputError(message) unless `condition` holds. For user input only; internal invariants use
/// FERRY_CHECK.
void require_input(bool condition, const std::string& message);

/// Formats a double as the shortest decimal text that reads back to the same double, so that a
/// reported value reproduces the failure it describes.
std::string full_precision(double value);

}  // namespace ferry

/// Always-on internal invariant: aborts with file and line when violated (never for user input).
#define FERRY_CHECK(condition)                                                   \
  do {                                                                           \
    if (!(condition)) ::ferry::detail::check_failed(#condition, __FILE__, __LINE__); \
  } while (false)

namespace ferry::detail {
[[noreturn]] void check_failed(const char* condition, const char* file, int line);
}
