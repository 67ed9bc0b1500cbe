#pragma once
// The campaign's reports (docs/campaigns.md, "Results"): campaign.csv, campaign.json (the spec and
// the environment), summary.md (success rates with Wilson intervals, failure kinds, quantiles) and
// its PNG plots.
#include <filesystem>
#include <string>
#include <vector>

#include "campaign/instance_runner.h"
#include "campaign/spec.h"

namespace ferry::campaign {

/// Where and how a campaign ran, for campaign.json.
struct Environment {
  std::string ferry_version, host, date_utc, shard;
  int cores = 0, jobs = 0;
};
Environment this_environment(const std::string& ferry_version, const std::string& shard, int jobs);

/// The Wilson score interval of a proportion at 95 % (z = 1.959964): for k successes of n,
/// (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n). n = 0 gives [0, 1].
struct Interval {
  double low = 0, high = 1;
};
Interval wilson_interval(int successes, int trials);

/// The q-quantile (0 ≤ q ≤ 1) of `values` by linear interpolation between order statistics
/// (Hyndman–Fan type 7, R's default): h = (n − 1) q. NaN for an empty list.
double quantile(std::vector<double> values, double q);

/// Writes campaign.csv, campaign.json, summary.md and the plots into `root` (results in any order;
/// they are reported by instance index).
void write_reports(const std::filesystem::path& root, const Campaign& campaign, std::vector<InstanceResult> results,
                   const Environment& environment);

}  // namespace ferry::campaign
