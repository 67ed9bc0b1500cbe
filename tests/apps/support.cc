#include "support.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace ferry::test {
namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

ProcessResult run_ferry(const std::vector<std::string>& args, const fs::path& cwd) {
  fs::create_directories(cwd);
  const fs::path capture = fs::temp_directory_path() / ("ferry_capture_" + std::to_string(::getpid()));
  fs::create_directories(capture);
  const fs::path out_file = capture / "stdout", err_file = capture / "stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(127);
    const int out = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<std::string> copies = args;
    std::string program = FERRY_BINARY;
    std::vector<char*> argv{program.data()};
    for (std::string& a : copies) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(out_file);
  result.err = slurp(err_file);
  fs::remove_all(capture);
  return result;
}

ScratchFolder::ScratchFolder(const std::string& name) {
  std::string label = name;
  if (label.empty()) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    label = std::string(info->test_suite_name()) + "_" + info->name();
  }
  path_ = fs::temp_directory_path() / ("ferry_" + label + "_" + std::to_string(::getpid()));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchFolder::~ScratchFolder() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

}  // namespace ferry::test
