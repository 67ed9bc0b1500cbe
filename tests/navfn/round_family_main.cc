// round_family: runs the generated round family (tests/navfn/round_family.h) through the round
// executor and the strict verifier and prints one line per case and the summary table of
// docs/control.md. A measurement tool, not a test (the CI suite runs two of its cases,
// round_family_test).
//
//   round_family [--only TEXT] [--out DIR]
//
// --only runs the cases whose name contains TEXT; --out writes every case's scenario to DIR (and the
// trajectory of every case that is not reached or does not verify), to reproduce it with
// `ferry simulate DIR/NAME.yaml` and `ferry verify --strict`. Exit status 0 when every case reached
// and verified, 1 otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "common/atomic_file.h"
#include "navfn/round_executor.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "tests/navfn/round_family.h"
#include "verify/verifier.h"

namespace {

namespace fs = std::filesystem;
using namespace ferry;

struct Result {
  navfn::family::Case spec;
  int objects = 0;  // as generated (may be fewer than asked)
  RoundStatus status = RoundStatus::kDone;  // of the last round run
  bool verified = false;
  double round_time = 0;  // simulated s
  // The round's median and worst time to goal over its agents (docs/control.md, "Time to goal"); NaN
  // when no agent arrived.
  double median_time_to_goal = 0, worst_time_to_goal = 0;
  double wall_time = 0;   // s
  int escapes = 0;  // stall escapes used
  int replans = 0;  // splits into sub-rounds (docs/control.md, round splitting)
  long saturated_steps = 0;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

Result run_case(const navfn::family::Case& spec, const std::string& out_dir) {
  const std::string yaml = navfn::family::scenario_yaml(spec, FERRY_ASSETS_DIR);
  const fs::path path = out_dir.empty() ? fs::temp_directory_path() / (spec.name() + ".yaml")
                                        : fs::path(out_dir) / (spec.name() + ".yaml");
  if (!out_dir.empty()) write_file_atomically(path, yaml);
  const scenario::Scenario s = scenario::load_scenario_text(yaml, path);
  Result result;
  result.spec = spec;
  result.objects = static_cast<int>(s.objects.size());
  const scenario::Trajectory trajectory = navfn::run_rounds(s, s.rounds);
  for (const scenario::RoundRecord& record : trajectory.rounds) {
    result.status = record.status;
    result.round_time += record.t_end - record.t_start;
    result.wall_time += record.wall_time;
    result.saturated_steps += record.saturated_steps;
    result.escapes += static_cast<int>(record.escapes.size());
    result.replans += static_cast<int>(record.sub_rounds.size());
    result.median_time_to_goal = navfn::median_time_to_goal(record.time_to_goal);
    result.worst_time_to_goal = navfn::worst_time_to_goal(record.time_to_goal);
  }
  verify::Options options;
  options.strict = true;
  const verify::Report report = verify::verify(s, trajectory, s.rounds, options);
  result.verified = report.pass;
  const bool good = result.status == RoundStatus::kReached && result.verified;
  if (!good && !out_dir.empty()) scenario::write_trajectory(fs::path(out_dir) / (spec.name() + ".csv"), s, trajectory);
  if (!good) {
    for (const scenario::RoundRecord& record : trajectory.rounds) {
      if (!record.detail.empty()) std::cout << "    " << record.detail << "\n";
    }
    if (!report.pass) std::cout << verify::report_summary(report);
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  std::string only, out_dir;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if ((arg == "--only" || arg == "--out") && a + 1 < argc) {
      (arg == "--only" ? only : out_dir) = argv[++a];
    } else {
      std::cerr << "usage: round_family [--only TEXT] [--out DIR]\n";
      return 2;
    }
  }
  if (!out_dir.empty()) fs::create_directories(out_dir);
  std::vector<Result> results;
  for (const navfn::family::Case& spec : navfn::family::standard_family()) {
    if (spec.name().find(only) == std::string::npos) continue;
    results.push_back(run_case(spec, out_dir));
    const Result& r = results.back();
    std::printf("%-34s %-9s verify %-4s round %7.2f s  time to goal %6.2f / %6.2f s  wall %6.2f s  escapes %d  "
                "replans %d  saturated %ld\n",
                spec.name().c_str(), status_name(r.status), r.verified ? "pass" : "FAIL", r.round_time,
                r.median_time_to_goal, r.worst_time_to_goal, r.wall_time, r.escapes, r.replans, r.saturated_steps);
    std::fflush(stdout);
  }

  // The table of docs/control.md: one row per (pattern, N).
  std::map<std::pair<std::string, int>, std::vector<const Result*>> groups;
  for (const Result& r : results) {
    const std::string kind = r.spec.name().substr(0, r.spec.name().find("-n"));
    groups[{kind, r.spec.agents}].push_back(&r);
  }
  std::printf("\n| layout | N | K | objects | rounds | reached + strict pass | timeout / stuck / collision | escapes | replans | "
              "rounds with a clamped torque | time to goal: median of the rounds' medians / worst (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  int good = 0;
  const auto range = [](int low, int high) {
    return low == high ? std::to_string(low) : std::to_string(low) + "–" + std::to_string(high);
  };
  for (const auto& [key, members] : groups) {
    int reached = 0, escapes = 0, replans = 0, clamped = 0, timeouts = 0, stuck = 0, collisions = 0;
    int k_min = 1 << 30, k_max = 0, o_min = 1 << 30, o_max = 0;
    std::vector<double> medians;  // of the rounds' median times to goal
    double worst = 0;             // the largest time to goal of any agent of the group
    for (const Result* r : members) {
      reached += r->status == RoundStatus::kReached && r->verified;
      timeouts += r->status == RoundStatus::kTimeout;
      stuck += r->status == RoundStatus::kStuck;
      collisions += r->status == RoundStatus::kCollision;
      escapes += r->escapes;
      replans += r->replans;
      clamped += r->saturated_steps > 0;
      if (std::isfinite(r->median_time_to_goal)) medians.push_back(r->median_time_to_goal);
      if (std::isfinite(r->worst_time_to_goal)) worst = std::max(worst, r->worst_time_to_goal);
      k_min = std::min(k_min, r->spec.regions);
      k_max = std::max(k_max, r->spec.regions);
      o_min = std::min(o_min, r->objects);
      o_max = std::max(o_max, r->objects);
    }
    good += reached;
    std::printf("| %s | %d | %s | %s | %zu | %d | %d / %d / %d | %d | %d | %d | %.1f / %.1f |\n", key.first.c_str(),
                key.second, range(k_min, k_max).c_str(), range(o_min, o_max).c_str(), members.size(), reached, timeouts,
                stuck, collisions, escapes, replans, clamped, median(medians), worst);
  }
  std::printf("\n%d of %zu rounds reached and verified (strict)\n", good, results.size());
  return good == static_cast<int>(results.size()) ? 0 : 1;
}
