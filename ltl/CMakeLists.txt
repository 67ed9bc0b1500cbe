# ferry::ltl: LTL formulas, Büchi automata, HOA, the transition system of Def. 7, product and lasso search.
# Depends on nothing physical. One source per line.
ferry_add_module(ltl
  SOURCES
    automaton.cc
    formula.cc
    parser.cc
    rewrite.cc
    containment.cc
    guard_algebra.cc
    translate.cc
    reduce.cc
    wdba.cc
    hoa.cc
    planning_problem.cc
    transition_system.cc
    product.cc
    region_relaxation.cc
    planner.cc
    plan_io.cc
  PUBLIC_DEPS
    ferry::common
  PRIVATE_DEPS
    nlohmann_json::nlohmann_json
)
