#pragma once
// Numbers as the run's report and progress lines print them.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/count_text.h"
#include "common/progress.h"

namespace ferry::pipeline {

/// `value` with `digits` decimals ("%.*f"); "–" when it is not finite (a clearance of a kind without pairs).
std::string fixed(double value, int digits);

/// A parameter or measured value in 4 significant digits ("%.4g"): 7, 0.001, 7.211, 1.324e-05.
std::string short_number(double value);

/// A count with thousands separated: 215880 → "215,880" (common/count_text.h).
using ferry::grouped;

/// `text` (a sentence from another module, e.g. the verifier's bounds) with every decimal number in it
/// (one with a point or an exponent) as short_number prints it; integers and digits within names
/// (pi2, a1, v1.2) are kept: "gravity [0, 0, -9.8100000000000005]" → "gravity [0, 0, -9.81]".
std::string readable_numbers(const std::string& text);

/// "1 round", "7 rounds".
std::string plural(std::size_t count, const std::string& word);

/// Durations and remaining times of progress lines: "3 min 5 s", "ETA 12 s" (common/progress.h).
using ferry::duration_text;
using ferry::eta_text;

}  // namespace ferry::pipeline
