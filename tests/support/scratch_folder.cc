#include "scratch_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace ferry::test {
namespace fs = std::filesystem;

ScratchFolder::ScratchFolder(const std::string& label) {
  std::string name = label;
  if (name.empty()) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name = std::string(info->test_suite_name()) + "_" + info->name();
  }
  path_ = fs::temp_directory_path() / ("ferry_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchFolder::~ScratchFolder() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

}  // namespace ferry::test
