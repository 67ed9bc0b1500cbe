#pragma once
// Checks of numeric command-line options, run by CLI11 while it parses: a bad value is reported as
// "--OPTION: what is wrong (got 'VALUE')" with exit code 2 before a command reads or writes anything.
#include <CLI/CLI.hpp>

#include <limits>
#include <string>

namespace ferry::app {

/// Whether an interval end belongs to the allowed values.
enum class Bound { kIncluded, kExcluded };

/// A finite number from `low` to `high` (each end included or not; `high` may be infinity: no upper
/// bound). CLI::Range is not used: it lets "nan" through, since every comparison with NaN is false.
CLI::Validator finite_number(double low, Bound low_bound, double high = std::numeric_limits<double>::infinity(),
                             Bound high_bound = Bound::kIncluded);

}  // namespace ferry::app
