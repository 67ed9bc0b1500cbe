#pragma once
// The scenario generator of a campaign spec (docs/campaigns.md, "Generator"): region layouts whose
// spacing follows the paper's partition conditions (Sec. 3), N agents and M objects at random
// distinct starts, grasped objects, and either one round of random goals or LTL tasks from templates.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>

#include "common/internal/yaml_reader.h"

namespace ferry::campaign::internal {

/// Generator fields replaced by a sweep: full field path ("generator.agents.count") to the sweep's
/// value node (so that errors point at the value in the spec).
using Overrides = std::map<std::string, YAML::Node>;

/// The scenario YAML the `generator` map describes for one seed. `spec_folder` resolves model
/// paths; every field read is looked up in `overrides` first, and its path is added to `read`.
YAML::Node generate_scenario(const YamlReader& reader, const YAML::Node& generator, const Overrides& overrides,
                             const std::filesystem::path& spec_folder, std::uint64_t seed, std::set<std::string>& read);

}  // namespace ferry::campaign::internal
