#pragma once
// Crash isolation: each instance runs in a forked worker process of its own, under the campaign's
// time and memory limits. A worker that crashes, is killed, overruns a limit or throws becomes an
// `error` (or `invalid`) result carrying the tail of its stderr; the campaign goes on.
#include <chrono>
#include <filesystem>
#include <map>
#include <utility>

#include "campaign/instance_runner.h"
#include "campaign/spec.h"

namespace ferry::campaign {

class WorkerPool {
 public:
  WorkerPool(const InstanceRunner& runner, const Limits& limits) : runner_(runner), limits_(limits) {}
  /// Kills (SIGKILL) and reaps the workers still running.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Forks a worker that runs `task`, its stdout and stderr going to `log` (created). `key` names it
  /// in wait_one()'s answer.
  void start(int key, const InstanceTask& task, const std::filesystem::path& log);
  int running() const { return static_cast<int>(workers_.size()); }
  /// Waits until a worker ends (or overruns its time limit, and is killed); returns its key and its
  /// result (the runner's fields only). Requires running() > 0.
  std::pair<int, InstanceResult> wait_one();

 private:
  struct Worker {
    int pid = -1;
    int result_fd = -1;  // the read end of the pipe the worker writes its result line into
    std::string received;
    std::filesystem::path log;
    std::chrono::steady_clock::time_point started;
    bool timed_out = false;
  };
  InstanceResult finish(Worker& worker, int wait_status) const;

  const InstanceRunner& runner_;
  Limits limits_;
  std::map<int, Worker> workers_;
};

/// The last `bytes` of a file (whole lines where possible), for error records.
std::string file_tail(const std::filesystem::path& path, std::size_t bytes = 2000);

}  // namespace ferry::campaign
