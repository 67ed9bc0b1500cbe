#pragma once
// Stand-in InstanceRunners for the campaign tests: their results follow from the instance's scenario
// file alone (seed and kappa), like a real run's, but cost nothing; some crash, hang or exhaust memory.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <new>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "campaign/instance_runner.h"
#include "common/errors.h"

namespace ferry::test {

inline double scenario_number(const std::filesystem::path& scenario, const std::string& key) {
  std::ifstream in(scenario);
  std::stringstream text;
  text << in.rdbuf();
  std::smatch match;
  const std::string content = text.str();
  if (!std::regex_search(content, match, std::regex(key + ": ([0-9.]+)"))) return -1;
  return std::stod(match[1]);
}

enum class Misbehaviour { kNone, kCrash, kHang, kMemory, kSlow, kRefuse };

/// Seed 2 misbehaves as told; every instance otherwise "passes" unless (seed + kappa) is a multiple of 3.
class StandInRunner : public campaign::InstanceRunner {
 public:
  explicit StandInRunner(Misbehaviour m = Misbehaviour::kNone) : misbehaviour_(m) {}
  campaign::InstanceResult run(const campaign::InstanceTask& task) const override {
    const double seed = scenario_number(task.scenario, "seed"), kappa = scenario_number(task.scenario, "kappa");
    if (misbehaviour_ == Misbehaviour::kSlow) std::this_thread::sleep_for(std::chrono::milliseconds(150));
    if (seed == 2) {
      std::cerr << "stand-in: misbehaving now" << std::endl;
      if (misbehaviour_ == Misbehaviour::kCrash) std::abort();
      if (misbehaviour_ == Misbehaviour::kRefuse) throw InputError("stand-in: this scenario is refused");
      if (misbehaviour_ == Misbehaviour::kHang) std::this_thread::sleep_for(std::chrono::seconds(60));
      if (misbehaviour_ == Misbehaviour::kMemory) {
        std::vector<char> huge(std::size_t{8} << 30, 1);
        std::cerr << huge[12345] << std::endl;
      }
    }
    campaign::InstanceResult r;
    const bool pass = static_cast<int>(seed + kappa) % 3 != 0;
    r.status = pass ? campaign::InstanceStatus::kPass : campaign::InstanceStatus::kFail;
    r.failure = pass ? "" : "stand-in failure";
    r.plan_status = "explicit";
    r.rounds_planned = r.rounds_run = 1;
    r.rounds_reached = pass ? 1 : 0;
    r.rounds_stuck = pass ? 0 : 1;
    r.verdict = pass ? "pass" : "fail";
    if (!pass) r.violated_clauses = {"Def. 3 (i)"};
    r.clearance = {0.1 * seed, 0.01 * kappa, std::numeric_limits<double>::infinity(), 0.5};
    r.simulated_time = seed * kappa;
    r.wall.total = 0.001;
    return r;
  }

 private:
  Misbehaviour misbehaviour_;
};

}  // namespace ferry::test
