#pragma once
// The records of a campaign: one JSON line per finished instance in results.jsonl (the resumable
// store, appended atomically) and one row per instance in campaign.csv (docs/campaigns.md, "Results").
#include <string>
#include <vector>

#include "campaign/instance_runner.h"
#include "campaign/spec.h"

namespace ferry::campaign {

/// The result as one line of JSON (no newline). Non-finite clearances are written as strings
/// ("inf", "nan") so that the line is plain JSON.
std::string result_line(const InstanceResult& result);
/// Reads a line written by result_line; throws ferry::InputError naming `where` when it is not one.
InstanceResult parse_result_line(const std::string& line, const std::string& where);

/// campaign.csv: a header and one row per result, in the order given. Every column but the wall_*
/// ones is the same for the same spec on every run, whatever -j, --shard or --mpi.
std::string results_csv(const Spec& spec, const std::vector<InstanceResult>& results);

}  // namespace ferry::campaign
