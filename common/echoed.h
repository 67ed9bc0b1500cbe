#pragma once
// Input values as error messages echo them: bounded, so that a 60 MB CSV cell or a 200 KB nesting
// of JSON brackets yields a one-line message. Every value read from a file or the command line goes
// through echoed() (or echoed_json(), common/echoed_json.h) before it enters a message.
#include <cstddef>
#include <string>
#include <string_view>

namespace ferry {

/// Longest piece of an input value that an error message echoes (in bytes).
inline constexpr std::size_t kMaxEchoedBytes = 100;

/// `text` whole if at most kMaxEchoedBytes long, else its first kMaxEchoedBytes (never cutting a
/// UTF-8 character) followed by "… (N bytes in all)".
std::string echoed(std::string_view text);

/// The start of a text whose whole length is unknown: at most kMaxEchoedBytes of `text`, followed by
/// "…" when cut.
std::string echoed_start(std::string_view text);

}  // namespace ferry
