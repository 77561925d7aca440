// Control laws: eq. (8)/(9) and the proportional law, by hand; the interface cannot take
// positions.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <type_traits>

#include "bfsim/control/law.hpp"

using namespace bfsim;

namespace {
ControllerSpec spec() { return {kFiniteTimeLaw, 2.0, 5.0, 6.0, 50.0, 0.01}; }
Bearing b(double x, double y, double z = 0) { return *Bearing::between(Vec3::Zero(), Vec3(x, y, z)); }
LawDesign design(const ControllerSpec& c, Vec3 U) {
  LawDesign d;
  d.controller = c;
  d.followers = {1};
  d.U = {U};
  return d;
}
// Measurements of neighbours 0, 1, ... with the given readings and desired bearings.
std::vector<Measurement> meas(const std::vector<std::optional<Bearing>>& g, const std::vector<Bearing>& g_star) {
  std::vector<Measurement> out;
  for (std::size_t k = 0; k < g.size(); ++k) out.push_back({static_cast<int>(k), g[k], g_star[k]});
  return out;
}
}  // namespace

// The law's only inputs are measurements (bearings, no lengths) and time: no overload takes
// positions, and a Bearing cannot be made from an arbitrary vector (only Bearing::between, which
// normalises, and Bearing::from_unit, which refuses anything but a unit vector).
static_assert(!std::is_invocable_v<decltype(&ControlLaw::command), const ControlLaw&, int,
                                   std::span<const Vec3>, double>);
static_assert(std::is_invocable_v<decltype(&ControlLaw::command), const ControlLaw&, int,
                                  std::span<const Measurement>, double>);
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
  FiniteTimeLaw law(design(c, Vec3(1, 1, 1)));
  const auto m = meas({b(1, 1)}, {b(0, 1)});
  double largest = 0;
  for (long k = 0; k <= 10000; ++k) {
    const double t = static_cast<double>(k) * c.tick;
    const Vec3 u = law.command(0, m, t);
    REQUIRE(std::isfinite(u.norm()));
    largest = std::max(largest, law.gain(t));
  }
  CHECK(largest == Approx(2 + 5 * 6 / 0.01).epsilon(1e-6));  // at T - tick
  CHECK(law.gain(50) == 2.0);
}

TEST_CASE("eq. (9) by hand: (a + b mu_dot/mu) U sum (g - g*)", "[controller]") {
  const ControllerSpec c = spec();
  FiniteTimeLaw law(design(c, Vec3(1.0, 0.5, 1.0)));  // U = diag(1, 1/2): S = diag(1, 2)
  const std::vector<Bearing> g_star{b(0, 1), b(1, 0)};
  const auto g = meas({b(1, 1), b(1, -1)}, g_star);
  const double s = 1 / std::sqrt(2.0);
  const Vec3 sum = Vec3(s, s, 0) - Vec3(0, 1, 0) + Vec3(s, -s, 0) - Vec3(1, 0, 0);
  const double gain = 2 + 5 * 6 / (50 - 10.0);
  const Vec3 expected(gain * sum.x(), gain * 0.5 * sum.y(), 0);
  CHECK((law.command(0, g, 10.0) - expected).norm() < 1e-14);
  // After T only a remains.
  CHECK((law.command(0, g, 60.0) - Vec3(2 * sum.x(), 2 * 0.5 * sum.y(), 0)).norm() < 1e-14);
  // At the desired bearings the command is zero.
  CHECK(law.command(0, meas({g_star[0], g_star[1]}, g_star), 10.0).norm() < 1e-15);
}

TEST_CASE("a missing reading contributes nothing, and no reading holds the follower still", "[controller]") {
  const ControllerSpec c = spec();
  FiniteTimeLaw ft(design(c, Vec3(1, 1, 1)));
  ProportionalLaw prop(design(c, Vec3(1, 1, 1)));
  const std::vector<Bearing> g_star{b(0, 1), b(1, 0)};
  const auto both = meas({b(1, 1), b(1, -1)}, g_star);
  const auto second_missing = meas({b(1, 1), std::nullopt}, g_star);
  const auto only_first = meas({b(1, 1)}, {g_star[0]});
  for (const ControlLaw* law : {static_cast<const ControlLaw*>(&ft), static_cast<const ControlLaw*>(&prop)}) {
    CHECK((law->command(0, second_missing, 10.0) - law->command(0, only_first, 10.0)).norm() == 0.0);
    CHECK((law->command(0, second_missing, 10.0) - law->command(0, both, 10.0)).norm() > 0.1);
    CHECK(law->command(0, meas({std::nullopt, std::nullopt}, g_star), 10.0) == Vec3::Zero());
    CHECK(law->command(0, {}, 10.0) == Vec3::Zero());
  }
}

TEST_CASE("the proportional law by hand: -a U sum P_g g*", "[controller]") {
  ControllerSpec c = spec();
  c.law = kProportionalLaw;
  ProportionalLaw law(design(c, Vec3(1, 1, 1)));
  const auto g = meas({b(1, 1)}, {b(0, 1)});
  // P_g g* with g = (1,1)/sqrt2, g* = (0,1): g* - g (g.g*) = (0,1) - (1/2, 1/2) = (-1/2, 1/2).
  CHECK((law.command(0, g, 3.0) - (-2.0) * Vec3(-0.5, 0.5, 0)).norm() < 1e-14);
  CHECK(law.gain(0) == 2.0);
  CHECK(law.gain(1e9) == 2.0);
  CHECK(law.command(0, meas({b(0, 1)}, {b(0, 1)}), 0).norm() < 1e-15);
}
