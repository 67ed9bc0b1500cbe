#pragma once
// Lower bounds for the lasso search (planner.cc) from a relaxation of Def. 7 in region space.
//
// Most acceptance marks of the tasks' automata are collected exactly when one entity (an agent or
// an object) stands in one region ("a1 at r2", "o1 at r5"). For such a mark some agent must walk to
// that region: the agent itself, or the carrier that brings the object in. Dropping everything else
// of Def. 7 (one agent and one object per region, that a carrier must first reach and grasp the
// object, synchrony) leaves a problem that is cheap to solve exactly: each agent walks the region
// graph from where it is through the regions it must visit, the regions that objects need are
// shared out among the agents so that the sum of the walks is least, and every grasp or release
// that cannot be avoided is added. Its optimum never exceeds the cost of a real TS run that does the
// same, so it is an admissible and consistent A* estimate (docs/planning.md, "Lower bounds").
//
// A cooperative object with n carriers (docs/planning.md, "Cooperative objects") is brought into a
// region, or grasped where it lies, by n agents at once: each of its visits must lie on the walks of
// n different agents, each of whom grasps and releases it, and every one of its holders at y or x
// counts as holding it.
#include <array>
#include <cstdint>
#include <vector>

#include "ltl/planning/internal/pair_key_table.h"
#include "ltl/planning/transition_system.h"

namespace ferry::ltl {

class RegionRelaxation {
 public:
  /// Above this many regions the walk tables (K² · 2^K entries) are not built and every mark
  /// counts as unclassified.
  static constexpr int kMaxRegions = 12;
  /// At most this many object visits are shared out per estimate (3^n work); the rest are left
  /// out, which only weakens the bound.
  static constexpr int kMaxVisits = 6;
  /// At most this many cover states (the product over visits of carriers + 1) per estimate: the
  /// first visits keep their carrier counts while the product stays within it, later ones count as
  /// needing one agent, which only weakens the bound (the work is ~5^n for n two-carrier visits).
  static constexpr int kMaxCoverStates = 1024;

  /// `collecting[k]`: the TS states whose label lets the automaton collect mark k. The TS must be
  /// fully explored.
  RegionRelaxation(const TransitionSystem& ts, const std::vector<std::vector<int>>& collecting);

  /// Marks that are not "one entity in one region" (nor collected everywhere): this bound says
  /// nothing about them, the caller must bound them another way.
  std::uint32_t unclassified_marks() const { return unclassified_; }

  /// Least relaxed cost of a TS walk from state y back to state x that collects every mark of
  /// `unseen` on the way (each one's region entered, or already occupied at y).
  double cycle_cost(int x, int y, std::uint32_t unseen);

  /// Least relaxed cost of any TS run from state s that later collects every mark.
  double future_cost(int s);

 private:
  struct Requirement {
    int entity = -1;  ///< agent index, or num_agents + object index; −1 = no requirement
    int region = -1;
  };
  // What a walk from y (back to x when x ≥ 0) still needs. Agents visit their own regions
  // themselves. An object visit (object j, region r) is made by the agent that brings j into r, or
  // that grasps j where it lies; whoever makes visits of j holds j at some time, as do j's holders
  // at y and x. Every holder of j grasps it unless it held j at y and releases it unless it holds j
  // at x (x ≥ 0), which gives the grasps and releases that cannot be avoided.
  struct Needs {
    std::array<std::uint32_t, 64> own{};   // per agent: region bit mask
    std::array<std::uint64_t, 64> held{};  // per agent: objects it holds at y or x (bit mask)
    int visits = 0;
    std::array<int, kMaxVisits> visit_object{}, visit_region{};
    int credit = 0;  // holdings that need no grasp or no release
  };
  Needs needs(int x, int y, std::uint32_t needed) const;
  // One agent as share_out() sees it: where its walk starts (y) and ends (x; 0 for an open end),
  // the regions it must visit itself and the objects it holds at y or x.
  struct Walker {
    int from, to;
    std::uint32_t own;
    std::uint64_t held;
    bool operator<(const Walker& o) const {
      if (from != o.from) return from < o.from;
      if (to != o.to) return to < o.to;
      if (own != o.own) return own < o.own;
      return held < o.held;
    }
  };
  // Least sum over the agents of walk + manipulations that makes every visit (DP over agents and
  // subsets of visits), for walks from y's regions, back to x's when x ≥ 0.
  double share_out(int x, int y, const Needs& needs);
  double walk(int from, int to, std::uint32_t visit) const;  // to < 0: any end

  const TransitionSystem& ts_;
  int num_regions_, num_agents_, num_objects_;
  bool enabled_ = false;
  std::vector<Requirement> requirement_;  // by mark
  std::uint32_t unclassified_ = 0, required_marks_ = 0;
  // closed_[(a·K + b)·2^K + S]: the cheapest walk a → b through every region of S (shortest paths
  // between regions, so visiting more never costs less); open_[a·2^K + S]: the same, any end.
  std::vector<double> closed_, open_;
  int region_bits_ = 0, object_bits_ = 0;
  internal::PairKeyTable<double> memo_;  // share_out() by its inputs, when they fit in 128 bits
  std::vector<double> cover_, next_cover_;  // share_out()'s tables, kept to spare allocations
};

}  // namespace ferry::ltl
