# ferry::ltl, in two parts: automata/ (LTL formulas, the LTL -> Büchi translator, HOA) and planning/
# (the transition system of Def. 7, product, lasso search, plan.json), which builds on automata/ and
# never the reverse (tests/layering/check_layering.sh). Depends on nothing physical. One source per line.
ferry_add_module(ltl
  SOURCES
    automata/automaton.cc
    automata/formula.cc
    automata/parser.cc
    automata/rewrite.cc
    automata/containment.cc
    automata/guard_algebra.cc
    automata/translate.cc
    automata/reduce.cc
    automata/wdba.cc
    automata/hoa.cc
    planning/planning_problem.cc
    planning/transition_system.cc
    planning/product.cc
    planning/region_relaxation.cc
    planning/planner.cc
    planning/plan_io.cc
  PUBLIC_DEPS
    ferry::common
  PRIVATE_DEPS
    nlohmann_json::nlohmann_json
)
