// The control law (6) and the Lyapunov function of Lemma 1 (navfn/controller.h).
#include "navfn/controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ferry::navfn {
namespace {

TEST(Controller, GainsScaleThePotentialByTheWorkspaceRadius) {
  scenario::ControlParams params;
  params.k = 30;
  params.d = 10;
  const ControlGains gains = control_gains(params, geometry::Ball(geometry::Vec3::Zero(), 10.0));
  EXPECT_DOUBLE_EQ(gains.potential_scale, 300.0);  // Φ₀ = k·r₀ (J)
  EXPECT_DOUBLE_EQ(gains.damping, 10.0);
}

TEST(Controller, TorqueIsGravityMinusGradientMinusDamping) {
  const ControlGains gains{300.0, 10.0};
  const Eigen::Vector3d g(1.0, -2.0, 0.5), grad(0.01, 0.0, -0.002), qd(0.1, 0.2, -0.3);
  const Eigen::VectorXd tau = navigation_torque(gains, g, grad, qd);
  EXPECT_TRUE(tau.isApprox(g - 300.0 * grad - 10.0 * qd, 1e-15));
  EXPECT_TRUE(holding_torque(gains, g, qd).isApprox(g - 10.0 * qd, 1e-15));
}

TEST(Controller, ProximityDampingIsTheScenarioDampingFarAwayAndGrowsTowardsContact) {
  const ControlGains gains{300.0, 10.0};
  EXPECT_DOUBLE_EQ(proximity_damping(gains, 1.0, 2.0), 10.0);  // nothing within the cutoff: d
  EXPECT_DOUBLE_EQ(proximity_damping(gains, 0.5, 2.0), 30.0);  // d (1 + c (1 − ψ)/ψ)
  EXPECT_DOUBLE_EQ(proximity_damping(gains, 0.1, 2.0), 190.0);
  EXPECT_DOUBLE_EQ(proximity_damping(gains, 0.1, 0.0), 10.0);  // c = 0: the plain law (6)
  EXPECT_TRUE(std::isfinite(proximity_damping(gains, 0.0, 2.0)));  // at contact: large, finite
  const Eigen::Vector3d g(1.0, -2.0, 0.5), grad(0.01, 0.0, -0.002), qd(0.1, 0.2, -0.3);
  EXPECT_TRUE(damped_navigation_torque(gains, g, grad, 30.0 * qd).isApprox(g - 300.0 * grad - 30.0 * qd, 1e-15));
}

TEST(Controller, ProximityDampingBrakesOnlyTheMotionTowardsWhatIsNearAndNeverAddsEnergy) {
  const ControlGains gains{300.0, 10.0};
  const Eigen::Vector3d away(0.0, 2.0, 0.0);  // the obstacle lies along −y
  // Motion past it (along x) feels only d; motion towards it (along y) feels D.
  EXPECT_TRUE(proximity_damping_force(gains, 30.0, away, Eigen::Vector3d(0.5, 0, 0)).isApprox(Eigen::Vector3d(5, 0, 0), 1e-15));
  EXPECT_TRUE(proximity_damping_force(gains, 30.0, away, Eigen::Vector3d(0, -0.5, 0)).isApprox(Eigen::Vector3d(0, -15, 0), 1e-15));
  // D = d is the plain damping of (6), and without a direction the extra acts on all of q̇.
  const Eigen::Vector3d qd(0.1, 0.2, -0.3);
  EXPECT_TRUE(proximity_damping_force(gains, 10.0, away, qd).isApprox(10.0 * qd, 1e-15));
  EXPECT_TRUE(proximity_damping_force(gains, 30.0, Eigen::Vector3d::Zero(), qd).isApprox(30.0 * qd, 1e-15));
  // Lemma 1: its power q̇ᵀf is at least d|q̇|² for any direction and velocity.
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d n = Eigen::Vector3d::Random(), v = Eigen::Vector3d::Random();
    EXPECT_GE(v.dot(proximity_damping_force(gains, 190.0, n, v)), 10.0 * v.squaredNorm() - 1e-12);
  }
}

TEST(Controller, ApproachBrakingIsTwiceTheInertiaTimesSpeedOverTheSeparation) {
  // ψ = 1 − (1 − s/L)³ with L = 1.25 m: s = 0.25 m gives ψ = 1 − 0.8³.
  const double L = 1.25, psi = 1.0 - 0.8 * 0.8 * 0.8;
  EXPECT_NEAR(approach_braking_damping(psi, L, 3.0, 18.0), 2.0 * 18.0 * 3.0 / 0.25, 1e-9);
  EXPECT_EQ(approach_braking_damping(psi, L, -3.0, 18.0), 0.0);  // moving away: no braking
  EXPECT_EQ(approach_braking_damping(1.0, L, 3.0, 18.0), 0.0);   // nothing within the cutoff
  EXPECT_TRUE(std::isfinite(approach_braking_damping(0.0, L, 3.0, 18.0)));  // at contact: large, finite
  // A free approach under this damping alone, m v̇ = −D_b v: v falls like s² (d ln v = 2 d ln s), so
  // the gap never closes, and the braking force 2 m v²/s ∝ s³ is largest where braking starts.
  const double m = 18.0, dt = 1e-4, v0 = 3.0;
  double s = L, v = v0, largest_force = 0.0, worst_excess = 0.0;
  for (int k = 0; k < 100000; ++k) {  // 10 s
    const double remaining = 1.0 - s / L;
    const double force = approach_braking_damping(1.0 - remaining * remaining * remaining, L, v, m) * v;
    largest_force = std::max(largest_force, force);
    v -= dt * force / m;
    s -= dt * v;
    ASSERT_GT(s, 0.0) << "contact at step " << k;
    worst_excess = std::max(worst_excess, v / (v0 * (s / L) * (s / L)) - 1.0);
  }
  EXPECT_LT(worst_excess, 0.01);
  EXPECT_LT(v, 0.01 * v0);
  EXPECT_NEAR(largest_force, 2.0 * m * v0 * v0 / L, 1.0);
}

// Lemma 1 for a unit mass driven by (6) in the potential φ(q) = 1 − exp(−|q|²) (values in [0, 1)),
// with gravity exactly compensated: V = Φ₀φ + ½|q̇|² must fall exactly by ∫ d|q̇|² dt.
TEST(Controller, EnergyBalanceOfLemmaOne) {
  const ControlGains gains{3.0, 0.5};
  const auto phi = [](const Eigen::Vector2d& q) { return 1.0 - std::exp(-q.squaredNorm()); };
  const auto grad = [](const Eigen::Vector2d& q) -> Eigen::Vector2d { return 2.0 * q * std::exp(-q.squaredNorm()); };
  const auto acceleration = [&](const Eigen::Vector2d& q, const Eigen::Vector2d& qd) -> Eigen::Vector2d {
    return navigation_torque(gains, Eigen::Vector2d::Zero(), grad(q), qd);  // B = I
  };
  Eigen::Vector2d q(1.2, -0.4), qd = Eigen::Vector2d::Zero();
  const double V0 = lyapunov_value(gains, phi(q), kinetic_energy(Eigen::Matrix2d::Identity(), qd));
  double dissipated = 0;
  const double h = 1e-3;
  for (int step = 0; step < 5000; ++step) {  // classical RK4 on (q, q̇, dissipated energy)
    const auto rate = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& v) { return acceleration(x, v); };
    const Eigen::Vector2d k1q = qd, k1v = rate(q, qd);
    const Eigen::Vector2d k2q = qd + 0.5 * h * k1v, k2v = rate(q + 0.5 * h * k1q, k2q);
    const Eigen::Vector2d k3q = qd + 0.5 * h * k2v, k3v = rate(q + 0.5 * h * k2q, k3q);
    const Eigen::Vector2d k4q = qd + h * k3v, k4v = rate(q + h * k3q, k4q);
    const double p1 = gains.damping * k1q.squaredNorm(), p2 = gains.damping * k2q.squaredNorm();
    const double p3 = gains.damping * k3q.squaredNorm(), p4 = gains.damping * k4q.squaredNorm();
    dissipated += h / 6 * (p1 + 2 * p2 + 2 * p3 + p4);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const double V = lyapunov_value(gains, phi(q), kinetic_energy(Eigen::Matrix2d::Identity(), qd));
  EXPECT_LT(V, V0);
  EXPECT_GT(dissipated, 0.1);
  // RK4 with h = 1e-3 on this smooth system: global error O(h⁴) ≈ 1e-12 per unit time; 1e-9 is ample.
  EXPECT_NEAR(V0 - V, dissipated, 1e-9);
}

}  // namespace
}  // namespace ferry::navfn
