// Any command line for the front program's commands (apps/command_line.h): one word per line of the
// input. The parse never throws, prints its own help, version or a "ferry: error: ..." usage message
// (and then returns an action that only gives the exit code 0 or 2), or accepts the words and returns
// the command's action, which is not run here: a fuzzed action would write files.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/command_registry.h"
#include "common/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"ferry"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(word);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  std::ostringstream out, err;
  const auto action = ferry::app::parse_command_line(static_cast<int>(argv.size()), argv.data(), out, err);
  const bool parse_ended_the_run = !out.str().empty() || !err.str().empty();
  if (parse_ended_the_run) {
    const int code = action();
    FERRY_CHECK(code == ferry::app::kSuccess || code == ferry::app::kBadInput);
    FERRY_CHECK(code == ferry::app::kSuccess || err.str().rfind("ferry: error: ", 0) == 0);
  }
  return 0;
}
