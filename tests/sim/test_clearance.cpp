// Clearance monitor (FCL): distances against the analytic values for the shapes bfsim uses.
#include <catch2/catch.hpp>
#include <random>

#include "bfsim/sim/clearance.hpp"

using namespace bfsim;

namespace {
Scenario team(int d, int n, double radius, double gamma) {
  Scenario sc;
  sc.dimension = d;
  sc.collision = {gamma, radius};
  for (int i = 0; i < n; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.start_W = Vec3(3.0 * i, 0, 0);
    r.target_W = r.start_W;
    sc.robots.push_back(r);
  }
  return sc;
}
}  // namespace

TEST_CASE("clearance of two robots matches separation - 2 radius", "[clearance]") {
  for (int d : {2, 3}) {
    ClearanceMonitor mon(team(d, 2, 0.2, 0.5));
    for (double sep : {2.0, 1.0, 0.6, 0.45, 0.41, 0.40, 0.39, 0.3}) {
      const Vec3 dir = d == 2 ? Vec3(0.6, 0.8, 0) : Vec3(0.48, 0.6, 0.64);
      const auto r = mon.measure({Vec3(1, 2, 0), Vec3(1, 2, 0) + sep * dir});
      INFO("d = " << d << ", separation " << sep);
      CHECK(r.min_separation == Approx(sep).epsilon(1e-12));
      if (sep > 0.4) CHECK(r.min_clearance == Approx(sep - 0.4).margin(1e-6));
      if (sep <= 0.4) CHECK(r.min_clearance <= 1e-6);  // GJK tolerance at touching
      if (sep < 0.4) CHECK(r.min_clearance == Approx(sep - 0.4).margin(1e-6));
      CHECK(r.below_gamma.size() == (sep < 0.5 ? 1u : 0u));
      CHECK(r.contacts.size() == (sep <= 0.4 ? 1u : 0u));  // touching counts
    }
  }
}

TEST_CASE("the broadphase finds the nearest pair and every pair below gamma", "[clearance]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 12);
  for (int d : {2, 3}) {
    const int n = 80;
    ClearanceMonitor mon(team(d, n, 0.1, 0.9));
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<Vec3> p;
      for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
      const auto r = mon.measure(p);
      // Brute force reference.
      double best = 1e300;
      std::vector<RobotPair> below;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          const double s = (p[i] - p[j]).norm();
          best = std::min(best, s);
          if (s < 0.9) below.push_back({i, j});
        }
      CHECK(r.min_separation == Approx(best).epsilon(1e-9));
      CHECK(r.min_clearance == Approx(best - 0.2).margin(1e-6));
      CHECK(r.below_gamma == below);
    }
  }
}
