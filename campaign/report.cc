#include "campaign/report.h"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#ifdef FERRY_WITH_RENDERING
#include "campaign/plot.h"
#endif
#include "campaign/results.h"
#include "common/atomic_file.h"
#include "common/utc_time.h"

namespace ferry::campaign {
namespace fs = std::filesystem;
using nlohmann::json;

Environment this_environment(const std::string& ferry_version, const std::string& shard, int jobs) {
  Environment e;
  e.ferry_version = ferry_version;
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) == 0) e.host = host;
  e.date_utc = utc_now();
  e.cores = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  e.shard = shard;
  e.jobs = jobs;
  return e;
}

Interval wilson_interval(int successes, int trials) {
  if (trials <= 0) return {0, 1};
  constexpr double z = 1.959963984540054;  // the 97.5 % point of the standard normal
  const double n = trials, p = successes / n;
  const double denominator = 1 + z * z / n;
  const double centre = (p + z * z / (2 * n)) / denominator;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1) * q;
  const std::size_t low = static_cast<std::size_t>(std::floor(h));
  if (low + 1 >= values.size()) return values.back();
  return values[low] + (h - static_cast<double>(low)) * (values[low + 1] - values[low]);
}

namespace {

std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "–";
  if (std::isinf(value)) return value > 0 ? "∞" : "−∞";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string percent(double fraction) { return fixed(100 * fraction, 1) + " %"; }

// A table row of success counts: "| label | n | pass | rate | [low, high] |".
std::string rate_row(const std::string& label, int pass, int n) {
  const Interval ci = wilson_interval(pass, n);
  return "| " + label + " | " + std::to_string(n) + " | " + std::to_string(pass) + " | " + percent(n ? double(pass) / n : 0) + " | " +
         percent(ci.low) + " – " + percent(ci.high) + " |\n";
}

// Rates grouped by a key, keys in first-seen order of the sorted results.
template <typename Key>
std::string rate_table(const std::string& heading, const std::vector<InstanceResult>& results, Key key) {
  std::vector<std::string> order;
  std::map<std::string, std::pair<int, int>> counts;  // pass, n
  for (const InstanceResult& r : results) {
    const std::string k = key(r);
    if (!counts.count(k)) order.push_back(k);
    counts[k].first += r.status == InstanceStatus::kPass;
    counts[k].second += 1;
  }
  std::string md = "| " + heading + " | instances | pass | success rate | 95 % Wilson interval |\n|---|---|---|---|---|\n";
  for (const std::string& k : order) md += rate_row(k, counts[k].first, counts[k].second);
  return md + "\n";
}

double body_clearance(const InstanceResult& r) {
  return std::min({r.clearance.agent_agent, r.clearance.agent_object, r.clearance.object_object});
}

std::string quantile_row(const std::string& label, const std::vector<double>& all, int digits) {
  std::vector<double> values;
  for (double v : all)
    if (std::isfinite(v)) values.push_back(v);
  std::string row = "| " + label + " | " + std::to_string(values.size());
  for (double q : {0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0}) row += " | " + fixed(quantile(values, q), digits);
  return row + " |\n";
}

std::string failure_kind(const InstanceResult& r) {
  if (r.status != InstanceStatus::kFail) return status_name(r.status);
  if (r.rounds_stuck > 0) return "fail: a round stuck";
  if (r.rounds_timeout > 0) return "fail: a round timed out";
  if (r.rounds_reached < r.rounds_planned) return "fail: a round not reached";
  return "fail: verification";
}

std::string summary_markdown(const Campaign& campaign, const std::vector<InstanceResult>& results, const Environment& environment,
                             const std::vector<std::string>& plots, const std::string& plot_note) {
  const Spec& spec = campaign.spec;
  std::ostringstream md;
  md << "# Campaign " << spec.name << "\n\n";
  md << "Spec `" << spec.source.filename().string() << "` (fingerprint " << campaign.fingerprint << "), shard " << environment.shard << ": "
     << results.size() << " instances reported of " << campaign.instance_count << "; " << spec.seeds.size() << " seeds, cycles "
     << spec.cycles << ", keep " << keep_name(spec.keep) << ".\n\n";
  md << "## Success rate\n\nAn instance succeeds when every round reached its goals and strict verification passed. Intervals are "
        "Wilson score intervals at 95 %.\n\n";
  md << rate_table("all", results, [](const InstanceResult&) { return std::string("all"); });
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s)
    md << rate_table("`" + spec.sweeps[s].path + "`", results, [s](const InstanceResult& r) { return r.values[s]; });
  std::set<int> team_sizes;
  for (const InstanceResult& r : results) team_sizes.insert(r.agents);
  if (team_sizes.size() > 1) md << rate_table("agents N", results, [](const InstanceResult& r) { return std::to_string(r.agents); });

  md << "## Outcomes\n\n| outcome | instances |\n|---|---|\n";
  std::map<std::string, int> kinds, clauses;
  for (const InstanceResult& r : results) {
    ++kinds[failure_kind(r)];
    for (const std::string& c : r.violated_clauses) ++clauses[c];
  }
  for (const auto& [kind, n] : kinds) md << "| " << kind << " | " << n << " |\n";
  md << "\n";
  if (!clauses.empty()) {
    md << "Violated clauses (instances in which each occurs):\n\n| clause | instances |\n|---|---|\n";
    for (const auto& [clause, n] : clauses) md << "| " << clause << " | " << n << " |\n";
    md << "\n";
  }

  auto column = [&](auto get) {
    std::vector<double> values;
    for (const InstanceResult& r : results) values.push_back(get(r));
    return values;
  };
  md << "## Clearances (m)\n\nThe smallest over each instance's run, from the strict verifier (instances that simulated a pair of "
        "that kind).\n\n| kind | instances | min | 5 % | 25 % | median | 75 % | 95 % | max |\n|---|---|---|---|---|---|---|---|---|\n";
  md << quantile_row("agent–agent", column([](const InstanceResult& r) { return r.clearance.agent_agent; }), 4);
  md << quantile_row("agent–object", column([](const InstanceResult& r) { return r.clearance.agent_object; }), 4);
  md << quantile_row("object–object", column([](const InstanceResult& r) { return r.clearance.object_object; }), 4);
  md << quantile_row("body–body (the smallest of the three)", column([](const InstanceResult& r) { return body_clearance(r); }), 4);
  md << quantile_row("region boundary", column([](const InstanceResult& r) { return r.clearance.region_boundary; }), 4);
  md << "\n## Times (s)\n\nWall-clock times vary from run to run; the simulated time does not.\n\n"
        "| time | instances | min | 5 % | 25 % | median | 75 % | 95 % | max |\n|---|---|---|---|---|---|---|---|---|\n";
  md << quantile_row("simulated", column([](const InstanceResult& r) { return r.simulated_time; }), 3);
  md << quantile_row("wall, whole instance", column([](const InstanceResult& r) { return r.wall.total; }), 3);
  md << quantile_row("wall, planning", column([](const InstanceResult& r) { return r.wall.plan; }), 3);
  md << quantile_row("wall, simulation", column([](const InstanceResult& r) { return r.wall.simulate; }), 3);
  md << quantile_row("wall, verification", column([](const InstanceResult& r) { return r.wall.verify; }), 3);
  md << "\n";
  if (!plots.empty() || !plot_note.empty()) md << "## Plots\n\n";
  for (const std::string& plot : plots) md << "![" << plot << "](" << plot << ")\n\n";
  if (!plot_note.empty()) md << plot_note << "\n\n";

  std::vector<const InstanceResult*> failures;
  for (const InstanceResult& r : results)
    if (r.status != InstanceStatus::kPass) failures.push_back(&r);
  if (!failures.empty()) {
    md << "## Instances that did not pass\n\n";
    if (spec.keep != Keep::kSummaries) md << "Each has its folder in `failures/ID/` with the command that reproduces it (`repro.txt`).\n\n";
    const std::size_t shown = std::min<std::size_t>(failures.size(), 50);
    for (std::size_t i = 0; i < shown; ++i) md << "- " << failures[i]->id << " (" << status_name(failures[i]->status) << "): " << failures[i]->failure << "\n";
    if (shown < failures.size()) md << "- … " << failures.size() - shown << " more in campaign.csv\n";
  }
  return md.str();
}

}  // namespace

void write_reports(const fs::path& root, const Campaign& campaign, std::vector<InstanceResult> results, const Environment& environment) {
  std::sort(results.begin(), results.end(), [](const InstanceResult& a, const InstanceResult& b) { return a.index < b.index; });
  write_file_atomically(root / "campaign.csv", results_csv(campaign.spec, results), Replace::kFileOfOwnedFolder);

  std::map<std::string, int> counts;
  for (const InstanceResult& r : results) ++counts[status_name(r.status)];
  const json document = {{"format", "ferry-campaign-1"},
                         {"campaign", campaign.spec.name},
                         {"spec", {{"path", campaign.spec.source.string()}, {"text", campaign.spec.text}}},
                         {"fingerprint", campaign.fingerprint},
                         {"instances", campaign.instance_count},
                         {"reported", results.size()},
                         {"counts", counts},
                         {"environment",
                          {{"ferry_version", environment.ferry_version},
                           {"host", environment.host},
                           {"cores", environment.cores},
                           {"jobs", environment.jobs},
                           {"shard", environment.shard},
                           {"date_utc", environment.date_utc}}}};
  write_file_atomically(root / "campaign.json", document.dump(2, ' ', false, json::error_handler_t::replace) + "\n", Replace::kFileOfOwnedFolder);

  std::vector<std::string> plots;
  std::string note;
#ifndef FERRY_WITH_RENDERING
  note = "Plots skipped: this build has rendering switched off (FERRY_WITH_RENDERING=OFF).";
#else
  if (!results.empty()) {
    // Success rate against the team size N, with Wilson intervals as error bars.
    std::map<int, std::pair<int, int>> by_n;
    for (const InstanceResult& r : results) {
      by_n[r.agents].first += r.status == InstanceStatus::kPass;
      by_n[r.agents].second += 1;
    }
    Chart rate{"Success rate vs team size (95 % Wilson intervals)", "agents N", "success rate", {}, {}, {}, {}, true, true, 1.0};
    for (const auto& [n, c] : by_n) {
      const Interval ci = wilson_interval(c.first, c.second);
      rate.x.push_back(n);
      rate.y.push_back(double(c.first) / c.second);
      rate.y_low.push_back(ci.low);
      rate.y_high.push_back(ci.high);
    }
    write_chart(root / "success_rate.png", rate);
    plots.push_back("success_rate.png");
    std::vector<double> clearances;
    for (const InstanceResult& r : results)
      if (std::isfinite(body_clearance(r))) clearances.push_back(body_clearance(r));
    if (!clearances.empty()) {
      write_histogram(root / "clearance_histogram.png", "Smallest body-body clearance per instance", "clearance (m)", clearances, 20);
      plots.push_back("clearance_histogram.png");
    }
    Chart wall{"Wall time vs transition-system size", "reachable TS states (0: explicit rounds)", "wall time per instance (s)", {}, {}, {}, {}, false, true, 0};
    for (const InstanceResult& r : results) {
      wall.x.push_back(static_cast<double>(r.ts_states));
      wall.y.push_back(r.wall.total);
    }
    write_chart(root / "wall_time_vs_ts.png", wall);
    plots.push_back("wall_time_vs_ts.png");
  }
#endif
  write_file_atomically(root / "summary.md", summary_markdown(campaign, results, environment, plots, note), Replace::kFileOfOwnedFolder);
}

}  // namespace ferry::campaign
