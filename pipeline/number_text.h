#pragma once
// Numbers as the run's report and progress lines print them.
#include <cstddef>
#include <cstdint>
#include <string>

namespace ferry::pipeline {

/// `value` with `digits` decimals ("%.*f"); "–" when it is not finite (a clearance of a kind without pairs).
std::string fixed(double value, int digits);

/// A parameter or measured value in 4 significant digits ("%.4g"): 7, 0.001, 7.211, 1.324e-05.
std::string short_number(double value);

/// A count with thousands separated: 215880 → "215,880".
std::string grouped(std::uint64_t count);

/// "1 round", "7 rounds".
std::string plural(std::size_t count, const std::string& word);

/// A remaining time for progress lines: "ETA 12 s", "ETA 3 min 5 s".
std::string eta_text(double seconds);

}  // namespace ferry::pipeline
