// make_model(): per-robot motors. A robot's own max_force and motor_tau replace physics.* for it
// alone; the physics then accelerates each robot as its own motor says.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "bfsim/model/model.hpp"
#include "bfsim/sim/state.hpp"
#include "bfsim/sim/step.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

// Slow gains: every commanded speed stays below 1 m/s per axis, so a 50 N motor on 1 kg with
// tau = 20 ms (needing m v / tau < 50 N) never saturates, while a 0.2 N motor does.
const std::string kTeam =
    "name: motors\ndimension: 2\nduration: 2\n"
    "controller: {law: finite_time, a: 0.6, b: 0.3, h: 1, T: 10, tick: 0.01}\n"
    "collision: {gamma: 0.1, radius: 0.2}\ngraph: complete\n"
    "physics: {step: 0.005, max_force: 50, motor_tau: 0.02}\nrobots:\n"
    "  - {name: L1, role: leader, start: [0, 0]}\n"
    "  - {name: L2, role: leader, start: [6, 0]}\n"
    "  - {name: F1, role: follower, start: [0, 4], target: [1, 3], max_force: 0.2}\n"
    "  - {name: F2, role: follower, start: [3, 4], target: [3.3, 3]}\n"
    "  - {name: F3, role: follower, start: [6, 4], target: [5, 3], motor_tau: 0.2, mass: 2}\n";

}  // namespace

TEST_CASE("each robot's motor has its own max_force and motor_tau, the others physics.*", "[model][motor]") {
  const Model m = make_model(parse_scenario(kTeam, "motors.yaml"));
  REQUIRE(m.motors.size() == 5);
  CHECK(m.motors[2].max_force == 0.2);
  CHECK(m.motors[2].tau == 0.02);
  CHECK(m.motors[3].max_force == 50);
  CHECK(m.motors[3].tau == 0.02);
  CHECK(m.motors[4].max_force == 50);
  CHECK(m.motors[4].tau == 0.2);
  CHECK(m.motors[4].mass == 2);
}

TEST_CASE("a low max_force saturates and accelerates at F/m, a long motor_tau lags, others track", "[model][motor]") {
  const Model m = make_model(parse_scenario(kTeam, "motors.yaml"));
  State s(m);
  const double dt = m.scenario.physics.step;
  step(m, s);  // control tick at t = 0 (commands), then one physics step
  for (int i : {2, 3, 4}) {
    for (int a = 0; a < 2; ++a) {
      INFO("robot " << i << " axis " << a << " v_cmd " << s.v_cmd_W[i][a]);
      REQUIRE(std::abs(s.v_cmd_W[i][a]) < 1.0);   // the premise: 50 N would not saturate
      REQUIRE(std::abs(s.v_cmd_W[i][a]) > (i == 2 ? 0.004 : 1e-3));  // ... and 0.2 N would
    }
  }
  // One step of F = m (v_cmd - 0) / tau, clipped: Bullet's v = F dt / m.
  for (int a = 0; a < 2; ++a) {
    const double c1 = s.v_cmd_W[2][a], c2 = s.v_cmd_W[3][a], c3 = s.v_cmd_W[4][a];
    CHECK(s.v_W[2][a] == Approx(std::copysign(0.2, c1) * dt / 1.0).margin(1e-14));  // saturated
    CHECK(s.v_W[3][a] == Approx(c2 * dt / 0.02).margin(1e-14));                     // tau 20 ms
    CHECK(s.v_W[4][a] == Approx(c3 * dt / 0.2).margin(1e-14));                      // tau 200 ms
  }
  // Over the first 0.1 s (10 control periods): F1 stays saturated (the command is further than
  // 0.2 N x 0.1 s / 1 kg = 0.02 m/s plus the 0.004 m/s band of max_force tau / m away), so it
  // gains exactly 0.2 m/s^2 x 0.1 s per axis; the others never saturate.
  const Vec3 cmd0 = s.v_cmd_W[2];
  for (int a = 0; a < 2; ++a) REQUIRE(std::abs(cmd0[a]) > 0.02 + 0.004 + 0.01);
  bool f1_always = true, others_ever = false;
  while (s.step < 20) {
    step(m, s);
    if (s.tick < 2) continue;  // s.saturated is of the last whole control period
    f1_always = f1_always && s.saturated[2];
    others_ever = others_ever || s.saturated[3] || s.saturated[4];
  }
  CHECK(f1_always);
  CHECK_FALSE(others_ever);
  for (int a = 0; a < 2; ++a) CHECK(s.v_W[2][a] == Approx(std::copysign(0.02, cmd0[a])).margin(1e-12));
  // F2 (tau 20 ms) tracks its command within a few per cent; F3 (tau 200 ms) has covered
  // 1 - exp(-0.1 / 0.2) = 39 % of it.
  CHECK((s.v_W[3] - s.v_cmd_W[3]).norm() < 0.05 * s.v_cmd_W[3].norm());
  CHECK(s.v_W[4].norm() / s.v_cmd_W[4].norm() == Approx(1 - std::exp(-0.1 / 0.2)).margin(0.03));
}

TEST_CASE("regression: a scheduled time is the first step from it, at every ordinary time",
          "[model][timing]") {
  // tau = j ms as a user types it ("1.130"), steps of 5, 1 and 3 ms and ticks of 10 ms: the index
  // is ceil(j / h) in integers, whichever way tau / h rounds in floating point.
  int wrong = 0;
  const std::pair<long, const char*> grids[] = {{5, "0.005"}, {1, "0.001"}, {3, "0.003"}, {10, "0.01"}};
  for (const auto& [h_ms, h_typed] : grids) {
    const double h = std::stod(h_typed);
    for (long j = 0; j <= 60000; ++j) {
      char tau[32];
      std::snprintf(tau, sizeof tau, "%ld.%03ld", j / 1000, j % 1000);
      const long first = (j + h_ms - 1) / h_ms, last = j / h_ms;
      if (first_index_at(std::stod(tau), h) != first || last_index_at(std::stod(tau), h) != last) {
        ++wrong;
        UNSCOPED_INFO(tau << " s on " << h << " s: " << first_index_at(std::stod(tau), h) << ", "
                          << last_index_at(std::stod(tau), h) << " not " << first << ", " << last);
      }
    }
  }
  CHECK(wrong == 0);
  CHECK(first_index_at(0.0312, 0.005) == 7);  // off the grid: the next step
  CHECK(first_index_at(-0.0312, 0.005) == -6);
  CHECK(first_index_at(std::numeric_limits<double>::infinity(), 0.005) == kNever);
  CHECK(first_index_at(1e300, 0.005) == kNever);
  CHECK(last_index_at(-std::numeric_limits<double>::infinity(), 0.005) == -kNever);
  // The Model converts once: the wind scenario's kick at 10 s is step 2000 of 5 ms.
  const Model m = make_model(load_scenario(test::source_path("scenarios/wind.yaml")));
  REQUIRE(m.disturbance_steps.size() == 2);
  CHECK(m.disturbance_steps[1].at == 2000);
  CHECK(m.disturbance_steps[0].from == 0);
  CHECK(m.disturbance_steps[0].until == kNever);
  CHECK(m.tick_at_T == 5000);
  CHECK(m.tick_at_T_minus_1 == 4900);
}
