#include "verify/internal/checks.h"

#include <algorithm>
#include <cmath>

#include "geometry/region_queries.h"

namespace ferry::verify::internal {

using geometry::Ellipsoid;
using scenario::ActionType;

// A non-spherical pair whose FCL gap (tolerance 1e-9) is within this of its threshold is measured again
// at 1e-12 (m): 1e-5 covers the coarse overestimate measured up to axis ratio 100 (2.6e-8 m) and the
// ~2e-6 m of a needle against a disc (docs/dependencies.md).
constexpr double kFclRefineBand = 1e-5;

ItemEvaluator::ItemEvaluator(const scenario::Scenario& scenario, const BodyModel& model)
    : scenario_(scenario), model_(model), shapes_(model.reference_ellipsoids()) {}

const geometry::Ball& ItemEvaluator::ball(const Item& item) const {
  return item.region >= 0 ? scenario_.regions[item.region].ball : scenario_.workspace;
}

double ItemEvaluator::value(const Item& item, const std::vector<PosedEllipsoid>& P) const {
  const PosedEllipsoid& A = P[item.a];
  if (item.kind == ItemKind::kContact) {
    const PosedEllipsoid& B = P[item.b];
    // FCL's coarse gap is refined wherever its overestimate could lift it over the threshold.
    return shapes_.signed_distance(item.a, A.center, A.rotation, item.b, B.center, B.rotation,
                                   item.threshold + kFclRefineBand);
  }
  // A sphere's farthest and closest distances from the ball centre are d ± radius: the bounding-sphere
  // bound is the exact value.
  if (model_.elements()[item.a].sphere) return lower_bound(item, P);
  const Ellipsoid E = model_.ellipsoid(item.a, A);
  if (item.kind == ItemKind::kBoundary) return geometry::sphere_clearance(E, ball(item));
  return geometry::containment_margin(E, ball(item));
}

double ItemEvaluator::lower_bound(const Item& item, const std::vector<PosedEllipsoid>& P) const {
  const std::vector<Element>& elements = model_.elements();
  const double R_a = elements[item.a].bound_radius;
  if (item.kind == ItemKind::kContact)
    return (P[item.a].center - P[item.b].center).norm() - R_a - elements[item.b].bound_radius;
  const geometry::Ball& B = ball(item);
  const double d = (P[item.a].center - B.center).norm();
  // The ellipsoid lies in B(c, R_a): farthest ≤ d + R_a and closest ≥ d − R_a from the ball centre.
  if (item.kind == ItemKind::kBoundary) return std::max(B.radius - d - R_a, d - R_a - B.radius);
  return B.radius - d - R_a;
}

void add_containment_items(std::vector<Item>& items, int first, int last, int region, double epsilon,
                           double tolerance, const std::string& clause) {
  for (int e = first; e < last; ++e) {
    Item item;
    item.kind = ItemKind::kContainment;
    item.a = e;
    item.region = region;
    item.threshold = epsilon - tolerance;
    item.reference = epsilon;
    item.clause = clause;
    item.clearance_class = kRegionContainment;
    items.push_back(item);
  }
}

namespace {

bool is_motion(ActionType type) { return type == ActionType::kGoto || type == ActionType::kTransport; }
bool is_grasp_or_release(ActionType type) { return type == ActionType::kGrasp || type == ActionType::kRelease; }

// The clause an element's contacts violate, given what its agent (or carrier) does; "" if none.
std::string contact_role(const Element& element, const RoundRules& rules, const std::vector<int>& owner) {
  if (element.agent >= 0) {
    switch (rules.actions[element.agent].type) {
      case ActionType::kGoto: return "Def3";
      case ActionType::kTransport: return "Def5(ii)";
      case ActionType::kGrasp:
      case ActionType::kRelease: return "Def4(i)";
      case ActionType::kIdle: return "";
    }
  }
  const int carrier = owner[element.object];
  if (carrier >= 0 && rules.actions[carrier].type == ActionType::kTransport) return "Def5(iii)";
  for (const scenario::Action& action : rules.actions)
    if (is_grasp_or_release(action.type) && action.object == element.object) return "Def4(ii)";
  if (carrier >= 0 && rules.actions[carrier].type == ActionType::kGoto) return "Def3";
  return "";
}

}  // namespace

std::vector<Item> round_items(const scenario::Scenario& scenario, const BodyModel& model, const RoundRules& rules,
                              const std::vector<std::vector<int>>& holders, double epsilon, const ItemTolerances& tolerances) {
  const std::vector<Element>& elements = model.elements();
  const int num_agents = static_cast<int>(scenario.agents.size());
  std::vector<int> owner(scenario.objects.size(), -1);
  for (std::size_t j = 0; j < holders.size(); ++j)
    if (!holders[j].empty()) owner[j] = holders[j].front();
  std::vector<Item> items;

  // Contacts. A body's group is its agent, or for a free object the object itself; a held object
  // joins its carrier's group (the holder–held pair is exempt).
  auto group = [&](const Element& e) { return e.agent >= 0 ? e.agent : (owner[e.object] >= 0 ? owner[e.object] : num_agents + e.object); };
  // A cooperative group (beyond the paper): the object is rigid with every holder's end-effector, so
  // each holder, not only its carrier, meets it under the self-contact rule.
  auto cooperative_holder = [&](const Element& x, const Element& y) {
    if (x.agent < 0 || y.object < 0 || scenario.objects[y.object].carriers < 2) return false;
    const std::vector<int>& h = holders[y.object];
    return std::find(h.begin(), h.end(), x.agent) != h.end();
  };
  auto grasp_exempt = [&](const Element& x, const Element& y) {
    if (x.agent < 0 || y.object < 0) return false;
    const scenario::Action& action = rules.actions[x.agent];
    return is_grasp_or_release(action.type) && action.object == y.object;
  };
  for (int a = 0; a < model.num_elements(); ++a) {
    for (int b = a + 1; b < model.num_elements(); ++b) {
      const Element &A = elements[a], &B = elements[b];
      Item item;
      item.kind = ItemKind::kContact;
      item.a = a;
      item.b = b;
      item.threshold = tolerances.clearance_slack;
      if (group(A) == group(B) || cooperative_holder(A, B)) {
        // One owner: an agent's own links, or an agent and the object it carries (agents come first).
        const bool checked = B.agent >= 0 ? model.self_pair_checked(a, b) : A.agent >= 0 && model.carried_pair_checked(a);
        if (!checked) continue;
        item.clause = "self-contact";
        item.clearance_class = kSelfContact;
        items.push_back(item);
        continue;
      }
      if (grasp_exempt(A, B) || grasp_exempt(B, A)) continue;
      std::string clause = contact_role(A, rules, owner);
      if (clause.empty()) clause = contact_role(B, rules, owner);
      item.clause = clause.empty() ? "contact" : clause;
      const int objects = (A.object >= 0) + (B.object >= 0);
      item.clearance_class = objects == 0 ? kAgentAgent : objects == 1 ? kAgentObject : kObjectObject;
      items.push_back(item);
    }
  }

  // Regions, per agent action.
  std::vector<bool> object_covered(scenario.objects.size(), false);
  for (int i = 0; i < num_agents; ++i) {
    const scenario::Action& action = rules.actions[i];
    std::vector<std::pair<int, int>> ranges = {{model.agent_first(i), model.agent_last(i)}};
    int object = action.object;
    if (action.type == ActionType::kIdle || action.type == ActionType::kGoto) object = rules.before.grasp[i];
    // A cooperative object's items come with its first holder only (the others act alike, check_round).
    if (object >= 0 && !(object_covered[object] && scenario.objects[object].carriers >= 2)) {
      ranges.push_back({model.object_first(object), model.object_last(object)});
      object_covered[object] = true;
    }
    if (is_motion(action.type)) {
      // Def. 3 / Def. 5 (i): no body of the mover meets ∂π_m for m ∉ {start, goal}.
      const std::string clause = action.type == ActionType::kGoto ? "Def3" : "Def5(i)";
      for (int m = 0; m < static_cast<int>(scenario.regions.size()); ++m) {
        if (m == action.from || m == action.to) continue;
        for (const auto& [first, last] : ranges) {
          for (int e = first; e < last; ++e) {
            Item item;
            item.kind = ItemKind::kBoundary;
            item.a = e;
            item.region = m;
            item.threshold = tolerances.clearance_slack;
            item.clause = clause;
            item.clearance_class = kRegionBoundary;
            items.push_back(item);
          }
        }
      }
    } else {
      // Def. 4 (grasp, release: A_i, O_j ∈ π_k throughout); idle agents keep their region (frame axiom).
      const std::string clause = is_grasp_or_release(action.type) ? "Def4" : "idle";
      const int region = is_grasp_or_release(action.type) ? action.from : rules.before.agent_region[i];
      for (const auto& [first, last] : ranges)
        add_containment_items(items, first, last, region, epsilon, tolerances.containment_tolerance, clause);
    }
  }
  // Objects nobody acts on stay in their region (frame axiom of Def. 7).
  for (std::size_t j = 0; j < scenario.objects.size(); ++j)
    if (!object_covered[j])
      add_containment_items(items, model.object_first(static_cast<int>(j)), model.object_last(static_cast<int>(j)),
                            rules.before.object_region[j], epsilon, tolerances.containment_tolerance, "idle");

  // The workspace boundary is never crossed: every ellipsoid inside B(p_0, r_0).
  for (int e = 0; e < model.num_elements(); ++e) {
    Item item;
    item.kind = ItemKind::kWorkspace;
    item.a = e;
    item.threshold = tolerances.clearance_slack;
    item.clause = "workspace";
    item.clearance_class = kWorkspace;
    items.push_back(item);
  }
  return items;
}

}  // namespace ferry::verify::internal
