#pragma once
// Scratch folders for tests. ctest runs every test case as its own process, several at a time, so a
// folder is private only if its name carries both the test and the process id.
#include <filesystem>
#include <string>

namespace ferry::test {

/// A fresh, empty folder under the system's temporary folder, removed by the destructor. It is named
/// after the running test and the process id; pass a label instead when no test is running (suite
/// set-up, function-level statics).
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& label = "");
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace ferry::test
