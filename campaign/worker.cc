#include "campaign/worker.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <new>
#include <vector>

#include "campaign/internal/generator.h"
#include "campaign/results.h"
#include "common/errors.h"

namespace ferry::campaign {
namespace fs = std::filesystem;

namespace {

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// The worker's side: limits, redirected output, the run, the result line down the pipe. It leaves
// with _exit, so that nothing of the parent's (buffers, atexit handlers, locks) runs twice.
[[noreturn]] void run_worker(const InstanceRunner& runner, const InstanceTask& task, const Limits& limits, const fs::path& log, int result_fd,
                             pid_t campaign) {
  // A worker dies with its campaign (a killed campaign loses only the instances in flight, and
  // nothing of it keeps running), and it keeps no descriptor of the campaign's but its result pipe:
  // an inherited copy of the folder's lock would hold it after the campaign died, and a rerun
  // would be refused as a second writer.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != campaign) ::_exit(1);
  if (result_fd > STDERR_FILENO + 1) ::close_range(STDERR_FILENO + 1, static_cast<unsigned>(result_fd) - 1, 0);
  ::close_range(static_cast<unsigned>(result_fd) + 1, ~0U, 0);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd >= 0) {
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::close(log_fd);
  }
  const rlim_t bytes = static_cast<rlim_t>(limits.memory) << 20;
  const struct rlimit memory {bytes, bytes};
  ::setrlimit(RLIMIT_AS, &memory);
  InstanceResult result;
  try {
    result = runner.run(task);
  } catch (const InputError& error) {
    result.status = InstanceStatus::kInvalid;
    result.failure = error.what();
  } catch (const std::bad_alloc&) {
    result.status = InstanceStatus::kError;
    result.failure = "out of memory (the limit is " + std::to_string(limits.memory) + " MiB of address space, limits.memory)";
  } catch (const std::exception& error) {
    result.status = InstanceStatus::kError;
    result.failure = std::string("the run threw: ") + error.what();
  }
  write_all(result_fd, result_line(result) + "\n");
  ::_exit(0);
}

std::string signal_text(int number) {
  const char* name = ::strsignal(number);
  return "killed by signal " + std::to_string(number) + (name ? std::string(" (") + name + ")" : std::string());
}

}  // namespace

std::string file_tail(const fs::path& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > static_cast<std::streamoff>(bytes) ? size - static_cast<std::streamoff>(bytes) : 0;
  in.seekg(start);
  std::string tail(static_cast<std::size_t>(size - start), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  if (start > 0) {
    const std::size_t newline = tail.find('\n');
    if (newline != std::string::npos) tail.erase(0, newline + 1);
  }
  return tail;
}

WorkerPool::~WorkerPool() {
  for (auto& [key, worker] : workers_) {
    ::kill(worker.pid, SIGKILL);
    ::waitpid(worker.pid, nullptr, 0);
    ::close(worker.result_fd);
  }
}

void WorkerPool::start(int key, const InstanceTask& task, const fs::path& log) {
  FERRY_CHECK(!workers_.count(key));
  int pipe_fds[2];
  FERRY_CHECK(::pipe2(pipe_fds, O_CLOEXEC) == 0);
  std::fflush(nullptr);  // the worker must not inherit and flush the parent's buffered output
  const pid_t campaign = ::getpid();
  const pid_t pid = ::fork();
  FERRY_CHECK(pid >= 0);
  if (pid == 0) run_worker(runner_, task, limits_, log, pipe_fds[1], campaign);
  ::close(pipe_fds[1]);
  ::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  workers_[key] = Worker{pid, pipe_fds[0], "", log, std::chrono::steady_clock::now(), false};
}

std::pair<int, InstanceResult> WorkerPool::wait_one() {
  FERRY_CHECK(!workers_.empty());
  for (;;) {
    // Drain every pipe (a worker blocks on a full one), then look for ended or overdue workers.
    std::vector<pollfd> fds;
    for (auto& [key, worker] : workers_) fds.push_back({worker.result_fd, POLLIN, 0});
    ::poll(fds.data(), fds.size(), 50);
    for (auto& [key, worker] : workers_) {
      char buffer[65536];
      ssize_t n;
      while ((n = ::read(worker.result_fd, buffer, sizeof buffer)) > 0) worker.received.append(buffer, static_cast<std::size_t>(n));
    }
    const auto now = std::chrono::steady_clock::now();
    for (auto it = workers_.begin(); it != workers_.end(); ++it) {
      Worker& worker = it->second;
      if (!worker.timed_out && std::chrono::duration<double>(now - worker.started).count() > limits_.time) {
        ::kill(worker.pid, SIGKILL);
        worker.timed_out = true;
      }
      int status = 0;
      if (::waitpid(worker.pid, &status, WNOHANG) != worker.pid) continue;
      char buffer[65536];
      ssize_t n;
      while ((n = ::read(worker.result_fd, buffer, sizeof buffer)) > 0) worker.received.append(buffer, static_cast<std::size_t>(n));
      ::close(worker.result_fd);
      const int key = it->first;
      InstanceResult result = finish(worker, status);
      workers_.erase(it);
      return {key, result};
    }
  }
}

InstanceResult WorkerPool::finish(Worker& worker, int wait_status) const {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - worker.started).count();
  InstanceResult result;
  bool parsed = false;
  if (!worker.timed_out && WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0 && !worker.received.empty()) {
    try {
      result = parse_result_line(worker.received.substr(0, worker.received.find('\n')), "the worker's result");
      parsed = true;
    } catch (const InputError&) {
    }
  }
  if (!parsed) {
    result = InstanceResult{};
    result.status = InstanceStatus::kError;
    if (worker.timed_out)
      result.failure = "exceeded the time limit of " + full_precision(limits_.time) + " s (limits.time); killed";
    else if (WIFSIGNALED(wait_status))
      result.failure = "the worker was " + signal_text(WTERMSIG(wait_status));
    else if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) != 0)
      result.failure = "the worker exited with status " + std::to_string(WEXITSTATUS(wait_status));
    else
      result.failure = "the worker ended without a result";
  }
  if (result.status == InstanceStatus::kError || result.status == InstanceStatus::kInvalid) result.stderr_tail = file_tail(worker.log);
  if (result.wall.total == 0) result.wall.total = seconds;
  return result;
}

}  // namespace ferry::campaign
