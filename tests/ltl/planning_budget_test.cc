// The planning budget (PlanningLimits): a problem or an automaton too large for it ends in status
// budget_exceeded, naming the limit and the TS size reached, before the machine's memory runs out.
#include <gtest/gtest.h>

#include "ltl/automata/hoa.h"
#include "ltl/planning/planner.h"
#include "ltl/planning/transition_system.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

// □◇red over the Fig. 3 problem's services as an automaton of n states: a ring advanced by `red`
// (every state accepting) or, with `self_loops`, n states that each loop on every letter.
Automaton large_automaton(int n, bool self_loops) {
  std::string hoa = "HOA: v1\nStates: " + std::to_string(n) + "\nStart: 0\nAP: 1 \"red\"\nAcceptance: 1 Inf(0)\n--BODY--\n";
  for (int s = 0; s < n; ++s) {
    hoa += "State: " + std::to_string(s) + " {0}\n";
    hoa += self_loops ? "[t] " + std::to_string(s) + "\n"
                      : "[0] " + std::to_string((s + 1) % n) + "\n[!0] " + std::to_string(s) + "\n";
  }
  return read_hoa(hoa + "--END--\n", "large.hoa");
}

TEST(PlanningBudget, ManyAgentsEndInBudgetExceededNamingMemoryAndTsSize) {
  PlanningProblem problem = testing::bare_problem(16, 8, 0);  // K^N = 4.3e9 states
  problem.limits.max_memory_bytes = std::uint64_t{64} << 20;
  const Plan plan = ltl::plan(problem);
  EXPECT_EQ(plan.status, PlanStatus::kBudgetExceeded);
  EXPECT_STREQ(status_name(plan.status), "budget_exceeded");
  EXPECT_NE(plan.message.find("memory limit of 64 MiB"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find(" discovered (Remark 2's bound: "), std::string::npos) << plan.message;
  EXPECT_TRUE(plan.prefix.empty() && plan.suffix.empty());
}

// One state of 6 agents among 32 regions has ~10⁹ rounds: the buffer they are listed in doubles as
// they come, and each doubling is checked against the limit before it is made, so what the TS holds
// when it stops is within the limit (it used to double first and go past it by up to twice).
TEST(PlanningBudget, TheRoundBufferGrowsOnlyWithinTheLimit) {
  PlanningProblem problem = testing::bare_problem(32, 6, 0);
  problem.limits.max_memory_bytes = std::uint64_t{100} << 20;
  TransitionSystem ts(problem, {}, std::chrono::steady_clock::now());
  EXPECT_THROW(ts.successors(0), BudgetExceeded);
  EXPECT_LE(ts.memory_bytes(), problem.limits.max_memory_bytes);
  EXPECT_GT(ts.memory_bytes(), problem.limits.max_memory_bytes / 4);  // it did grow up to near the limit
}

TEST(PlanningBudget, DeadlineEndsInBudgetExceededNamingTime) {
  PlanningProblem problem = scaling_family_problem(8, 4, 2);  // ~10 s when run to the end
  problem.limits.max_seconds = 0.01;
  const Plan plan = ltl::plan(problem);
  EXPECT_EQ(plan.status, PlanStatus::kBudgetExceeded);
  EXPECT_NE(plan.message.find("time limit of 0.01"), std::string::npos) << plan.message;
}

TEST(PlanningBudget, SmallProblemsAreUnaffectedByTheDefaults) {
  const Plan plan = ltl::plan(testing::fig3_problem());
  EXPECT_EQ(plan.status, PlanStatus::kSatisfied) << plan.message;
}

// |Q|² lap relations: 16,384 states would need 1 GiB per relation, 65,536 states 16 GiB (it used
// to abort). Both stop at the default limit before allocating one.
TEST(PlanningBudget, HugeAutomataStopBeforeTheirLapRelationsAreAllocated) {
  for (const auto& [states, self_loops] : {std::pair{16384, false}, std::pair{65536, true}}) {
    const Plan plan = plan_with_automaton(testing::fig3_problem(), large_automaton(states, self_loops), "large.hoa");
    EXPECT_EQ(plan.status, PlanStatus::kBudgetExceeded) << states;
    EXPECT_NE(plan.message.find("memory limit of 1024 MiB"), std::string::npos) << plan.message;
    EXPECT_EQ(plan.automaton_states, states);
  }
}

TEST(PlanningBudget, AMidSizeAutomatonStillPlans) {
  const Plan plan = plan_with_automaton(testing::fig3_problem(), large_automaton(64, false), "ring.hoa");
  EXPECT_EQ(plan.status, PlanStatus::kSatisfied) << plan.message;
}

}  // namespace
}  // namespace ferry::ltl
