#pragma once
// A campaign: many instances of one experiment (docs/campaigns.md documents the YAML field by
// field). The spec names a base scenario or a generator, parameter sweeps and seeds; expanding it
// gives the instances, each a complete scenario text that `ferry run` accepts on its own. A loaded
// campaign holds no instance: each is made again from the spec, its index and its seed when it is
// needed (the same text every time), so that the campaign's memory does not grow with its size.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace ferry::campaign {

/// What a campaign keeps of each instance besides its row in the results.
enum class Keep { kEverything, kFailures, kSummaries };
const char* keep_name(Keep keep);

/// Per-instance limits; an instance past one is recorded as `error`.
struct Limits {
  double time = 600;           ///< wall-clock seconds
  std::uint64_t memory = 4096;  ///< MiB of address space
};

/// One swept parameter: a scenario path (`control.kappa`, `regions[0].radius`) or a generator path
/// (`generator.agents.count`), and its values as written in the spec.
struct Sweep {
  std::string path;
  std::vector<std::string> values;
};

struct Spec {
  std::string name;
  std::filesystem::path source;  ///< absolute path of the spec file
  std::string text;              ///< the spec file's content (recorded in campaign.json)
  std::vector<Sweep> sweeps;     ///< in spec order; the first varies slowest
  std::vector<std::uint64_t> seeds;
  int cycles = 1;
  Keep keep = Keep::kFailures;
  bool figures = false;
  Limits limits;
};

/// One instance: its position in the expansion, its parameters and its scenario.
struct Instance {
  int index = 0;                   ///< 0-based position in the expansion (sweeps, then seeds)
  std::string id;                  ///< the index, zero-padded to a common width: "0007"
  std::vector<std::string> values;  ///< one per sweep, as written in the spec
  std::uint64_t seed = 1;
  int agents = 0, objects = 0, regions = 0;  ///< the scenario's counts (N, M, K)
  std::string scenario_yaml;       ///< the complete scenario (model paths absolute)
};

namespace internal {
struct Expansion;  // the parsed spec that instance() expands (campaign/spec.cc)
}

/// A loaded spec and the way to expand it.
struct Campaign {
  Spec spec;
  int instance_count = 0;
  int id_width = 4;  ///< digits of every instance id
  /// FNV-1a hash of everything that determines the results (every instance's scenario, cycles,
  /// figures, limits): a resumed or merged folder must carry the same one.
  std::string fingerprint;
  std::shared_ptr<const internal::Expansion> expansion;

  /// Instance `index` (0 ≤ index < instance_count), scenario included: made from the spec each call,
  /// the same every time (load_campaign validated them all).
  Instance instance(int index) const;
  /// Its id ("0007") alone, without making the scenario.
  std::string instance_id(int index) const;
};

/// The most instances one spec may expand to (a spec is a few lines; a typo in a range must not
/// make millions of scenarios).
inline constexpr int kMaxInstances = 100000;

/// Loads a campaign spec, validates every field and expands it once; every instance's scenario is
/// validated as `ferry check` would and hashed into the fingerprint, then dropped. Throws ferry::InputError "FILE:LINE:COL: field: problem" on any
/// problem (nothing is written).
Campaign load_campaign(const std::filesystem::path& spec_path);

}  // namespace ferry::campaign
