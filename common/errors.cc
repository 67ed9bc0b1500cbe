#include "common/errors.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace ferry {

void require_input(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

std::string full_precision(double value) {
  // The fewest significant digits that read back to the same double (0.3, not 0.29999999999999999);
  // plain decimals in the everyday range (10, not 1e+01), exponents only for very large or small values.
  const bool plain = value == 0 || (std::abs(value) >= 1e-4 && std::abs(value) < 1e15);
  char buffer[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value && (!plain || !std::strchr(buffer, 'e'))) break;
  }
  return buffer;
}

namespace detail {
void check_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "ferry: internal invariant failed: %s (%s:%d)\n", condition, file, line);
  std::abort();
}
}  // namespace detail

}  // namespace ferry
