// Optimality of the lasso search against brute force: every TS lasso up to a length bound is
// enumerated, its word checked with an LTL evaluator that knows nothing about automata
// (lasso_ltl_checker.h), and no satisfying lasso may be cheaper than the planner's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lasso_ltl_checker.h"
#include "ltl/automata/formula.h"
#include "ltl/planning/planner.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

// Costs are sums of a few costs of order 1; 1e-9 absorbs their rounding (about 1e-15 each).
constexpr double kCostTolerance = 1e-9;

struct BruteForce {
  double best = std::numeric_limits<double>::infinity();
  int max_states = 0;
  TransitionSystem* ts = nullptr;
  const FormulaPtr* phi = nullptr;
  double beta = 0;
  std::vector<int> path;
  std::uint64_t lassos_checked = 0;

  double cost_of(int from, int to) const { return ts->cost(from, to); }

  // Every lasso path[0..n−1] with a back edge to path[j]; prunes partial paths already more
  // expensive than `best` (every edge costs at least its TS cost, since β ≥ 1 in these tests).
  void extend(double path_cost) {
    const int n = static_cast<int>(path.size());
    const int last = path.back();
    for (std::uint32_t t : ts->successors(last)) {
      for (int j = 0; j < n; ++j) {
        if (path[j] != static_cast<int>(t)) continue;
        double prefix = 0, cycle = cost_of(last, t);
        for (int i = 0; i + 1 < n; ++i) (i < j ? prefix : cycle) += cost_of(path[i], path[i + 1]);
        const double total = prefix + beta * cycle;
        if (total >= best + kCostTolerance) continue;
        std::vector<PropSet> labels;
        for (int s : path) labels.push_back(ts->label(s));
        ++lassos_checked;
        if (testing::holds_on_lasso(*phi, labels, j, ts->propositions())) best = total;
      }
    }
    if (n == max_states) return;
    for (std::uint32_t t : ts->successors(last)) {
      const double next_cost = path_cost + cost_of(last, t);
      if (next_cost >= best + kCostTolerance) continue;
      path.push_back(static_cast<int>(t));
      extend(next_cost);
      path.pop_back();
    }
  }
};

FormulaPtr conjunction_of_tasks(const PlanningProblem& problem) {
  std::vector<FormulaPtr> parts;
  for (const auto& a : problem.agents)
    if (!a.task.empty()) parts.push_back(*parse_formula(a.task).formula);
  for (const auto& o : problem.objects)
    if (!o.task.empty()) parts.push_back(*parse_formula(o.task).formula);
  return make_and(parts);
}

// Plans, checks the plan's word with the evaluator, and looks for a cheaper satisfying lasso of at
// most `max_states` states. Returns the planner's cost (inf when unsatisfiable).
double check_against_brute_force(const PlanningProblem& problem, int max_states) {
  const Plan result = plan(problem);
  const FormulaPtr phi = conjunction_of_tasks(problem);
  TransitionSystem ts = transition_system_for(problem);
  ts.explore_all();
  BruteForce brute;
  brute.ts = &ts;
  brute.phi = &phi;
  brute.beta = problem.beta;
  brute.max_states = max_states;
  if (result.status == PlanStatus::kSatisfied) {
    std::vector<PropSet> labels;
    std::vector<int> ids;
    for (const DiscreteState& s : result.prefix) ids.push_back(*ts.find(s));
    for (const DiscreteState& s : result.suffix) ids.push_back(*ts.find(s));
    for (int id : ids) labels.push_back(ts.label(id));
    EXPECT_TRUE(testing::holds_on_lasso(phi, labels, static_cast<int>(result.prefix.size()), ts.propositions()))
        << "the plan's word does not satisfy " << phi->to_string();
    EXPECT_EQ(ids.front(), ts.initial_state());
    for (size_t i = 0; i + 1 < ids.size(); ++i) {  // consecutive states are TS transitions
      const auto next = ts.successors(ids[i]);
      EXPECT_NE(std::find(next.begin(), next.end(), static_cast<std::uint32_t>(ids[i + 1])), next.end());
    }
    brute.best = result.total_cost;
  }
  brute.path = {ts.initial_state()};
  brute.extend(0);
  if (result.status == PlanStatus::kSatisfied) {
    EXPECT_NEAR(brute.best, result.total_cost, kCostTolerance)
        << "a cheaper lasso exists for " << phi->to_string();
  } else {
    EXPECT_TRUE(std::isinf(brute.best)) << "planner says unsatisfiable, brute force found a lasso for "
                                        << phi->to_string() << " costing " << brute.best;
  }
  return result.status == PlanStatus::kSatisfied ? result.total_cost : std::numeric_limits<double>::infinity();
}

TEST(PlannerOptimality, Figure3OptimumIsTheShuttleNotThePapersPlan) {
  const PlanningProblem problem = testing::fig3_problem();
  const Plan result = plan(problem);
  ASSERT_EQ(result.status, PlanStatus::kSatisfied) << result.message;
  // docs/math.md §6.2: a1 grasps o1, then the cycle shuttles it between π1 and π2 while a2 swaps.
  // Prefix: grasp (1); cycle: two rounds of transport + goto (2 each): 1 + 10 · 4 = 41.
  EXPECT_DOUBLE_EQ(result.total_cost, 41.0);
  EXPECT_EQ(result.suffix.size(), 2u);
  // The paper's 8-state cycle 7 8 4 3 6 5 1 2 costs at least 8 rounds: it is valid, not cheapest.
  check_against_brute_force(problem, 7);
}

TEST(PlannerOptimality, Figure3WithRegionDistances) {
  PlanningProblem problem = testing::fig3_problem();
  problem.cost.motion = MotionCost::kRegionDistance;
  const double d = std::sqrt(4.0 * 4.0 + 6.0 * 6.0);  // |p_π1 − p_π2| of Sec. 5 (m)
  problem.region_distance = {{0, d}, {d, 0}};
  problem.cost.manipulation = 0.5;
  check_against_brute_force(problem, 7);
}

TEST(PlannerOptimality, TemporalOperatorsBeyondRecurrence) {
  // Next, until, release, persistence and safety on the Fig. 3 system, each against brute force.
  const std::vector<std::string> tasks = {
      "F G yellow",          "X X blue",           "red U (blue & goal2)", "G (red -> X !red)",
      "(blue R red) | F goal2", "F (goal1 & X goal2)", "G !goal2 & G F blue",  "G F blue & F G goal1",
      "!red W green",        "X (red M green)"};
  for (const std::string& task : tasks) {
    SCOPED_TRACE(task);
    PlanningProblem problem = testing::fig3_problem();
    problem.agents[1].task = "";
    problem.objects[0].task = "";
    problem.agents[0].task = task;
    check_against_brute_force(problem, 7);
  }
}

TEST(PlannerOptimality, RandomSmallProblemsAgreeWithBruteForce) {
  std::mt19937_64 rng(20170707);  // fixed seed: the cases are reproducible
  const std::vector<std::string> templates = {
      "G F x",          "F G x",        "G F (x & F y)",    "x U y",        "F (x & X y)",
      "G (x -> X !x)",  "G !x & G F y", "G (x -> F y)",     "x R y",        "G F x & G F y",
      "F x & G !y",     "X (x | y)",    "(G F x) -> (G F y)", "F G (x | y)", "G (x -> X y) & G F x"};
  int satisfied = 0, unsatisfiable = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int K = 3, N = 1 + static_cast<int>(rng() % 2), M = 1;
    PlanningProblem problem = testing::bare_problem(K, N, M);
    std::vector<std::string> alphabet;
    auto fill = [&](std::vector<std::vector<std::string>>& services, const std::string& name) {
      for (int k = 0; k < K; ++k)
        for (const char* letter : {"p", "q"})
          if (rng() % 3 == 0) services[k].push_back(name + letter);
      alphabet.push_back(name + "p");
      alphabet.push_back(name + "q");
    };
    for (auto& a : problem.agents) fill(a.services, a.name);
    for (auto& o : problem.objects) fill(o.services, o.name);
    // Only propositions that some region provides (unknown ones are a different status).
    std::vector<std::string> provided;
    for (const std::string& p : alphabet) {
      bool found = false;
      for (const auto& a : problem.agents)
        for (const auto& s : a.services) found = found || std::count(s.begin(), s.end(), p);
      for (const auto& o : problem.objects)
        for (const auto& s : o.services) found = found || std::count(s.begin(), s.end(), p);
      if (found) provided.push_back(p);
    }
    if (provided.size() < 2) continue;
    auto pick = [&] { return provided[rng() % provided.size()]; };
    auto instantiate = [&](std::string text) {
      const std::string x = pick(), y = pick();
      std::string out;
      for (char c : text) out += c == 'x' ? x : c == 'y' ? y : std::string(1, c);
      return out;
    };
    problem.agents[0].task = instantiate(templates[rng() % templates.size()]);
    problem.objects[0].task = instantiate(templates[rng() % templates.size()]);
    problem.beta = 1 + static_cast<double>(rng() % 10);
    if (trial % 2 == 1) {  // region distances and uneven costs exercise the per-agent lower bounds
      problem.cost.motion = MotionCost::kRegionDistance;
      problem.cost.manipulation = 0.3;
      problem.cost.idle_round = 0.7;
      problem.region_distance.assign(K, std::vector<double>(K, 0.0));
      for (int a = 0; a < K; ++a)
        for (int b = a + 1; b < K; ++b)
          problem.region_distance[a][b] = problem.region_distance[b][a] = 0.5 + static_cast<double>(rng() % 25) / 10;
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + problem.agents[0].task + " ∧ " + problem.objects[0].task);
    const double cost = check_against_brute_force(problem, 6);
    (std::isinf(cost) ? unsatisfiable : satisfied) += 1;
  }
  EXPECT_GE(satisfied, 12);  // the sample must exercise the search, not only unsatisfiable cases
}

// The service "e_at_rk" of entity e in region k, the only service there, as in the scaling family.
std::string at_region(const std::string& entity, int k) { return entity + "_at_r" + std::to_string(k); }

void give_region_services(PlanningProblem& problem) {
  const int K = static_cast<int>(problem.regions.size());
  for (auto& a : problem.agents)
    for (int k = 0; k < K; ++k) a.services[k] = {at_region(a.name, k)};
  for (auto& o : problem.objects)
    for (int k = 0; k < K; ++k) o.services[k] = {at_region(o.name, k)};
}

// A random template of `templates` with x and y replaced by random regions of `entity`.
std::string region_task(const std::vector<std::string>& templates, const std::string& entity, int K, std::mt19937_64& rng) {
  const std::string text = templates[rng() % templates.size()];
  const std::string x = at_region(entity, static_cast<int>(rng() % K)), y = at_region(entity, static_cast<int>(rng() % K));
  std::string out;
  for (char c : text) out += c == 'x' ? x : c == 'y' ? y : std::string(1, c);
  return out;
}

// The region relaxation (region_relaxation.h) bounds marks of the form "entity in region": tasks on
// such propositions only, with objects to carry, grasps held at the start, uneven manipulation
// costs and distances that break the triangle inequality, each against brute force.
// Random β, manipulation cost and (when asked) centre-to-centre region distances for the
// brute-force comparisons.
void randomize_costs(PlanningProblem& problem, std::mt19937_64& rng, bool region_distances) {
  problem.beta = 1 + static_cast<double>(rng() % 10);
  problem.cost.manipulation = 0.2 + static_cast<double>(rng() % 20) / 10;
  if (!region_distances) return;
  const int K = static_cast<int>(problem.regions.size());
  problem.cost.motion = MotionCost::kRegionDistance;
  problem.region_distance.assign(K, std::vector<double>(K, 0.0));
  for (int a = 0; a < K; ++a)
    for (int b = a + 1; b < K; ++b)
      problem.region_distance[a][b] = problem.region_distance[b][a] = 0.5 + static_cast<double>(rng() % 40) / 10;
}

// The tasks of a problem on one line, for the failure message.
std::string tasks_text(const PlanningProblem& problem) {
  std::string tasks;
  for (const auto& a : problem.agents) tasks += a.task + " ; ";
  for (const auto& o : problem.objects) tasks += o.task + " ; ";
  return tasks;
}

TEST(PlannerOptimality, RegionTasksWithObjectsAgreeWithBruteForce) {
  std::mt19937_64 rng(20261213);  // fixed seed: the cases are reproducible
  const std::vector<std::string> templates = {"G F x & G F y", "G F (x & F y)", "F x & G F y", "G F x",
                                              "F (x & F y)",   "G F x & F G y", "x U y"};
  int satisfied = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int K = 3, N = 1 + static_cast<int>(rng() % 2), M = 1 + static_cast<int>(rng() % 2);
    PlanningProblem problem = testing::bare_problem(K, N, M);
    give_region_services(problem);
    auto instantiate = [&](const std::string& entity) { return region_task(templates, entity, K, rng); };
    for (auto& o : problem.objects) o.task = instantiate(o.name);
    if (rng() % 2 == 0) problem.agents[0].task = instantiate(problem.agents[0].name);
    if (rng() % 2 == 0) {  // a0 starts holding o0, which shares its start region
      problem.initial_grasp.assign(N, -1);
      problem.initial_grasp[0] = 0;
    }
    randomize_costs(problem, rng, /*region_distances=*/trial % 2 == 1);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": N = " + std::to_string(N) + ", M = " + std::to_string(M) + ": " + tasks_text(problem));
    satisfied += std::isfinite(check_against_brute_force(problem, 6));
  }
  EXPECT_GE(satisfied, 16);  // the sample must exercise the search, not only unsatisfiable cases
}

// Cooperative objects and region capacities (docs/planning.md "Cooperative objects"): region tasks
// for objects that need one or two carriers, in regions that take one to three agents, so that the
// region relaxation shares visits of a cooperative object among several agents; each against brute
// force.
TEST(PlannerOptimality, CooperativeObjectsAgreeWithBruteForce) {
  std::mt19937_64 rng(20261217);  // fixed seed: the cases are reproducible
  const std::vector<std::string> templates = {"G F x & G F y", "G F (x & F y)", "F x & G F y", "G F x", "F (x & F y)"};
  int satisfied = 0, cooperative = 0;
  for (int trial = 0; trial < 16; ++trial) {
    // Three agents make the brute force ~20 times slower: one trial in four, with shorter lassos.
    const int K = 3, N = trial % 4 == 3 ? 3 : 2, M = 1 + static_cast<int>(rng() % 2);
    PlanningProblem problem = testing::bare_problem(K, N, M);
    problem.region_capacity = {2 + static_cast<int>(rng() % 2), 1 + static_cast<int>(rng() % 2), 1 + static_cast<int>(rng() % 3)};
    // The agents fill the regions in order, up to their capacities.
    for (int i = 0, k = 0, used = 0; i < N; ++i, ++used) {
      while (used == problem.region_capacity[k]) ++k, used = 0;
      problem.agents[i].start_region = k;
    }
    problem.objects[0].carriers = 2;
    if (M == 2) problem.objects[1].carriers = 1 + static_cast<int>(rng() % 2);
    give_region_services(problem);
    auto instantiate = [&](const std::string& entity) { return region_task(templates, entity, K, rng); };
    for (auto& o : problem.objects) o.task = instantiate(o.name);
    if (rng() % 2 == 0) problem.agents[N - 1].task = instantiate(problem.agents[N - 1].name);
    if (rng() % 3 == 0) {  // a0 and a1 start holding o0 (all in region 0, which takes two)
      problem.initial_grasp.assign(N, -1);
      problem.initial_grasp[0] = problem.initial_grasp[1] = 0;
    }
    randomize_costs(problem, rng, /*region_distances=*/trial % 2 == 1);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": N = " + std::to_string(N) + ", M = " + std::to_string(M) + ": " + tasks_text(problem));
    const Plan result = plan(problem);
    bool moves_together = false;  // the optimum uses a joint action
    std::vector<DiscreteState> run = result.prefix;
    run.insert(run.end(), result.suffix.begin(), result.suffix.end());
    for (const DiscreteState& s : run) moves_together = moves_together || std::count(s.grasp.begin(), s.grasp.end(), 0) == 2;
    cooperative += moves_together;
    satisfied += std::isfinite(check_against_brute_force(problem, N == 2 ? 6 : 4));
  }
  // Some tasks are unsatisfiable: a cooperative object never enters a region that takes one agent.
  EXPECT_GE(satisfied, 8);    // the sample must exercise the search, not only unsatisfiable cases
  EXPECT_GE(cooperative, 4);  // and plans in which two agents hold one object
}

// The scaling family's optima, as the search found them with its per-agent bounds alone (before the
// region relaxation existed; docs/planning.md): a stronger bound must not change them.
TEST(PlannerOptimality, ScalingFamilyOptimaDoNotDependOnTheBounds) {
  const struct {
    int K, N, M;
    double cost;
  } cases[] = {{2, 2, 1, 41}, {5, 2, 1, 54}, {6, 2, 1, 54}, {7, 2, 1, 54},
               {4, 2, 2, 65}, {4, 3, 1, 71}, {5, 3, 1, 75}, {6, 3, 2, 96}};
  for (const auto& c : cases) {
    const Plan result = plan(scaling_family_problem(c.K, c.N, c.M));
    ASSERT_EQ(result.status, PlanStatus::kSatisfied) << result.message;
    EXPECT_NEAR(result.total_cost, c.cost, kCostTolerance) << "K" << c.K << "N" << c.N << "M" << c.M;
  }
}

}  // namespace
}  // namespace ferry::ltl
