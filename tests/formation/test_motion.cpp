// Leader paths, g*(t) and the moving target p*(t) = -B_ff^-1 B_fl p_l(t) (formation/motion.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "bfsim/formation/formation.hpp"
#include "bfsim/formation/motion.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

// One follower F below two leaders; F's target (1, -1) is where the lines from L1 along
// (1, -1) and from L2 along (-1, -1) meet.
const std::string kTriangle = R"(name: tri
dimension: 2
duration: 10
controller: {law: finite_time, a: 1, b: 1, h: 2, T: 8, tick: 0.01}
collision: {gamma: 0.1, radius: 0.1}
graph: complete
robots:
  - {name: L1, role: leader, start: [0, 0]}
  - {name: L2, role: leader, start: [2, 0], motion: {velocity: [0.5, 0]}}
  - {name: F, role: follower, start: [1, -2], target: [1, -1]}
)";

Scenario hexagon(const std::string& maneuver) {
  std::string y = test::read_text(test::source_path("scenarios/scale_rotate.yaml"));
  y = test::edit(y, "maneuver: {scale_rate: -0.015, rotate_deg_s: 3, from: 10, until: 40}", maneuver);
  return parse_scenario(y, "hex.yaml");
}

}  // namespace

TEST_CASE("Leader paths: constant velocity and waypoints (linear and C1 cubic) and circles") {
  Scenario sc = parse_scenario(kTriangle, "t.yaml");
  CHECK(sc.leaders_move());
  CHECK(sc.body_of(1) == BodyKind::kinematic);  // a moving leader is kinematic by default
  CHECK(sc.body_of(0) == BodyKind::static_body);
  CHECK((leader_position(sc, 1, 3.0) - Vec3(3.5, 0, 0)).norm() < 1e-15);
  CHECK(leader_position(sc, 0, 3.0) == Vec3(0, 0, 0));

  LeaderMotion& mo = sc.robots[1].motion;
  mo = {};
  mo.kind = MotionKind::waypoints;
  mo.waypoints = {{1, {2, 0, 0}}, {3, {4, 2, 0}}, {7, {4, 6, 0}}};
  CHECK(leader_position(sc, 1, 0.5) == Vec3(2, 0, 0));   // held before the first waypoint
  CHECK((leader_position(sc, 1, 2.0) - Vec3(3, 1, 0)).norm() < 1e-15);  // halfway, linear
  CHECK(leader_position(sc, 1, 9.0) == Vec3(4, 6, 0));   // held after the last
  mo.smooth = true;
  for (const Waypoint& w : mo.waypoints) CHECK((leader_position(sc, 1, w.t) - w.p_W).norm() < 1e-12);
  // C1: the velocity is continuous at the interior waypoint and zero where the path starts/stops.
  auto vel = [&](double t, double h) { return Vec3((leader_position(sc, 1, t + h) - leader_position(sc, 1, t - h)) / (2 * h)); };
  const double h = 1e-6;
  const Vec3 before = (leader_position(sc, 1, 3.0) - leader_position(sc, 1, 3.0 - h)) / h;
  const Vec3 after = (leader_position(sc, 1, 3.0 + h) - leader_position(sc, 1, 3.0)) / h;
  CHECK((before - after).norm() < 1e-4);
  CHECK((after - Vec3(2.0 / 6, 6.0 / 6, 0)).norm() < 1e-4);  // central difference (p2 - p0) / (t2 - t0)
  CHECK(vel(1.0 + 1e-3, 1e-4).norm() < 2e-2);  // starts from rest
  mo.smooth = false;
  const Vec3 kink_before = (leader_position(sc, 1, 3.0) - leader_position(sc, 1, 3.0 - h)) / h;
  const Vec3 kink_after = (leader_position(sc, 1, 3.0 + h) - leader_position(sc, 1, 3.0)) / h;
  CHECK((kink_before - kink_after).norm() > 0.5);  // piecewise linear: a corner

  mo = {};
  mo.kind = MotionKind::circle;
  mo.centre_W = Vec3(2, 1, 0);
  mo.radius = 1;
  mo.period = -8;  // clockwise, from the start (2, 0) = the circle's bottom
  CHECK((leader_position(sc, 1, 0) - Vec3(2, 0, 0)).norm() < 1e-15);
  CHECK((leader_position(sc, 1, 2) - Vec3(1, 1, 0)).norm() < 1e-12);  // a quarter turn clockwise
  CHECK((leader_position(sc, 1, 8) - Vec3(2, 0, 0)).norm() < 1e-12);
}

TEST_CASE("p*(t) of a moving leader against the hand-solved intersection of two bearing lines") {
  const Scenario sc = parse_scenario(kTriangle, "t.yaml");
  const Formation f = build_formation(sc);
  const MovingTargets targets(sc, f);
  std::vector<Vec3> p;
  for (double t : {0.0, 1.0, 4.0, 9.5}) {
    targets.targets_at(sc, t, p);
    // L1 + s (1, -1) = L2(t) + s (-1, -1) with L2(t) = (2 + t/2, 0): s = 1 + t/4.
    const double s = 1 + t / 4;
    CHECK((p[2] - Vec3(s, -s, 0)).norm() < 1e-12);
    CHECK((p[1] - Vec3(2 + 0.5 * t, 0, 0)).norm() < 1e-15);
    CHECK(p[0] == Vec3(0, 0, 0));
  }
  CHECK_FALSE(g_star_rotates(sc));
  CHECK(g_star_rotation(sc, 3) == Mat3::Identity());
}

TEST_CASE("A maneuver moves p*(t) by the similarity transform about the leaders' centroid") {
  const Scenario sc = hexagon("maneuver: {translate: [0.3, -0.1], scale_rate: -0.01, rotate_deg_s: 6, from: 2, until: 12}");
  const Formation f = build_formation(sc);
  const MovingTargets targets(sc, f);
  Vec3 c0 = Vec3::Zero();
  for (int l : f.leaders) c0 += f.p_star_W[l] / static_cast<double>(f.leaders.size());
  std::vector<Vec3> p;
  for (double t : {0.0, 1.0, 5.0, 12.0, 20.0}) {
    const double tau = std::clamp(t - 2, 0.0, 10.0);
    const double angle = 6 * std::numbers::pi / 180 * tau;
    Mat3 R = Mat3::Identity();
    R.topLeftCorner<2, 2>() << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    CHECK((g_star_rotation(sc, t) - R).norm() < 1e-15);
    targets.targets_at(sc, t, p);
    for (int i = 0; i < f.n; ++i) {
      const Vec3 expected = c0 + Vec3(0.3, -0.1, 0) * tau + (1 - 0.01 * tau) * (R * (f.p_star_W[i] - c0));
      CHECK((p[i] - expected).norm() < 1e-9);
    }
    // The targets' bearings are g*(t) = R g*(0).
    for (int k = 0; k < f.m; ++k) {
      const auto g = Bearing::between(p[f.edges[k].i], p[f.edges[k].j]);
      REQUIRE(g);
      CHECK((g->g() - R * f.g_star[k].g()).norm() < 1e-9);
    }
  }
  // lambda_min(B_ff(t)) is invariant under the rotation: check finds no singular time.
  const MotionUniqueness u = motion_uniqueness(sc, f, 11);
  CHECK_FALSE(u.singular);
  CHECK(u.lambda_min_Bff_min == Approx(f.uniqueness.lambda_min_Bff).epsilon(1e-9));
}
