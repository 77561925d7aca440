// Bullet world: bodies obey the applied force exactly, stay in the plane for d = 2, leaders do
// not move, and robots collide instead of passing through each other.
#include <catch2/catch.hpp>

#include "bfsim/physics/world.hpp"

using namespace bfsim;

namespace {
Scenario two(int d) {
  Scenario sc;
  sc.dimension = d;
  sc.collision = {0.5, 0.2};
  RobotSpec l, f;
  l.name = "L";
  l.role = Role::leader;
  l.start_W = l.target_W = Vec3(0, 0, 0);
  f.name = "F";
  f.role = Role::follower;
  f.start_W = Vec3(3, 0, 0);
  f.mass = 2.0;
  sc.robots = {l, f};
  return sc;
}
}  // namespace

TEST_CASE("a free follower integrates F = m a with semi-implicit Euler", "[world]") {
  World w(two(3));
  const double dt = 0.005;
  const Vec3 F(1.0, -2.0, 0.5);
  for (int k = 0; k < 100; ++k) w.step({Vec3::Zero(), F}, dt);
  const Vec3 a = F / 2.0;
  CHECK((w.velocity(1) - a * dt * 100).norm() < 1e-12);
  // x_N = x_0 + a dt^2 N (N + 1) / 2
  CHECK((w.position(1) - (Vec3(3, 0, 0) + a * dt * dt * 100 * 101 / 2)).norm() < 1e-12);
}

TEST_CASE("d = 2 bodies stay in the plane; leaders never move", "[world]") {
  World w(two(2));
  for (int k = 0; k < 200; ++k) w.step({Vec3(5, 5, 5), Vec3(0.3, 0.4, 7.0)}, 0.005);
  CHECK(w.position(1).z() == 0.0);
  CHECK(w.velocity(1).z() == 0.0);
  CHECK(w.position(0) == Vec3(0, 0, 0));
  CHECK(w.velocity(0) == Vec3(0, 0, 0));
}

TEST_CASE("a follower driven into a leader is stopped by the contact", "[world]") {
  for (int d : {2, 3}) {
    World w(two(d));
    double min_sep = 1e9;
    for (int k = 0; k < 600; ++k) {
      w.step({Vec3::Zero(), Vec3(-20, 0, 0)}, 0.005);  // pushes F toward L at (0,0)
      min_sep = std::min(min_sep, (w.position(1) - w.position(0)).norm());
    }
    INFO("d = " << d);
    CHECK(w.position(0) == Vec3(0, 0, 0));  // the static leader does not yield
    CHECK(min_sep > 0.4 - 0.02);            // bodies of radius 0.2: penetration stays small
    CHECK(min_sep < 0.4 + 0.01);            // and it did reach the leader
    CHECK(w.position(1).x() > 0);           // it did not pass through
  }
}
