#include "campaign/spec.h"

#include <malloc.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "campaign/internal/generator.h"
#include "common/errors.h"
#include "common/internal/yaml_reader.h"
#include "common/read_file.h"
#include "scenario/scenario.h"

namespace ferry::campaign {
namespace fs = std::filesystem;

const char* keep_name(Keep keep) {
  switch (keep) {
    case Keep::kEverything: return "everything";
    case Keep::kFailures: return "failures";
    case Keep::kSummaries: return "summaries";
  }
  return "?";
}

namespace {

// One value of a parameter: its text and the node it came from (for error positions; a value made
// from a range has none of its own and is blamed on the range).
struct Value {
  std::string text;
  YAML::Node node;
};

struct Parameter {
  std::string path;
  std::string field;  // where the spec names it: "sweep.control.kappa", "set.simulation.dt"
  YAML::Node key;     // the spec's key node, for errors about the path
  std::vector<Value> values;
};

std::uint64_t fnv1a(std::uint64_t hash, const std::string& text) {
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return (hash ^ 0xff) * 1099511628211ull;  // a separator, so that ("ab","c") and ("a","bc") differ
}

std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

// Values of a sweep: a list of scalars, or a range {from, to, step} of numbers.
std::vector<Value> sweep_values(const YamlReader& r, const YAML::Node& node, const std::string& field) {
  std::vector<Value> values;
  if (node.IsSequence()) {
    if (node.size() == 0) r.fail(node, field, "needs at least one value");
    for (std::size_t i = 0; i < node.size(); ++i) values.push_back({r.text(node[i], field + "[" + std::to_string(i) + "]"), node[i]});
    return values;
  }
  if (!node.IsMap()) r.fail(node, field, "must be a list of values or a range {from, to, step} (got " + YamlReader::show(node) + ")");
  r.require_keys(node, field, {"from", "to", "step"}, {"from", "to", "step"});
  const double from = r.number(node["from"], field + ".from"), to = r.number(node["to"], field + ".to");
  const double step = r.positive(node["step"], field + ".step");
  if (to < from) r.fail(node["to"], field + ".to", "must be at least from (got " + YamlReader::show(node["to"]) + ")");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > kMaxInstances) r.fail(node["step"], field + ".step", "gives more than " + std::to_string(kMaxInstances) + " values");
  for (int i = 0; i < static_cast<int>(count); ++i) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", from + i * step);  // 0.1 + 2 * 0.1 reads 0.3, not 0.30000000000000004
    values.push_back({text, node});
  }
  return values;
}

// The scalar of `scenario` at `path` ("control.kappa", "regions[1].center[2]"), or an undefined node.
YAML::Node scalar_at(YAML::Node scenario, const std::string& path) {
  YAML::Node node = scenario;
  std::size_t at = 0;
  while (at < path.size()) {
    if (path[at] == '[') {
      const std::size_t close = path.find(']', at);
      if (close == std::string::npos || !node.IsSequence()) return YAML::Node(YAML::NodeType::Undefined);
      const std::string digits = path.substr(at + 1, close - at - 1);
      if (digits.empty() || digits.size() > 4 || digits.find_first_not_of("0123456789") != std::string::npos) return YAML::Node(YAML::NodeType::Undefined);
      const std::size_t index = std::stoul(digits);
      if (index >= node.size()) return YAML::Node(YAML::NodeType::Undefined);
      node.reset(node[index]);
      at = close + 1;
    } else {
      if (path[at] == '.') ++at;
      const std::size_t end = path.find_first_of(".[", at);
      const std::string key = path.substr(at, end == std::string::npos ? std::string::npos : end - at);
      if (key.empty() || !node.IsMap() || !node[key]) return YAML::Node(YAML::NodeType::Undefined);
      node.reset(node[key]);
      at = end == std::string::npos ? path.size() : end;
    }
  }
  return node.IsScalar() ? node : YAML::Node(YAML::NodeType::Undefined);
}

// Model paths of a base scenario made absolute, so that an instance file runs from any folder.
void absolute_models(YAML::Node scenario, const fs::path& folder) {
  for (const char* list : {"agents", "objects"}) {
    if (!scenario[list] || !scenario[list].IsSequence()) continue;
    for (std::size_t i = 0; i < scenario[list].size(); ++i) {
      YAML::Node model = scenario[list][i]["model"];
      if (model && model.IsScalar() && fs::path(model.Scalar()).is_relative())
        model = (folder / model.Scalar()).lexically_normal().string();
    }
  }
}

// "FILE:L:C: field: problem" → "field: problem" (the instance's file exists only in memory here).
std::string without_location(const std::string& message, const std::string& file) {
  if (message.rfind(file, 0) != 0) return message;
  std::size_t at = file.size();
  while (at < message.size() && (message[at] == ':' || std::isdigit(static_cast<unsigned char>(message[at])))) ++at;
  return message.substr(at < message.size() && message[at] == ' ' ? at + 1 : at);
}

}  // namespace

namespace internal {
// The parsed spec: what making an instance needs besides the Spec.
struct Expansion {
  YamlReader reader;
  YAML::Node root;
  std::vector<Parameter> fixed, swept;
  YAML::Node base;  // the base scenario, model paths absolute; undefined for a generator

  std::vector<const Parameter*> generator_parameters() const {
    std::vector<const Parameter*> found;
    for (const std::vector<Parameter>* list : {&fixed, &swept})
      for (const Parameter& p : *list)
        if (p.path.rfind("generator.", 0) == 0) found.push_back(&p);
    return found;
  }
};
}  // namespace internal

namespace {

// "PATH = VALUE, " for each sweep of an instance, for its header and messages.
std::string settings_text(const Spec& spec, const Instance& instance) {
  std::string text;
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s) text += spec.sweeps[s].path + " = " + instance.values[s] + ", ";
  return text;
}

// Instance `index`: mixed radix over the sweeps (the first varies slowest) and the seeds (fastest).
// The generator fields it reads are added to `generator_fields_read`.
Instance expand(const Campaign& campaign, const internal::Expansion& e, int index, std::set<std::string>& generator_fields_read) {
  const Spec& spec = campaign.spec;
  Instance instance;
  instance.index = index;
  instance.id = campaign.instance_id(index);
  int rest = index;
  instance.seed = spec.seeds[static_cast<std::size_t>(rest % static_cast<int>(spec.seeds.size()))];
  rest /= static_cast<int>(spec.seeds.size());
  std::vector<const Value*> chosen(e.swept.size());
  for (std::size_t s = e.swept.size(); s-- > 0;) {
    const int n = static_cast<int>(e.swept[s].values.size());
    chosen[s] = &e.swept[s].values[static_cast<std::size_t>(rest % n)];
    rest /= n;
  }
  std::vector<std::pair<const Parameter*, const Value*>> settings;
  for (const Parameter& p : e.fixed) settings.push_back({&p, &p.values[0]});
  for (std::size_t s = 0; s < e.swept.size(); ++s) {
    settings.push_back({&e.swept[s], chosen[s]});
    instance.values.push_back(chosen[s]->text);
  }

  YAML::Node scenario;
  if (e.root["generator"]) {
    internal::Overrides overrides;
    for (const auto& [parameter, value] : settings)
      if (parameter->path.rfind("generator.", 0) == 0) overrides[parameter->path] = value->node.IsScalar() ? value->node : YAML::Node(value->text);
    scenario = internal::generate_scenario(e.reader, e.root["generator"], overrides, spec.source.parent_path(), instance.seed, generator_fields_read);
  } else {
    scenario = YAML::Clone(e.base);
  }
  for (const auto& [parameter, value] : settings) {
    if (parameter->path.rfind("generator.", 0) == 0) continue;
    YAML::Node target = scalar_at(scenario, parameter->path);
    if (!target.IsDefined())
      e.reader.fail(parameter->key, parameter->field,
                    "the scenario has no single value at this path (paths look like control.kappa, simulation.dt, regions[0].radius)");
    target = value->text;
  }
  scenario["name"] = spec.name + "-" + instance.id;
  instance.agents = static_cast<int>(scenario["agents"].size());
  instance.objects = scenario["objects"] ? static_cast<int>(scenario["objects"].size()) : 0;
  instance.regions = static_cast<int>(scenario["regions"].size());
  scenario["seed"] = std::to_string(instance.seed);

  YAML::Emitter out;
  out << scenario;
  instance.scenario_yaml = "# Instance " + instance.id + " of campaign " + spec.name + ": " + settings_text(spec, instance) + "seed " +
                           std::to_string(instance.seed) + ".\n# Runs alone: ferry run THIS_FILE --cycles " + std::to_string(spec.cycles) +
                           "\n" + out.c_str() + "\n";
  return instance;
}

}  // namespace

Instance Campaign::instance(int index) const {
  require_input(index >= 0 && index < instance_count, "campaign " + spec.name + ": no instance " + std::to_string(index));
  std::set<std::string> generator_fields_read;
  return expand(*this, *expansion, index, generator_fields_read);
}

std::string Campaign::instance_id(int index) const {
  const std::string digits = std::to_string(index);
  return std::string(static_cast<std::size_t>(id_width) - std::min<std::size_t>(digits.size(), id_width), '0') + digits;
}

Campaign load_campaign(const fs::path& spec_path) {
  const std::string text = read_input_file(spec_path, "campaign spec", kMaxScenarioBytes);
  const YamlReader r(spec_path.string());
  const YAML::Node root = r.load_map(text, "a campaign spec");
  r.require_keys(root, "", {"name", "description", "base", "generator", "set", "sweep", "seeds", "cycles", "keep", "figures", "limits"}, {"name"});

  Campaign campaign;
  Spec& spec = campaign.spec;
  spec.source = fs::absolute(spec_path).lexically_normal();
  spec.text = text;
  spec.name = r.name(root["name"], "name");
  if (root["description"]) r.text(root["description"], "description");
  if (root["base"] && root["generator"]) r.fail(root["generator"], "generator", "a spec has a base scenario or a generator, not both");
  if (!root["base"] && !root["generator"]) r.fail(root, "base", "missing: a spec needs a base scenario or a generator");
  if (root["cycles"]) spec.cycles = static_cast<int>(r.integer(root["cycles"], "cycles", 1, 1000));
  if (root["keep"]) {
    const std::string keep = r.choice(root["keep"], "keep", {"everything", "failures", "summaries"});
    spec.keep = keep == "everything" ? Keep::kEverything : keep == "failures" ? Keep::kFailures : Keep::kSummaries;
  }
  if (root["figures"]) spec.figures = r.boolean(root["figures"], "figures");
  if (const YAML::Node limits = root["limits"]) {
    r.require_keys(limits, "limits", {"time", "memory"}, {});
    if (limits["time"]) {
      spec.limits.time = r.positive(limits["time"], "limits.time");
      if (spec.limits.time > 86400 * 7) r.fail(limits["time"], "limits.time", "must be at most a week, 604800 s (got " + YamlReader::show(limits["time"]) + ")");
    }
    if (limits["memory"]) spec.limits.memory = static_cast<std::uint64_t>(r.integer(limits["memory"], "limits.memory", 64, 1 << 20));
  }
  if (const YAML::Node seeds = root["seeds"]) {
    if (seeds.IsSequence()) {
      if (seeds.size() == 0) r.fail(seeds, "seeds", "needs at least one seed");
      for (std::size_t i = 0; i < seeds.size(); ++i)
        spec.seeds.push_back(static_cast<std::uint64_t>(r.integer(seeds[i], "seeds[" + std::to_string(i) + "]", 0, 999999999999999999)));
    } else {
      r.require_keys(seeds, "seeds", {"from", "to"}, {"from", "to"});
      const std::int64_t from = r.integer(seeds["from"], "seeds.from", 0, 999999999999999999);
      const std::int64_t to = r.integer(seeds["to"], "seeds.to", from, from + kMaxInstances - 1);
      for (std::int64_t s = from; s <= to; ++s) spec.seeds.push_back(static_cast<std::uint64_t>(s));
    }
  } else {
    spec.seeds = {1};
  }

  // Fixed overrides (`set`) and swept parameters, each a scenario path or a generator path.
  std::vector<Parameter> fixed, swept;
  auto read_parameters = [&](const YAML::Node& map, const std::string& field, bool sweep) {
    if (!map.IsMap()) r.fail(map, field, "must be a map of parameter paths (got " + YamlReader::show(map) + ")");
    std::set<std::string> seen;
    for (const auto& entry : map) {
      const std::string path = r.text(entry.first, field);
      if (!seen.insert(path).second) r.fail(entry.first, field + "." + path, "key given twice");
      if (path == "name" || path == "seed") r.fail(entry.first, field + "." + path, "is set per instance by the campaign (its id and the seeds)");
      if (path.rfind("generator.", 0) == 0 && !root["generator"]) r.fail(entry.first, field + "." + path, "names a generator field, but this spec has a base scenario");
      Parameter p{path, field + "." + path, entry.first, {}};
      if (sweep) p.values = sweep_values(r, entry.second, field + "." + path);
      else p.values = {{r.text(entry.second, field + "." + path), entry.second}};
      (sweep ? swept : fixed).push_back(p);
    }
    if (sweep && swept.empty()) r.fail(map, field, "needs at least one parameter");
  };
  if (root["set"]) read_parameters(root["set"], "set", false);
  if (root["sweep"]) read_parameters(root["sweep"], "sweep", true);
  for (const Parameter& p : swept) spec.sweeps.push_back({p.path, [&] {
                                                            std::vector<std::string> texts;
                                                            for (const Value& v : p.values) texts.push_back(v.text);
                                                            return texts;
                                                          }()});

  double total = static_cast<double>(spec.seeds.size());
  for (const Parameter& p : swept) total *= static_cast<double>(p.values.size());
  if (total > kMaxInstances)
    r.fail(root["sweep"] ? root["sweep"] : root["seeds"], root["sweep"] ? "sweep" : "seeds",
           "expands to " + std::to_string(static_cast<long long>(total)) + " instances, more than " + std::to_string(kMaxInstances));

  YAML::Node base;
  fs::path base_path;
  if (root["base"]) {
    const fs::path given = r.text(root["base"], "base");
    base_path = (given.is_absolute() ? given : spec.source.parent_path() / given).lexically_normal();
    scenario::load_scenario(base_path);  // validates the base on its own (errors name its file)
    base = YAML::Load(read_input_file(base_path, "base scenario", kMaxScenarioBytes));
    absolute_models(base, base_path.parent_path());
  }

  campaign.instance_count = static_cast<int>(total);
  campaign.id_width = std::max<int>(4, static_cast<int>(std::to_string(campaign.instance_count - 1).size()));
  auto expansion = std::make_shared<internal::Expansion>(internal::Expansion{r, root, fixed, swept, base});
  campaign.expansion = expansion;

  // Every instance made once: validated, hashed into the fingerprint, dropped.
  std::uint64_t hash = 14695981039346656037ull;
  hash = fnv1a(hash, std::to_string(spec.cycles) + "|" + (spec.figures ? "figures" : "") + "|" + full_precision(spec.limits.time) + "|" +
                         std::to_string(spec.limits.memory));
  std::set<std::string> generator_fields_read;
  for (int index = 0; index < campaign.instance_count; ++index) {
    const Instance instance = expand(campaign, *expansion, index, generator_fields_read);
    for (const Parameter* p : expansion->generator_parameters())
      if (!generator_fields_read.count(p->path)) r.fail(p->key, p->field, "the generator has no such field (docs/campaigns.md lists them)");
    const fs::path as_path = spec.source.parent_path() / (spec.name + "-" + instance.id + ".yaml");
    try {
      scenario::load_scenario_text(instance.scenario_yaml, as_path);
    } catch (const InputError& error) {
      const YAML::Node blame = root["sweep"] ? root["sweep"] : root["set"] ? root["set"] : root["generator"] ? root["generator"] : root["base"];
      r.fail(blame, "instances", "instance " + instance.id + " (" + settings_text(spec, instance) + "seed " + std::to_string(instance.seed) +
                                     ") is not a valid scenario: " + without_location(error.what(), as_path.string()));
    }
    hash = fnv1a(hash, instance.id + "\n" + instance.scenario_yaml);
    if (index % 100 == 99) malloc_trim(0);  // see below
  }
  campaign.fingerprint = hex(hash);
  // Validating each instance's scenario (URDFs, meshes) leaves freed memory that glibc's allocator
  // keeps resident (about 8 KB per instance); giving it back keeps the campaign's resident memory
  // that of the parsed spec (docs/campaigns.md, "Costs").
  malloc_trim(0);
  return campaign;
}

}  // namespace ferry::campaign
