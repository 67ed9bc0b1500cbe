// The planted-fault suite (docs/verification.md §8): trajectories simulated by Ferry for the bundled
// scenarios pass in both modes; every planted fault is caught with its clause, bodies and time window.
#include <gtest/gtest.h>

#include <algorithm>

#include "common/errors.h"
#include "navfn/round_executor.h"
#include "planted_faults.h"
#include "verify/verifier.h"

namespace ferry::verify::planted {
namespace {

struct Case {
  scenario::Scenario scenario;
  std::vector<scenario::Round> rounds;
  scenario::Trajectory clean;
};

// The bundled scenarios as shipped: sampled every 2 ms, dense enough for the URDF's acceleration bound
// in strict mode (docs/verification.md §4).
scenario::Scenario load_bundled(const std::string& file) {
  return scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/" + file);
}

// Fig. 2 (the scenario's own round) and the swap round of Figs. 3–4, simulated once.
const Case& simulated(const std::string& name) {
  static const Case transitions = [] {
    Case c{load_bundled("paper_sec5_transitions.yaml"), {}, {}};
    c.rounds = c.scenario.rounds;
    c.clean = navfn::run_rounds(c.scenario, c.rounds);
    return c;
  }();
  static const Case ltl = [] {
    Case c{load_bundled("paper_sec5_ltl.yaml"), {}, {}};
    const scenario::Scenario& s = c.scenario;
    const int pi1 = s.region_index("pi1"), pi2 = s.region_index("pi2");
    scenario::Round swap(2);
    swap[0].type = swap[1].type = scenario::ActionType::kGoto;
    swap[0].agent = 0, swap[0].from = pi1, swap[0].to = pi2;
    swap[1].agent = 1, swap[1].from = pi2, swap[1].to = pi1;
    c.rounds = {swap};
    c.clean = navfn::run_rounds(s, c.rounds);
    return c;
  }();
  return name == "ltl" ? ltl : transitions;
}

Report check(const Case& c, const scenario::Trajectory& t, bool strict) {
  Options options;
  options.strict = strict;
  return verify(c.scenario, t, c.rounds, options);
}

TEST(Planted, CleanSimulatedTrajectoriesPassInBothModes) {
  for (const char* name : {"transitions", "ltl"}) {
    SCOPED_TRACE(name);
    const Case& c = simulated(name);
    ASSERT_FALSE(c.clean.rounds.empty());
    EXPECT_EQ(c.clean.rounds[0].status, RoundStatus::kReached);
    EXPECT_EQ(check(c, c.clean, false).verdict, Verdict::kPass) << report_summary(check(c, c.clean, false));
    const Report strict = check(c, c.clean, true);
    // The swap's resting cube included: the plant starts objects at rest, so it never moves.
    EXPECT_EQ(strict.verdict, Verdict::kPass) << report_summary(strict);
  }
}

bool names_all(const Violation& v, const std::vector<std::string>& names) {
  return std::all_of(names.begin(), names.end(), [&](const std::string& n) {
    return std::any_of(v.bodies.begin(), v.bodies.end(), [&](const BodyPart& p) { return p.name == n; });
  });
}

TEST(Planted, EveryFaultIsCaughtWithItsClauseBodiesAndWindow) {
  const std::vector<Fault> table = faults();
  ASSERT_GE(table.size(), 15u);
  for (const Fault& fault : table) {
    SCOPED_TRACE(fault.name + ": " + fault.what);
    const Case& c = simulated(fault.scenario);
    scenario::Trajectory t = c.clean;
    for (const Expectation& e : fault.plant(c.scenario, t)) {
      SCOPED_TRACE(e.strict ? "strict" : "sample");
      if (e.outcome == "input") {
        EXPECT_THROW(check(c, t, e.strict), InputError);
        continue;
      }
      const Report report = check(c, t, e.strict);
      EXPECT_NE(report.verdict, Verdict::kPass) << report_summary(report);
      if (e.outcome == "fail") {
        EXPECT_EQ(report.verdict, Verdict::kFail) << report_summary(report);
      }
      if (e.outcome == "unproven") {
        EXPECT_EQ(report.verdict, Verdict::kUnproven) << report_summary(report);
      }
      std::vector<const Violation*> entries;
      if (e.outcome != "unproven")
        for (const Violation& v : report.violations) entries.push_back(&v);
      if (e.outcome != "fail")
        for (const Violation& v : report.unproven) entries.push_back(&v);
      const bool found = std::any_of(entries.begin(), entries.end(), [&](const Violation* v) {
        return (e.clause.empty() || v->clause == e.clause) && names_all(*v, e.bodies) && v->t_first <= e.t_last + 1e-9 &&
               v->t_last >= e.t_first - 1e-9;
      });
      EXPECT_TRUE(found) << "expected " << e.outcome << " " << e.clause << " over [" << e.t_first << ", " << e.t_last
                         << "]\n"
                         << report_summary(report);
    }
  }
}

}  // namespace
}  // namespace ferry::verify::planted
