#pragma once
// The gradient check of the navigation function's tests: ∇φ against central differences of φ.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "navfn/navigation_function.h"

namespace ferry::test {

/// ∇φ at q (in `value`) against central differences of φ with step h in every coordinate of every
/// moving agent, within `absolute` + `relative`·|difference quotient|.
inline void expect_gradient_matches_central_differences(const navfn::NavigationScene& scene, const std::vector<Eigen::VectorXd>& q,
                                                        const navfn::NavigationValue& value, double h, double absolute,
                                                        double relative = 1e-6) {
  for (size_t a = 0; a < q.size(); ++a) {
    for (int j = 0; j < q[a].size(); ++j) {
      std::vector<Eigen::VectorXd> plus = q, minus = q;
      plus[a][j] += h;
      minus[a][j] -= h;
      const double fd = (navfn::evaluate_navigation(scene, plus).phi - navfn::evaluate_navigation(scene, minus).phi) / (2 * h);
      EXPECT_NEAR(value.gradient[a][j], fd, absolute + relative * std::abs(fd)) << "agent " << a << " coordinate " << j;
    }
  }
}

}  // namespace ferry::test
