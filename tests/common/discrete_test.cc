// The discrete vocabulary of Def. 7 (common/discrete.h): action names, the round rules and their
// messages, the state a round leads to, and rounds in words.
#include <gtest/gtest.h>

#include "common/discrete.h"
#include "common/round_status.h"

namespace ferry {
namespace {

// Three regions, two agents, one object: a1 in r0 next to o1, a2 in r1, both free.
DiscreteNames names() { return {{"r0", "r1", "r2"}, {"a1", "a2"}, {"o1"}, {}, {}}; }
DiscreteState start() { return {{0, 1}, {0}, {-1, -1}}; }
Action idle(int agent, int region) { return {ActionType::kIdle, agent, -1, region, region}; }

TEST(Discrete, ActionNamesReadBack) {
  for (ActionType type : {ActionType::kGoto, ActionType::kTransport, ActionType::kGrasp, ActionType::kRelease, ActionType::kIdle})
    EXPECT_EQ(action_type_from_name(action_name(type)), type);
  EXPECT_FALSE(action_type_from_name("fly").has_value());
  EXPECT_FALSE(action_type_from_name("Goto").has_value());
  EXPECT_TRUE(changes_region(ActionType::kTransport));
  EXPECT_FALSE(changes_region(ActionType::kGrasp));
}

TEST(Discrete, ValidRoundsApplyWithTheFrameAxioms) {
  const Round grasp = {{ActionType::kGrasp, 0, 0, 0, 0}, {ActionType::kGoto, 1, -1, 1, 2}};
  EXPECT_EQ(check_round(names(), start(), grasp), "");
  EXPECT_TRUE(has_motion(grasp));
  const DiscreteState held = apply_round(start(), grasp);
  EXPECT_EQ(held, (DiscreteState{{0, 2}, {0}, {0, -1}}));
  const Round transport = {{ActionType::kTransport, 0, 0, 0, 1}, idle(1, 2)};
  EXPECT_EQ(check_round(names(), held, transport), "");
  EXPECT_EQ(apply_round(held, transport), (DiscreteState{{1, 2}, {1}, {0, -1}}));  // the object goes along
  EXPECT_EQ(round_between(start(), held), grasp);
  EXPECT_FALSE(has_motion({idle(0, 0), idle(1, 1)}));
}

TEST(Discrete, InvalidRoundsSayWhyInTheirNames) {
  EXPECT_EQ(check_round(names(), start(), {idle(0, 0)}), "a round needs one action per agent (2), got 1");
  EXPECT_EQ(check_round(names(), start(), {idle(1, 1), idle(0, 0)}), "actions must be in agent order");
  EXPECT_EQ(check_round(names(), start(), {idle(0, 2), idle(1, 1)}), "a1 is in r0, not in r2");
  EXPECT_EQ(check_round(names(), start(), {{ActionType::kGoto, 0, -1, 0, 0}, idle(1, 1)}), "a1: goto to the region it is already in");
  EXPECT_EQ(check_round(names(), start(), {{ActionType::kTransport, 0, 0, 0, 2}, idle(1, 1)}),
            "a1 does not hold o1: transport needs a grasp (Def. 5, Def. 7 (2))");
  EXPECT_EQ(check_round(names(), start(), {idle(0, 0), {ActionType::kGrasp, 1, 0, 1, 1}}),
            "a2 (in r1) cannot grasp o1 (in r0): a grasp needs co-location (Def. 4)");
  EXPECT_EQ(check_round(names(), start(), {{ActionType::kGoto, 0, -1, 0, 1}, idle(1, 1)}),
            "a1 and a2 would both end in r1 (at most one agent per region, Def. 7 (i))");
  EXPECT_EQ(check_round(names(), start(), {{ActionType::kGrasp, 0, 5, 0, 0}, idle(1, 1)}), "a1: unknown object");
  // A swap is one synchronized round (Def. 7 (iii)).
  EXPECT_EQ(check_round(names(), start(), {{ActionType::kGoto, 0, -1, 0, 1}, {ActionType::kGoto, 1, -1, 1, 0}}), "");
}

// Cooperative transportation (beyond the paper): r0 takes three agents, r1 two, r2 one; the bar
// needs two carriers. a1 and a2 stand with the bar in r0, a3 in r1.
DiscreteNames cooperative_names() { return {{"r0", "r1", "r2"}, {"a1", "a2", "a3"}, {"bar"}, {3, 2, 1}, {2}}; }
DiscreteState cooperative_start() { return {{0, 0, 1}, {0}, {-1, -1, -1}}; }

TEST(Discrete, CarriersGraspTransportAndReleaseTogether) {
  const DiscreteNames names = cooperative_names();
  EXPECT_EQ(check_state(names, cooperative_start()), "");
  const Round grasp = {{ActionType::kGrasp, 0, 0, 0, 0}, {ActionType::kGrasp, 1, 0, 0, 0}, idle(2, 1)};
  EXPECT_EQ(check_round(names, cooperative_start(), grasp), "");
  const DiscreteState held = apply_round(cooperative_start(), grasp);
  EXPECT_EQ(held, (DiscreteState{{0, 0, 1}, {0}, {0, 0, -1}}));
  EXPECT_EQ(round_between(cooperative_start(), held), grasp);
  // Both holders transport the bar into r1, which then holds them and a3 ... beyond its capacity 2.
  const Round into_r1 = {{ActionType::kTransport, 0, 0, 0, 1}, {ActionType::kTransport, 1, 0, 0, 1}, idle(2, 1)};
  EXPECT_EQ(check_round(names, held, into_r1), "3 agents would end in r1, its capacity is 2 (capacity rule)");
  // With a3 leaving for r0 in the same round it fits (a synchronized round, as swaps).
  const Round swap = {{ActionType::kTransport, 0, 0, 0, 1}, {ActionType::kTransport, 1, 0, 0, 1}, {ActionType::kGoto, 2, -1, 1, 0}};
  EXPECT_EQ(check_round(names, held, swap), "");
  const DiscreteState moved = apply_round(held, swap);
  EXPECT_EQ(moved, (DiscreteState{{1, 1, 0}, {1}, {0, 0, -1}}));
  EXPECT_EQ(round_between(held, moved), swap);
  // r2 takes one agent: the group does not fit.
  EXPECT_EQ(check_round(names, held, {{ActionType::kTransport, 0, 0, 0, 2}, {ActionType::kTransport, 1, 0, 0, 2}, idle(2, 1)}),
            "a1 and a2 would both end in r2 (at most one agent per region, Def. 7 (i))");
  const Round release = {{ActionType::kRelease, 0, 0, 1, 1}, {ActionType::kRelease, 1, 0, 1, 1}, idle(2, 0)};
  EXPECT_EQ(check_round(names, moved, release), "");
  EXPECT_EQ(apply_round(moved, release), (DiscreteState{{1, 1, 0}, {1}, {-1, -1, -1}}));
}

TEST(Discrete, JointActionsAreAllOrNothing) {
  const DiscreteNames names = cooperative_names();
  EXPECT_EQ(check_round(names, cooperative_start(), {{ActionType::kGrasp, 0, 0, 0, 0}, idle(1, 0), idle(2, 1)}),
            "bar takes 2 carriers, 1 grasp it in this round (its carriers grasp it together)");
  const DiscreteState held = {{0, 0, 1}, {0}, {0, 0, -1}};
  EXPECT_EQ(check_round(names, held, {{ActionType::kTransport, 0, 0, 0, 1}, idle(1, 0), idle(2, 1)}),
            "a1 and a2 hold bar together: they transport it to one region, release it or idle together "
            "(transport bar r0->r1 vs idle in r0)");
  EXPECT_EQ(check_round(names, held, {{ActionType::kRelease, 0, 0, 0, 0}, idle(1, 0), idle(2, 1)}),
            "a1 and a2 hold bar together: they transport it to one region, release it or idle together "
            "(release bar in r0 vs idle in r0)");
  EXPECT_EQ(check_round(names, held, {idle(0, 0), {ActionType::kGoto, 1, -1, 0, 2}, idle(2, 1)}),
            "a2 holds bar: it must transport or release it, not goto (Def. 7 (1))");
  // States: half a grasp, a holder away from the object, more agents than the capacity.
  EXPECT_EQ(check_state(names, {{0, 0, 1}, {0}, {0, -1, -1}}),
            "bar is held by 1 agents, it takes 2 carriers (held by all of them or by none)");
  EXPECT_EQ(check_state(names, {{0, 1, 1}, {0}, {0, 0, -1}}), "a2 (in r1) holds bar (in r0): a grasp needs co-location (Def. 4)");
  EXPECT_EQ(check_state(names, {{2, 2, 1}, {0}, {-1, -1, -1}}), "r2 holds more agents than its capacity 1 (capacity rule, Def. 7 (i))");
}

TEST(Discrete, RoundsInWords) {
  const Round round = {{ActionType::kTransport, 0, 0, 0, 1}, {ActionType::kGoto, 1, -1, 1, 2}};
  EXPECT_EQ(describe_round(names(), round), "a1 transport o1 r0->r1, a2 goto r1->r2");
  EXPECT_EQ(describe_round(names(), {{ActionType::kGrasp, 0, 0, 0, 0}, idle(1, 1)}), "a1 grasp o1 in r0");
  EXPECT_EQ(describe_round(names(), {idle(0, 0), idle(1, 1)}), "(all idle)");
  EXPECT_EQ(describe_action(names(), idle(1, 1)), "idle in r1");
  EXPECT_EQ(describe_action(names(), {ActionType::kRelease, 0, 0, 2, 2}), "release o1 in r2");
}

TEST(Discrete, RoundStatusNamesReadBack) {
  for (RoundStatus status : {RoundStatus::kReached, RoundStatus::kStuck, RoundStatus::kCollision, RoundStatus::kTimeout, RoundStatus::kDone})
    EXPECT_EQ(round_status_from_name(status_name(status)), status);
  EXPECT_FALSE(round_status_from_name("pass").has_value());
  EXPECT_TRUE(round_succeeded(RoundStatus::kDone));
  EXPECT_FALSE(round_succeeded(RoundStatus::kTimeout));
}

}  // namespace
}  // namespace ferry
