#include "scenario/plan_actions.h"

namespace ferry::scenario {

std::string describe_round(const Scenario& s, const Round& round) { return ferry::describe_round(s.names(), round); }

}  // namespace ferry::scenario
