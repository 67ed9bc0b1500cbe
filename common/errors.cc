#include "common/errors.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <iomanip>

namespace ferry {

void require_input(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

std::string full_precision(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

namespace detail {
void check_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "ferry: internal invariant failed: %s (%s:%d)\n", condition, file, line);
  std::abort();
}
}  // namespace detail

}  // namespace ferry
