// The differential-drive plant (physics/unicycle.hpp) in a real Bullet world: exact arcs and
// straight lines with an ideal drive, skids beyond the wheels' friction, end to end in a run.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "bfsim/physics/dynamics.hpp"
#include "bfsim/physics/world.hpp"
#include "bfsim/sim/simulate.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One unicycle follower at the origin heading `deg`, a far leader, d = 2; an ideal drive.
Scenario one_unicycle(double heading_deg, const std::string& friction = ".inf") {
  const std::string yaml = R"(name: uni
dimension: 2
duration: 1
controller: {law: finite_time, a: 1, b: 1, h: 1, T: 1, tick: 0.01}
collision: {gamma: 0.1, radius: 0.1}
physics: {step: 0.001, motor_tau: 0.001, max_force: 1.0e9}
graph: complete
robots:
  - {name: L1, role: leader, start: [50, 50]}
  - {name: L2, role: leader, start: [60, 50]}
  - {name: F1, role: follower, start: [0, 0], target: [55, 40], heading: )" +
                           std::to_string(heading_deg) +
                           R"(, dynamics: {kind: unicycle, offset: 0.05, friction: )" + friction + R"(}}
)";
  return parse_scenario(yaml, "uni.yaml", {});
}

struct Rig {
  Scenario sc;
  World world;
  unicycle::Params p;
  MotorSpec motor;
  unicycle::DriveState st;
  explicit Rig(Scenario s) : sc(std::move(s)), world(sc), p(make_unicycle(sc, 2)), motor(make_motor(sc, 2)) {
    st.theta = world.yaw(2);
  }
  void step(const unicycle::Wheels& target, double dt, unicycle::DriveOutput* out = nullptr) {
    const unicycle::DriveOutput o = unicycle::drive(p, motor, target, st, dt);
    std::vector<Vec3> force(3, Vec3::Zero());
    force[2] = o.force_W;
    world.set_yaw_rate(2, o.w);
    world.step(force, dt);
    st = {world.velocity(2), world.yaw(2), world.yaw_rate(2)};
    if (out) *out = o;
  }
  Vec3 axle() const { return world.position(2) - p.offset * Vec3(std::cos(st.theta), std::sin(st.theta), 0); }
};

}  // namespace

TEST_CASE("an ideal unicycle drive holding (v, w) puts the axle on the closed-form arc to 1e-9 m", "[unicycle][physics]") {
  Rig rig(one_unicycle(30));
  const double dt = 0.001, v = 0.8, w = 1.3, theta0 = 30 * std::numbers::pi / 180;
  CHECK(rig.st.theta == Approx(theta0).epsilon(1e-15));
  const Vec3 a0 = rig.axle();
  double worst = 0;
  for (int k = 1; k <= 2000; ++k) {
    rig.step({v, w}, dt);
    const double t = k * dt;
    const Vec3 arc = a0 + (v / w) * Vec3(std::sin(theta0 + w * t) - std::sin(theta0),
                                         -std::cos(theta0 + w * t) + std::cos(theta0), 0);
    worst = std::max(worst, (rig.axle() - arc).norm());
    CHECK(std::remainder(rig.st.theta - (theta0 + w * t), 2 * std::numbers::pi) == Approx(0).margin(1e-9));
  }
  CHECK(worst < 1e-9);
  // It went round most of a circle of radius v / w: a real arc, not a point.
  CHECK((rig.axle() - a0).norm() > 0.5);
}

TEST_CASE("a constant single-integrator command moves the controlled point on a straight line at that velocity", "[unicycle][physics]") {
  Rig rig(one_unicycle(-120));
  const double dt = 0.001;
  const Vec3 u(0.4, 0.3, 0), p0 = rig.world.position(2);
  double worst = 0;
  for (int k = 1; k <= 3000; ++k) {
    rig.step(unicycle::map_si(rig.p, u, rig.st.theta, dt), dt);
    worst = std::max(worst, (rig.world.position(2) - (p0 + u * (k * dt))).norm());
  }
  CHECK(worst < 1e-9);
  // The robot turned from -120 deg to face its way (atan2(0.3, 0.4) = 36.9 deg).
  CHECK(rig.st.theta == Approx(std::atan2(0.3, 0.4)).margin(1e-3));
  // The exact map tends to Robotarium's as dt -> 0.
  const unicycle::Wheels a = unicycle::map_si(rig.p, u, 0.2, 1e-7), b = unicycle::map_si_continuous(0.05, u, 0.2);
  CHECK(a.v == Approx(b.v).epsilon(1e-6));
  CHECK(a.w == Approx(b.w).epsilon(1e-6));
}

TEST_CASE("a turn beyond the wheels' friction skids; one within it does not", "[unicycle][physics]") {
  // Driving at 1 m/s and turning at w, reached over 0.2 s: the sideways force is m (v w + l w'),
  // at most 5 + 1.25 N for w = 5 and 12 + 3 N for w = 12; friction holds mu m g = 7.848 N.
  for (const double w : {5.0, 12.0}) {
    Rig rig(one_unicycle(0, "0.8"));
    const double dt = 0.001;
    for (int k = 0; k < 200; ++k) rig.step({1.0, 0.0}, dt);  // up to speed, straight
    bool skidded = false;
    double slip = 0;
    for (int k = 0; k < 400; ++k) {
      unicycle::DriveOutput o;
      rig.step({1.0, w * std::min(1.0, (k + 1) * dt / 0.2)}, dt, &o);
      skidded = skidded || o.skidding;
      slip = std::max(slip, std::abs(o.slip));
    }
    INFO("w = " << w);
    if (w * 1.0 + 0.05 * w / 0.2 < 0.8 * unicycle::kGravity) {
      CHECK_FALSE(skidded);
      CHECK(slip < 1e-12);
    } else {
      CHECK(skidded);
      CHECK(slip > 1e-3);  // the axle slid sideways
    }
  }
}

TEST_CASE("a unicycle team in a run: skid events counted, yaw in the State, byte-identical reruns", "[unicycle][sim]") {
  const std::string paper = test::read_text(test::source_path("scenarios/paper_unicycle.yaml"));
  const Model m = make_model(parse_scenario(paper, "p.yaml", {{"duration=5"}}));
  REQUIRE(m.turning.size() == 2);
  State s(m);
  const Summary a = simulate(m, s);
  CHECK(a.status == RunStatus::completed);
  CHECK(std::abs(s.yaw[2] - std::atan2(-2.0, 2.5)) > 0.01);  // it turned
  // Slippery floor: the same start skids.
  const Model slippery = make_model(parse_scenario(paper, "p.yaml", {{"duration=5"}, {"robots.F1.dynamics.friction=0.01"},
                                                                    {"robots.F2.dynamics.friction=0.01"}}));
  const Summary b = simulate(slippery);
  CHECK(b.skids > 0);
  CHECK(a.skids < b.skids);
  State s2(m);
  (void)simulate(m, s2);
  CHECK(s2.p_W == s.p_W);
  CHECK(s2.yaw == s.yaw);
}

TEST_CASE("bad unicycle input is one located error", "[unicycle][scenario]") {
  const std::string paper = test::read_text(test::source_path("scenarios/paper_unicycle.yaml"));
  auto refused = [&](const std::string& text, const std::string& needle) {
    const std::string e = test::error_of(text, "bad.yaml");  // one located line
    CHECK_THAT(e, Catch::Contains(needle));
    CHECK_THAT(e, Catch::StartsWith("bad.yaml:"));
  };
  refused(test::edit(paper, "offset: 0.05", "offset: 0"), "robots.F1.dynamics.offset");
  refused(test::edit(paper, "offset: 0.05", "offset: -1"), "robots.F1.dynamics.offset");
  refused(test::edit(paper, "friction: 0.8", "friction: nan"), "robots.F1.dynamics.friction");
  const std::string flat = R"(name: d3
dimension: 3
duration: 1
controller: {law: finite_time, a: 1, b: 1, h: 1, T: 1, tick: 0.01}
collision: {gamma: 0.1, radius: 0.1}
graph: complete
robots:
  - {name: L1, role: leader, start: [0, 0, 0]}
  - {name: L2, role: leader, start: [1, 0, 0]}
  - {name: L3, role: leader, start: [0, 1, 0]}
  - {name: F1, role: follower, start: [2, 2, 1], target: [0.3, 0.3, 1], dynamics: {kind: unicycle}}
)";
  refused(flat, "robots.F1.dynamics.kind: a unicycle drives in the plane");
  refused(test::edit(paper, "{kind: unicycle, offset: 0.05", "{kind: omni, offset: 0.05"), "robots.F1.dynamics.offset");
}
