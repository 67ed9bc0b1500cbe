#pragma once
// The geometric checks of one round as a list of "items": each item is one ellipsoid pair (contact) or
// one ellipsoid against a ball (region boundary, region containment, workspace), with the clause it
// enforces and the threshold its value must reach. Items have an exact value (FCL distance or the exact
// region queries of geometry/) and a cheap lower bound from bounding spheres, which is exact for
// spheres and lets most items be skipped (docs/verification.md §4).
#include <string>
#include <vector>

#include "geometry/ellipsoid.h"
#include "scenario/scenario.h"
#include "verify/internal/body_model.h"
#include "verify/internal/fcl_distance.h"

namespace ferry::verify::internal {

enum class ItemKind { kContact, kBoundary, kContainment, kWorkspace };

/// The pair classes reported as min_clearance.
enum ClearanceClass : int {
  kAgentAgent,
  kAgentObject,
  kObjectObject,
  kRegionBoundary,
  kRegionContainment,
  kWorkspace,
  kSelfContact,
  kNumClearanceClasses
};

struct Item {
  ItemKind kind = ItemKind::kContact;
  int a = -1, b = -1;   ///< elements (b only for contacts)
  int region = -1;      ///< region index; -1 for the workspace
  double threshold = 0;  ///< the value must be ≥ threshold (m)
  double reference = 0;  ///< min_clearance records value − reference (ε for containment, else 0)
  std::string clause;
  int clearance_class = kAgentAgent;
};

/// What each agent does in a round and what the discrete state was when it began.
struct RoundRules {
  scenario::Round actions;                ///< one action per agent
  scenario::DiscreteState before, after;  ///< Def. 7 states at the round's start and end
};

class ItemEvaluator {
 public:
  ItemEvaluator(const scenario::Scenario& scenario, const BodyModel& model);
  /// Exact value (in m): signed distance (FCL), clearance to ∂π, or containment margin (the closed
  /// form for spheres, geometry/region_queries.h for other ellipsoids).
  double value(const Item& item, const std::vector<PosedEllipsoid>& P) const;
  /// A lower bound of value() from the bounding spheres (in m); equal to it for spheres.
  double lower_bound(const Item& item, const std::vector<PosedEllipsoid>& P) const;
  const geometry::Ball& ball(const Item& item) const;

 private:
  const scenario::Scenario& scenario_;
  const BodyModel& model_;
  FclElementShapes shapes_;
};

struct ItemTolerances {
  double clearance_slack = 1e-8;
  double containment_tolerance = 1e-9;
};

/// The items checked at every instant of a round: contacts between bodies of different owners (a held
/// object belongs to its carrier; the grasper–target pair of a grasp or release is exempt), self-contact
/// within an agent and between a carried object and its carrier (BodyModel's rules), region
/// boundaries for moving bodies (Def. 3, Def. 5 (i)), containment for grasping, releasing and idle
/// bodies (Def. 4, frame axioms), and the workspace for everything. `holders[j]` are the agents holding
/// object j per the recorded grasp columns, in agent order (empty: free); the first is its carrier.
/// Every holder of a cooperative object (carriers ≥ 2) is exempt against it only at its grasp: the
/// object meets each holder's links other than the end-effector's body under the self-contact rule.
std::vector<Item> round_items(const scenario::Scenario& scenario, const BodyModel& model, const RoundRules& rules,
                              const std::vector<std::vector<int>>& holders, double epsilon, const ItemTolerances& tolerances);

/// Containment items of `first..last` elements in `region` (Defs. 1–2 with margin ε).
void add_containment_items(std::vector<Item>& items, int first, int last, int region, double epsilon,
                           double tolerance, const std::string& clause);

}  // namespace ferry::verify::internal
