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

namespace {

// Analytic surface clearance of two bodies that do not rotate: spheres, upright cylinders at
// the same height (d = 2, in-plane discs) and axis-aligned boxes.
double box_gap(const Vec3& d, const Vec3& half_sum) {
  return (d.cwiseAbs() - half_sum).cwiseMax(0.0).norm();
}
double analytic_clearance(const Scenario& sc, int i, int j, const std::vector<Vec3>& p) {
  const Vec3 d = p[j] - p[i];
  const bool bi = sc.shape_of(i) == Shape::box, bj = sc.shape_of(j) == Shape::box;
  auto planar = [&](Vec3 v) {
    if (sc.dimension == 2) v.z() = 0;
    return v;
  };
  if (!bi && !bj) return planar(d).norm() - sc.radius_of(i) - sc.radius_of(j);
  if (bi && bj) return box_gap(d, (sc.box_size_of(i) + sc.box_size_of(j)) / 2);
  const int box = bi ? i : j, round = bi ? j : i;
  Vec3 rel = p[round] - p[box];
  const Vec3 half = sc.box_size_of(box) / 2;
  if (sc.dimension == 2) rel.z() = 0;
  return box_gap(rel, half) - sc.radius_of(round);
}

Scenario mixed(int d, int n, double gamma, std::mt19937& rng) {
  std::uniform_real_distribution<double> r(0.05, 0.6), e(0.1, 1.0);
  Scenario sc;
  sc.dimension = d;
  sc.collision = {gamma, 0.2};
  for (int i = 0; i < n; ++i) {
    RobotSpec rb;
    rb.name = "R" + std::to_string(i);
    if (i % 3 == 2) {
      rb.shape = Shape::box;
      rb.size = Vec3(e(rng), e(rng), d == 2 ? 0.4 : e(rng));
    } else {
      rb.shape = d == 2 ? Shape::cylinder : Shape::sphere;
      rb.radius = r(rng);
    }
    sc.robots.push_back(rb);
  }
  return sc;
}

}  // namespace

TEST_CASE("mixed bodies: the nearest pair by surface, every contact and gamma pair, exactly",
          "[clearance]") {
  std::mt19937 rng(11);
  for (int d : {2, 3}) {
    const int n = 60;
    const Scenario sc = mixed(d, n, 1.0, rng);
    REQUIRE_FALSE(sc.uniform_bodies());
    std::uniform_real_distribution<double> u(0, 9);
    std::vector<Vec3> p0;
    for (int i = 0; i < n; ++i) p0.emplace_back(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
    ClearanceMonitor mon(sc, p0);
    for (int trial = 0; trial < 8; ++trial) {
      std::vector<Vec3> p;
      for (int i = 0; i < n; ++i) p.push_back(p0[i] + 0.3 * trial * Vec3(std::sin(i + trial), std::cos(3.0 * i), d == 3 ? std::sin(2.0 * i) : 0.0));
      const auto r = mon.measure(p);
      double best_c = 1e300, best_s = 1e300;
      RobotPair pair_c{0, 0};
      std::vector<RobotPair> below, touching;
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          const double c = analytic_clearance(sc, i, j, p);
          const double s = (p[i] - p[j]).norm();
          if (c < best_c) {
            best_c = c;
            pair_c = {i, j};
          }
          best_s = std::min(best_s, s);
          if (s < 1.0) below.push_back({i, j});
          if (c < -1e-4) touching.push_back({i, j});  // clearly overlapping
        }
      }
      INFO("d = " << d << ", trial " << trial);
      CHECK(r.min_separation == Approx(best_s).epsilon(1e-12));
      if (best_c > 0) CHECK(r.min_clearance == Approx(best_c).margin(2e-6));  // GJK for cylinders/boxes
      if (best_c <= 0) CHECK(r.min_clearance <= 1e-6);
      if (best_c > 1e-4) CHECK(r.nearest_surface == pair_c);
      CHECK(r.below_gamma == below);
      for (const RobotPair& t : touching) {
        CHECK(std::any_of(r.contacts.begin(), r.contacts.end(), [&](const auto& c) { return c.first == t; }));
      }
    }
  }
}

TEST_CASE("a big and a small robot: the nearest pair by surface is not the nearest by centre",
          "[clearance]") {
  Scenario sc;
  sc.dimension = 3;
  sc.collision = {0.1, 0.1};
  for (const auto& [name, radius] : std::vector<std::pair<std::string, double>>{{"big", 2.0}, {"a", 0.1}, {"b", 0.1}}) {
    RobotSpec r;
    r.name = name;
    r.radius = radius;
    sc.robots.push_back(r);
  }
  // a-b are 1 m apart centre to centre (clearance 0.8); big-a 2.5 m (clearance 0.4).
  const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(2.5, 0, 0), Vec3(3.5, 0, 0)};
  ClearanceMonitor mon(sc, p);
  for (int tick = 0; tick < 2; ++tick) {  // first tick and a tick with hints
    const auto r = mon.measure(p);
    CHECK(r.nearest == RobotPair{1, 2});
    CHECK(r.min_separation == Approx(1.0));
    CHECK(r.nearest_surface == RobotPair{0, 1});
    CHECK(r.min_clearance == Approx(0.4).margin(1e-9));
  }
}
