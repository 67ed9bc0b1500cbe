#pragma once
// Numbers as the run's report and progress lines print them.
#include <string>

namespace ferry::pipeline {

/// `value` with `digits` decimals ("%.*f"); "–" when it is not finite (a clearance of a kind without pairs).
std::string fixed(double value, int digits);

}  // namespace ferry::pipeline
