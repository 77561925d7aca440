// Robot classes and colours, and the round trip of every heterogeneous-body field through
// scenario_yaml() (written only when set).
#include <catch2/catch.hpp>

#include "bfsim/scenario/classes.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

using test::error_of;

// 3-D: two leaders, four followers.
std::string team(const std::string& f2, const std::string& f3, const std::string& f4) {
  return "name: c\ndimension: 3\nduration: 2\n"
         "controller: {law: finite_time, a: 1, b: 3, h: 4, T: 1, tick: 0.01}\n"
         "collision: {gamma: 0.1, radius: 0.2}\ngraph: complete\nrobots:\n"
         "  - {name: L1, role: leader, start: [0, 0, 0]}\n"
         "  - {name: L2, role: leader, start: [4, 0, 0], color: '#ff7f0e'}\n"
         "  - {name: F1, role: follower, start: [0, 3, 0], target: [0, 4, 0]}\n"
         "  - {name: F2, role: follower, start: [2, 3, 0], target: [2, 4, 0]" + f2 + "}\n"
         "  - {name: F3, role: follower, start: [4, 3, 0], target: [4, 4, 0]" + f3 + "}\n"
         "  - {name: F4, role: follower, start: [6, 3, 0], target: [6, 4, 0]" + f4 + "}\n";
}

}  // namespace

TEST_CASE("robots with the same body and colour form one class", "[classes]") {
  const std::string quad = test::source_path("assets/meshes/quadrotor.obj");
  const Scenario sc = parse_scenario(
      team(", color: [1, 0.4980392156862745, 0.054901960784313725]", ", shape: mesh, mesh: " + quad + ", color: '#2ca02c'",
           ", shape: mesh, mesh: " + quad + ", color: '#2CA02C'"),
      "s.yaml");
  const RobotClasses rc = robot_classes(sc);
  // L1 (sphere r 0.2, blue) | L2, F1, F2 (sphere r 0.2, orange: L2's own colour equals the
  // followers' default, and F2's list is #ff7f0e exactly) | F3, F4 (the quadrotor, green).
  REQUIRE(rc.classes.size() == 3);
  CHECK(rc.class_of == std::vector<int>{0, 1, 1, 1, 2, 2});
  CHECK(rc.classes[0].members == std::vector<int>{0});
  CHECK(rc.classes[1].members == std::vector<int>{1, 2, 3});
  CHECK(rc.classes[2].members == std::vector<int>{4, 5});
  CHECK(rc.classes[0].color == kLeaderColor);
  CHECK(rc.classes[1].color == kFollowerColor);
  CHECK(rc.classes[2].color.isApprox(Vec3(0x2c, 0xa0, 0x2c) / 255.0, 1e-15));
  CHECK(rc.classes[0].shape == Shape::sphere);
  CHECK(rc.classes[0].dims == Vec3(0.2, 0, 0));
  CHECK(rc.classes[2].shape == Shape::mesh);
  CHECK(rc.classes[2].mesh == quad);
  CHECK(rc.classes[0].label == "sphere r=0.2 #1f77b4");
  CHECK(rc.classes[2].label == "mesh quadrotor.obj #2ca02c");
  CHECK(color_of(sc, 0) == kLeaderColor);
  CHECK(color_of(sc, 4) == rc.classes[2].color);
}

TEST_CASE("a different size or colour is a different class", "[classes]") {
  const Scenario sc = parse_scenario(team(", radius: 0.3", ", color: '#000000'", ", shape: box, size: [0.4, 0.4, 0.4]"), "s.yaml");
  const RobotClasses rc = robot_classes(sc);
  CHECK(rc.class_of == std::vector<int>{0, 1, 1, 2, 3, 4});
  CHECK(rc.classes[2].dims == Vec3(0.3, 0, 0));
  CHECK(rc.classes[4].shape == Shape::box);
  CHECK(rc.classes[4].label == "box 0.4x0.4x0.4 #ff7f0e");
}

TEST_CASE("bad colours are one located line", "[classes]") {
  const std::string b = test::kBase;
  auto f1 = [&](const std::string& extra) { return test::edit(b, "target: [0, -4]}", "target: [0, -4], " + extra + "}"); };
  CHECK_THAT(error_of(f1("color: blue")), Catch::StartsWith("s.yaml:18:") &&
                                               Catch::Contains("robots.F1.color: expected a colour '#rrggbb' or [r, g, b]") &&
                                               Catch::Contains("got 'blue'"));
  CHECK_THAT(error_of(f1("color: '#12345g'")), Catch::Contains("robots.F1.color: expected a colour"));
  CHECK_THAT(error_of(f1("color: '#1234'")), Catch::Contains("robots.F1.color: expected a colour"));
  CHECK_THAT(error_of(f1("color: [1, 0]")), Catch::Contains("robots.F1.color: expected a colour") && Catch::Contains("2 entries"));
  CHECK_THAT(error_of(f1("color: [0, 1.5, 0]")), Catch::StartsWith("s.yaml:18:") &&
                                                     Catch::Contains("robots.F1.color[1]: colour entries must be within [0, 1], got 1.5"));
  CHECK_THAT(error_of(f1("color: [0, x, 0]")), Catch::Contains("robots.F1.color[1]: expected a number"));
  CHECK_THAT(error_of(f1("color: {r: 1}")), Catch::Contains("robots.F1.color: expected a colour"));
}

TEST_CASE("bad per-robot motor limits are one located line", "[classes]") {
  const std::string b = test::kBase;
  auto f1 = [&](const std::string& extra) { return test::edit(b, "target: [0, -4]}", "target: [0, -4], " + extra + "}"); };
  CHECK_THAT(error_of(f1("max_force: 0")), Catch::StartsWith("s.yaml:18:") && Catch::Contains("robots.F1.max_force: must be > 0"));
  CHECK_THAT(error_of(f1("max_force: -3")), Catch::Contains("robots.F1.max_force: must be > 0"));
  CHECK_THAT(error_of(f1("motor_tau: 0.001")),
             Catch::Contains("robots.F1.motor_tau: motor_tau 0.001 s is shorter than the physics step 0.005 s"));
  CHECK_THAT(error_of(f1("motor_tau: .nan")), Catch::Contains("robots.F1.motor_tau: must be a finite number"));
}

TEST_CASE("scenario_yaml round-trips every body field and writes none that is not set", "[classes][scenario]") {
  const std::string quad = test::source_path("assets/meshes/quadrotor_large.stl");
  const Scenario sc = parse_scenario(
      team(", color: [0.1, 0.2, 0.3], max_force: 3.5", ", shape: mesh, mesh: " + quad + ", color: '#2ca02c', motor_tau: 0.07",
           ", shape: box, size: [0.3, 0.2, 0.1], max_force: 1e-3, motor_tau: 0.01"),
      "s.yaml");
  const std::string text = scenario_yaml(sc);
  const Scenario back = parse_scenario(text, "back.yaml");
  REQUIRE(back.n() == sc.n());
  for (int i = 0; i < sc.n(); ++i) {
    INFO(sc.robots[i].name);
    const RobotSpec &a = sc.robots[i], &b = back.robots[i];
    CHECK(a.mesh == b.mesh);
    CHECK(a.color == b.color);
    CHECK(a.max_force == b.max_force);
    CHECK(a.motor_tau == b.motor_tau);
    CHECK(a.shape == b.shape);
    CHECK(a.size == b.size);
    CHECK(sc.max_force_of(i) == back.max_force_of(i));
    CHECK(sc.motor_tau_of(i) == back.motor_tau_of(i));
  }
  CHECK(scenario_yaml(back) == text);  // a fixed point
  CHECK(back.robots[3].color == Vec3(0.1, 0.2, 0.3));
  CHECK(back.robots[4].mesh == quad);
  CHECK(back.max_force_of(0) == 50);    // physics.max_force
  CHECK(back.max_force_of(3) == 3.5);
  CHECK(back.motor_tau_of(4) == 0.07);
  CHECK(back.motor_tau_of(0) == 0.02);  // physics.motor_tau
  CHECK(text.find("color: \"#2ca02c\"") != std::string::npos);  // 8-bit colours stay hex
  CHECK(text.find("color: \"#ff7f0e\"") != std::string::npos);

  // None of the new fields when none is given.
  const std::string plain = scenario_yaml(parse_scenario(test::kBase, "s.yaml"));
  for (const char* key : {"mesh", "color", "max_force: ", "motor_tau: "}) {
    INFO(key);
    const auto robots_at = plain.find("robots:");
    REQUIRE(robots_at != std::string::npos);
    CHECK(plain.find(key, robots_at) == std::string::npos);
  }
}
