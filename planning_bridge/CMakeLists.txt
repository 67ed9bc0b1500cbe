# Module planning_bridge: the scenario -> planning-problem bridge (planning_bridge/plan_problem.h).
# ltl/ knows nothing physical, so this turns a scenario's regions, labels, tasks and grasps into an
# ltl::PlanningProblem. It has no physics and no rendering, so that `ferry plan` and `ferry check`
# link neither Bullet nor the pipeline. One source per line.
ferry_add_module(planning_bridge
  SOURCES
    plan_problem.cc
  PUBLIC_DEPS
    ferry::common
    ferry::scenario
    ferry::ltl
)
