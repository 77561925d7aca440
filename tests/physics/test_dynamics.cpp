// Follower dynamics (physics/dynamics.hpp): the plant seam. `omni` is today's robot: the same
// command and the same force as the omnidirectional velocity motor, bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "bfsim/physics/dynamics.hpp"
#include "bfsim/sim/simulate.hpp"
#include "support.hpp"

using namespace bfsim;

TEST_CASE("the omni plant commands S u capped at max_speed and drives with the velocity motor", "[dynamics]") {
  Plant p;
  p.S = Vec3(2, 0.5, 1);
  p.max_speed = std::numeric_limits<double>::infinity();
  const MotorSpec motor{2.0, 0.02, 50.0};
  const Vec3 u(0.3, -0.4, 0);
  CHECK(plant_command(p, u, {}) == Vec3(0.6, -0.2, 0));
  p.max_speed = 0.5;  // |S u| = 0.632 > 0.5: scaled onto the cap, same direction
  const Vec3 v = plant_command(p, u, {});
  CHECK(v.norm() == Approx(0.5).epsilon(1e-15));
  CHECK((v.normalized() - Vec3(0.6, -0.2, 0).normalized()).norm() < 1e-15);
  const PlantState st{Vec3(0.1, 0, 0), 0.7};
  const MotorOutput a = plant_drive(motor, v, st);
  const MotorOutput b = motor_force(motor, v, st.v_W);
  CHECK(a.force_W == b.force_W);
  CHECK(a.saturated == b.saturated);
}

TEST_CASE("dynamics: {kind: omni} is the default robot; an unknown kind is a located error", "[dynamics][scenario]") {
  const std::string paper = test::read_text(test::source_path("scenarios/paper_square.yaml"));
  const std::string with = test::edit(paper, "target: [1, -4], S: [1, 1]}", "target: [1, -4], S: [1, 1], dynamics: {kind: omni}}");
  const Scenario a = parse_scenario(paper, "a.yaml", {});
  const Scenario b = parse_scenario(with, "b.yaml", {});
  CHECK(b.robots[2].dynamics == DynamicsKind::omni);
  CHECK(scenario_yaml(a) == scenario_yaml(b));  // the default is not written
  const Model ma = make_model(parse_scenario(paper, "a.yaml", {{"duration=2"}}));
  const Model mb = make_model(parse_scenario(with, "b.yaml", {{"duration=2"}}));
  State sa(ma), sb(mb);
  for (int k = 0; k < 400; ++k) {
    step(ma, sa);
    step(mb, sb);
  }
  CHECK(sa.p_W == sb.p_W);
  CHECK(sa.v_W == sb.v_W);
  try {
    (void)parse_scenario(test::edit(paper, "S: [1, 1]}", "S: [1, 1], dynamics: {kind: warp}}"), "c.yaml", {});
    FAIL("accepted dynamics kind warp");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "c.yaml:24:97: robots.F1.dynamics.kind: unknown dynamics kind 'warp'; expected one of: omni, unicycle");
  }
}

TEST_CASE("a State holds each robot's yaw: the heading's angle in d = 2, constant for omni robots", "[dynamics][state]") {
  const std::string paper = test::read_text(test::source_path("scenarios/paper_square.yaml"));
  const Model m = make_model(parse_scenario(test::edit(paper, "S: [2, 2]}", "S: [2, 2], heading: 90}"), "h.yaml", {{"duration=1"}}));
  State s(m);
  REQUIRE(s.yaw.size() == 4);
  CHECK(s.yaw[0] == 0.0);
  CHECK(s.yaw[3] == Approx(std::numbers::pi / 2).epsilon(1e-15));
  for (int k = 0; k < 200; ++k) step(m, s);
  CHECK(s.yaw[3] == Approx(std::numbers::pi / 2).epsilon(1e-15));
  const State copy = s;
  CHECK(copy.yaw == s.yaw);
}
