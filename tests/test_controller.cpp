// Control laws: eq. (8)/(9) and the proportional law, by hand; the interface cannot take
// positions.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <type_traits>

#include "bfsim/controller.hpp"

using namespace bfsim;

namespace {
ControllerSpec spec() { return {Law::finite_time, 2.0, 5.0, 6.0, 50.0, 0.01}; }
Bearing b(double x, double y, double z = 0) { return *Bearing::between(Vec3::Zero(), Vec3(x, y, z)); }
}  // namespace

// The law's only inputs are bearings and time: no overload takes positions, and a Bearing
// cannot be made from a raw vector (only Bearing::between, which normalises).
static_assert(!std::is_invocable_v<decltype(&ControlLaw::command), const ControlLaw&, int,
                                   std::span<const Vec3>, double>);
static_assert(std::is_invocable_v<decltype(&ControlLaw::command), const ControlLaw&, int,
                                  std::span<const Bearing>, double>);
static_assert(!std::is_constructible_v<Bearing, Vec3>);
static_assert(!std::is_convertible_v<Vec3, Bearing>);
static_assert(!std::is_default_constructible_v<Bearing>);

TEST_CASE("mu and mu_dot/mu follow eq. (8) and the right derivative at T", "[controller]") {
  const ControllerSpec c = spec();
  CHECK(mu(c, 0) == 1.0);
  CHECK(mu(c, 25) == Approx(std::pow(2.0, 6)));
  CHECK(mu(c, 50) == 1.0);
  CHECK(mu(c, 80) == 1.0);
  CHECK(mu_dot_over_mu(c, 0) == Approx(6.0 / 50));
  CHECK(mu_dot_over_mu(c, 49.99) == Approx(6.0 / 0.01));
  CHECK(mu_dot_over_mu(c, 50) == 0.0);
  CHECK(mu_dot_over_mu(c, 5000 * 0.01) == 0.0);  // tick arithmetic landing on T
  CHECK(mu_dot_over_mu(c, 50 - 1e-12) == 0.0);   // within 1e-9 T of T counts as T
  CHECK(mu_dot_over_mu(c, 1e6) == 0.0);
  // Numerical derivative agrees with h/(T - t).
  const double t = 31.7, dt = 1e-6;
  const double numeric = (std::log(mu(c, t + dt)) - std::log(mu(c, t - dt))) / (2 * dt);
  CHECK(numeric == Approx(mu_dot_over_mu(c, t)).epsilon(1e-6));
}

TEST_CASE("the finite-time gain stays finite on every tick up to and past T", "[controller]") {
  const ControllerSpec c = spec();
  FiniteTimeLaw law(c, {FollowerDesign{{b(0, 1)}, Vec3(1, 1, 1)}});
  const Bearing g = b(1, 1);
  double largest = 0;
  for (long k = 0; k <= 10000; ++k) {
    const double t = static_cast<double>(k) * c.tick;
    const Vec3 u = law.command(0, std::span<const Bearing>(&g, 1), t);
    REQUIRE(std::isfinite(u.norm()));
    largest = std::max(largest, law.gain(t));
  }
  CHECK(largest == Approx(2 + 5 * 6 / 0.01).epsilon(1e-6));  // at T - tick
  CHECK(law.gain(50) == 2.0);
}

TEST_CASE("eq. (9) by hand: (a + b mu_dot/mu) U sum (g - g*)", "[controller]") {
  const ControllerSpec c = spec();
  FollowerDesign d{{b(0, 1), b(1, 0)}, Vec3(1.0, 0.5, 1.0)};  // U = diag(1, 1/2): S = diag(1, 2)
  FiniteTimeLaw law(c, {d});
  const std::vector<Bearing> g{b(1, 1), b(1, -1)};
  const double s = 1 / std::sqrt(2.0);
  const Vec3 sum = Vec3(s, s, 0) - Vec3(0, 1, 0) + Vec3(s, -s, 0) - Vec3(1, 0, 0);
  const double gain = 2 + 5 * 6 / (50 - 10.0);
  const Vec3 expected(gain * sum.x(), gain * 0.5 * sum.y(), 0);
  CHECK((law.command(0, g, 10.0) - expected).norm() < 1e-14);
  // After T only a remains.
  CHECK((law.command(0, g, 60.0) - Vec3(2 * sum.x(), 2 * 0.5 * sum.y(), 0)).norm() < 1e-14);
  // At the desired bearings the command is zero.
  CHECK(law.command(0, d.g_star, 10.0).norm() < 1e-15);
}

TEST_CASE("the proportional law by hand: -a U sum P_g g*", "[controller]") {
  ControllerSpec c = spec();
  c.law = Law::proportional;
  FollowerDesign d{{b(0, 1)}, Vec3(1, 1, 1)};
  ProportionalLaw law(c, {d});
  const std::vector<Bearing> g{b(1, 1)};
  // P_g g* with g = (1,1)/sqrt2, g* = (0,1): g* - g (g.g*) = (0,1) - (1/2, 1/2) = (-1/2, 1/2).
  CHECK((law.command(0, g, 3.0) - (-2.0) * Vec3(-0.5, 0.5, 0)).norm() < 1e-14);
  CHECK(law.gain(0) == 2.0);
  CHECK(law.gain(1e9) == 2.0);
  CHECK(law.command(0, d.g_star, 0).norm() < 1e-15);
}
