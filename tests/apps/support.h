#pragma once
// Running the `ferry` program from tests.
#include <filesystem>
#include <string>
#include <vector>

namespace ferry::test {

struct ProcessResult {
  int exit_code = -1;  ///< 128 + signal when killed
  std::string out, err;
};

/// Runs the ferry binary with `args` in the folder `cwd` (created if missing), capturing stdout and
/// stderr (through files in a scratch folder outside `cwd`, so `cwd` sees only what ferry writes).
ProcessResult run_ferry(const std::vector<std::string>& args, const std::filesystem::path& cwd);

std::string slurp(const std::filesystem::path& path);

/// A fresh, empty scratch folder, removed by the destructor; named after the running test unless a
/// name is given (suite set-up runs outside any test).
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& name = "");
  ~ScratchFolder();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace ferry::test
