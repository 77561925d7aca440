// The leader-motion table (src/scenario/motion_kinds.hpp) and its ellipse entry: every kind has
// its entry, the ellipse's positions against the closed form, its located refusals, its round
// trip through scenario_yaml.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "bfsim/core/error.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "scenario/motion_kinds.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

// L1 on the ellipse about (1, 2) with semi-axes 3 (x) and 1.5 (y), starting at cos = 0.6,
// sin = 0.8 of its parameter: (1 + 3 * 0.6, 2 + 1.5 * 0.8) = (2.8, 3.2); L2 still.
const std::string kEllipse = R"(name: ell
dimension: 2
duration: 10
controller: {law: finite_time, a: 1, b: 1, h: 2, T: 8, tick: 0.01}
collision: {gamma: 0.1, radius: 0.1}
graph: complete
robots:
  - {name: L1, role: leader, start: [2.8, 3.2], motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.5], period: 12}}}
  - {name: L2, role: leader, start: [8, 0]}
  - {name: F, role: follower, start: [5, -2], target: [5, -1]}
)";

std::string refusal(const std::string& yaml) { return test::error_of(yaml, "e.yaml"); }

}  // namespace

TEST_CASE("every motion kind has its table entry, in kMotionKinds' order, with distinct names", "[scenario][motion]") {
  const auto all = motion_kinds::all();
  REQUIRE(all.size() == std::size(kMotionKinds));
  std::set<std::string> names;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const motion_kinds::MotionSchema& s = *all[k];
    CHECK(s.kind == kMotionKinds[k]);
    CHECK(&motion_kinds::of(s.kind) == &s);
    CHECK((s.read && s.write && s.validate && s.position));
    CHECK(names.insert(s.name).second);
    if (s.extra) CHECK(names.insert(s.extra).second);
  }
  CHECK(motion_kinds::names() == "velocity, waypoints, circle or ellipse");
  CHECK_THROWS_AS(motion_kinds::of(MotionKind::none), std::logic_error);
}

TEST_CASE("ellipse: the leader's position is the closed form, counter-clockwise and clockwise", "[scenario][motion]") {
  Scenario sc = parse_scenario(kEllipse, "e.yaml");
  const RobotSpec& l1 = sc.robots[0];
  REQUIRE(l1.motion.kind == MotionKind::ellipse);
  CHECK(l1.motion.centre_W == Vec3(1, 2, 0));
  CHECK(l1.motion.semi_axes[0] == 3);
  CHECK(l1.motion.semi_axes[1] == 1.5);
  CHECK(l1.motion.period == 12);
  CHECK(sc.body_of(0) == BodyKind::kinematic);
  const double phi0 = std::atan2(0.8, 0.6);
  auto closed = [&](double t, double period) {
    const double ph = phi0 + 2 * std::numbers::pi * t / period;
    return Vec3(1 + 3 * std::cos(ph), 2 + 1.5 * std::sin(ph), 0);
  };
  for (const double t : {0.0, 0.37, 3.0, 5.5, 11.99, 40.25}) {
    CHECK((l1.motion.position(l1.start_W, t) - closed(t, 12)).norm() < 1e-12);
  }
  // A quarter turn counter-clockwise: (cos, sin) (0.6, 0.8) -> (-0.8, 0.6); half: (-0.6, -0.8).
  CHECK((l1.motion.position(l1.start_W, 3) - Vec3(1 - 3 * 0.8, 2 + 1.5 * 0.6, 0)).norm() < 1e-12);
  CHECK((l1.motion.position(l1.start_W, 6) - Vec3(1 - 3 * 0.6, 2 - 1.5 * 0.8, 0)).norm() < 1e-12);
  CHECK((l1.motion.position(l1.start_W, 12) - l1.start_W).norm() < 1e-12);
  // period < 0: clockwise, a quarter turn to (0.8, -0.6).
  sc.robots[0].motion.period = -12;
  for (const double t : {0.0, 1.0, 4.5, 9.0}) {
    CHECK((l1.motion.position(l1.start_W, t) - closed(t, -12)).norm() < 1e-12);
  }
  CHECK((l1.motion.position(l1.start_W, 3) - Vec3(1 + 3 * 0.8, 2 - 1.5 * 0.6, 0)).norm() < 1e-12);

  // 3-D: in the plane z = the centre's z = the start's.
  std::string y3 = test::edit(kEllipse, "dimension: 2", "dimension: 3");
  y3 = test::edit(y3, "start: [2.8, 3.2], motion: {ellipse: {centre: [1, 2]",
                  "start: [2.8, 3.2, 0.7], motion: {ellipse: {centre: [1, 2, 0.7]");
  y3 = test::edit(y3, "start: [8, 0]}", "start: [8, 0, 0]}");
  y3 = test::edit(y3, "start: [5, -2], target: [5, -1]}", "start: [5, -2, 0], target: [5, -1, 1]}");
  const Scenario s3 = parse_scenario(y3, "e3.yaml");
  const RobotSpec& r3 = s3.robots[0];
  for (const double t : {0.0, 2.5, 7.0}) {
    const Vec3 p = closed(t, 12);
    CHECK((r3.motion.position(r3.start_W, t) - Vec3(p.x(), p.y(), 0.7)).norm() < 1e-12);
  }
}

TEST_CASE("ellipse: a start off the ellipse and each bad field are located refusals", "[scenario][motion]") {
  const std::string ell = "motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.5], period: 12}}";
  struct Case {
    std::string to, expected;
  };
  const std::vector<Case> cases = {
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.6], period: 12}}",
       "e.yaml:8:95: robots.L1.motion.ellipse.semi_axes: the leader starts on its ellipse: ((x - cx)/a)^2 + "
       "((y - cy)/b)^2 is 0.9225 at the start, not 1"},
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [3, 0], period: 12}}",
       "e.yaml:8:99: robots.L1.motion.ellipse.semi_axes[1]: must be > 0, got 0"},
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [-3, 1.5], period: 12}}",
       "e.yaml:8:96: robots.L1.motion.ellipse.semi_axes[0]: must be > 0, got -3"},
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.5], period: 0}}",
       "e.yaml:8:113: robots.L1.motion.ellipse.period: must be non-zero"},
      {"motion: {ellipse: {centre: [1, 2e7], semi_axes: [3, 1.5], period: 12}}",
       "e.yaml:8:80: robots.L1.motion.ellipse.centre[1]: must be within +-1000000"},
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [3], period: 12}}",
       "e.yaml:8:95: robots.L1.motion.ellipse.semi_axes: expected [a, b]"},
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.5]}}",
       "e.yaml:8:67: robots.L1.motion.ellipse.period: required field is missing"},
      {"motion: {ellipse: {centre: [1, 2], semi_axis: [3, 1.5], period: 12}}",
       "e.yaml:8:84: robots.L1.motion.ellipse.semi_axis: unknown field (did you mean 'semi_axes'?)"},
      {"motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.5], period: 12}, circle: {}}",
       "e.yaml:8:57: robots.L1.motion: give exactly one of velocity, waypoints, circle or ellipse"},
  };
  for (const Case& c : cases) {
    INFO(c.to);
    CHECK(refusal(test::edit(kEllipse, ell, c.to)).rfind(c.expected, 0) == 0);
  }
  // 3-D: the centre out of the start's plane.
  std::string y3 = test::edit(kEllipse, "dimension: 2", "dimension: 3");
  y3 = test::edit(y3, "start: [2.8, 3.2], motion: {ellipse: {centre: [1, 2]",
                  "start: [2.8, 3.2, 0.7], motion: {ellipse: {centre: [1, 2, 0.5]");
  y3 = test::edit(y3, "start: [8, 0]}", "start: [8, 0, 0]}");
  y3 = test::edit(y3, "start: [5, -2], target: [5, -1]}", "start: [5, -2, 0], target: [5, -1, 1]}");
  CHECK(refusal(y3).rfind("e.yaml:8:81: robots.L1.motion.ellipse.centre: the ellipse lies in the plane z = start z", 0) == 0);
  // The tolerance: 1e-9 (1 + max(a, b) + |start|) / min(a, b) in normalised radius, here
  // 1e-9 (1 + 3 + 4.27) / 1.5 = 5.5e-9: a start 1e-10 m off is on it, 1e-6 m off is not.
  CHECK(refusal(test::edit(kEllipse, "start: [2.8, 3.2]", "start: [2.8, 3.2000000001]")) == "(accepted)");
  CHECK(refusal(test::edit(kEllipse, "start: [2.8, 3.2]", "start: [2.8, 3.200001]")).find("starts on its ellipse") !=
        std::string::npos);
}

TEST_CASE("ellipse: scenario_yaml writes it and reads it back to the same doubles", "[scenario][motion]") {
  const Scenario a = parse_scenario(kEllipse, "e.yaml");
  const std::string text = scenario_yaml(a);
  CHECK(text.find("motion: {ellipse: {centre: [1, 2], semi_axes: [3, 1.5], period: 12}}") != std::string::npos);
  const Scenario b = parse_scenario(text, "back.yaml");
  const LeaderMotion& m = b.robots[0].motion;
  CHECK(m.kind == MotionKind::ellipse);
  CHECK(m.centre_W == a.robots[0].motion.centre_W);
  CHECK(m.semi_axes == a.robots[0].motion.semi_axes);
  CHECK(m.period == 12);
  CHECK(scenario_yaml(b) == text);
  // A clockwise ellipse with non-round numbers: 17 digits, the same doubles back.
  Scenario c = a;
  c.robots[0].motion.period = -0.1 - 0.2;
  c.robots[0].motion.semi_axes = {3.0000000000000004, 1.5};
  const Scenario d = parse_scenario(scenario_yaml(c), "c.yaml");
  CHECK(d.robots[0].motion.period == c.robots[0].motion.period);
  CHECK(d.robots[0].motion.semi_axes == c.robots[0].motion.semi_axes);
}
