// The discrete vocabulary of Def. 7 (common/discrete.h): action names, the round rules and their
// messages, the state a round leads to, and rounds in words.
#include <gtest/gtest.h>

#include "common/discrete.h"
#include "common/round_status.h"

namespace ferry {
namespace {

// Three regions, two agents, one object: a1 in r0 next to o1, a2 in r1, both free.
DiscreteNames names() { return {{"r0", "r1", "r2"}, {"a1", "a2"}, {"o1"}}; }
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
