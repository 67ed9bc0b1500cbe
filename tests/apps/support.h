#pragma once
// Running the `ferry` program from tests.
#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_folder.h"

namespace ferry::test {

struct ProcessResult {
  int exit_code = -1;  ///< 128 + signal when killed
  std::string out, err;
};

/// Runs the ferry binary with `args` in the folder `cwd` (created if missing), capturing stdout and
/// stderr (through files in a scratch folder outside `cwd`, so `cwd` sees only what ferry writes).
ProcessResult run_ferry(const std::vector<std::string>& args, const std::filesystem::path& cwd);

std::string slurp(const std::filesystem::path& path);

}  // namespace ferry::test
