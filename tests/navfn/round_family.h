#pragma once
// A generated family of one-round scenarios that exercise the round executor off the paper's two
// experiments (docs/control.md, "The generated round family"): N bundled agents on a ring or a grid of
// regions, each moving to another region in one synchronized round, some transporting an object, others
// passing free objects. The symmetric worst cases of a navigation function are in it on purpose: two
// agents head-on on one line, and 4 or 6 agents on a ring all crossing its centre at once.
//
// Every case is a pure function of its fields (the seed included): the same case gives the same YAML.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ferry::navfn::family {

enum class Layout { kRing, kGrid };
enum class Pattern {
  kRandom,    ///< random start regions and random goals (each agent moves; swaps and cycles allowed)
  kHeadOn,    ///< 2 agents, 2 regions: they swap along the line between them
  kRotation,  ///< N agents on a ring of N regions, each going to the opposite one: all through the centre
};

struct Case {
  Layout layout = Layout::kRing;
  Pattern pattern = Pattern::kRandom;
  int agents = 2;
  int regions = 2;
  int objects = 0;     ///< transported ones included
  int transports = 0;  ///< agents that start holding an object and carry it to their goal
  std::uint64_t seed = 1;

  /// e.g. "ring-random-n4-k8-o2-t1-s7": unique within the standard family, usable as a scenario name.
  std::string name() const;
};

/// The family the table is measured on: 204 cases (head-on pairs, 4- and 6-agent rotations,
/// random rounds on rings and grids with N = 2…8 agents and 0–3 objects).
std::vector<Case> standard_family();

/// The scenario of one case as YAML text, with one explicit round. Models are referenced by absolute
/// path under `assets_dir` (the bundled paper agent and cube), so the text can be written anywhere.
/// The case's objects are reduced if the layout has no room for them (one object per region).
std::string scenario_yaml(const Case& c, const std::filesystem::path& assets_dir);

}  // namespace ferry::navfn::family
