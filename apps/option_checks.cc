#include "apps/option_checks.h"

#include <cmath>
#include <cstdlib>

#include "common/echoed.h"
#include "common/errors.h"

namespace ferry::app {

namespace {
std::string interval_text(double low, Bound low_bound, double high, Bound high_bound) {
  const std::string low_text = full_precision(low), high_text = full_precision(high);
  if (std::isinf(high)) return (low_bound == Bound::kIncluded ? ">= " : "> ") + low_text;
  if (low_bound == Bound::kExcluded && high_bound == Bound::kIncluded) return "> " + low_text + " and <= " + high_text;
  if (low_bound == Bound::kIncluded && high_bound == Bound::kIncluded) return "from " + low_text + " to " + high_text;
  if (low_bound == Bound::kExcluded) return "> " + low_text + " and < " + high_text;
  return ">= " + low_text + " and < " + high_text;
}
}  // namespace

CLI::Validator finite_number(double low, Bound low_bound, double high, Bound high_bound) {
  const std::string wanted = "must be a finite number " + interval_text(low, low_bound, high, high_bound);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end == text.c_str() + text.size();
        const bool above_low = low_bound == Bound::kIncluded ? value >= low : value > low;
        const bool below_high = high_bound == Bound::kIncluded ? value <= high : value < high;
        if (number && std::isfinite(value) && above_low && below_high) return "";
        return wanted + " (got '" + echoed(text) + "')";
      },
      "", "finite number");
}

}  // namespace ferry::app
