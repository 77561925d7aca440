// The simulation loop, MuJoCo-style: an immutable Model (scenario + formation + law) and a
// mutable State, advanced by step(const Model&, State&).
//
//   each physics step:  velocity motors track the last command      (motor, world)
//   each control tick:  bearing sensor -> control law -> commands   (bearing, controller)
//                       FCL clearance monitor -> events             (clearance)
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bfsim/clearance.hpp"
#include "bfsim/controller.hpp"
#include "bfsim/formation.hpp"
#include "bfsim/motor.hpp"
#include "bfsim/scenario.hpp"
#include "bfsim/world.hpp"

namespace bfsim {

struct Model {
  Scenario scenario;
  Formation formation;
  std::unique_ptr<const ControlLaw> law;
  std::vector<MotorSpec> motors;  // per robot (leaders' unused)
  int steps_per_tick = 1;         // physics steps per control tick
  long ticks = 0;                 // control ticks after t = 0; the run records ticks 0..ticks
  long tick_at_T = -1;            // first tick with t >= T, or -1 if the run ends before T

  double tick_time(long k) const { return static_cast<double>(k) * scenario.controller.tick; }
};

// Builds the model; a non-unique formation is refused (InputError) unless allowed.
Model make_model(Scenario sc, bool allow_nonunique = false);

struct Event {
  double t = 0;      // [s]
  std::string kind;  // gamma_enter, gamma_leave, contact, motor_saturated, motor_released,
                     // bearing_undefined
  int a = -1;        // robot index
  int b = -1;        // second robot, or -1
  double value = 0;  // separation / clearance / commanded speed, by kind
};

struct State {
  explicit State(const Model& m);

  long step = 0;  // physics steps taken
  long tick = 0;  // control ticks taken (the next tick has index `tick`)
  double t = 0;   // [s] = step * physics.step
  std::vector<Vec3> p_W, v_W;  // [m], [m/s] per robot
  std::vector<Vec3> u;         // control input u_i per robot (zero for leaders), eq. (9)
  std::vector<Vec3> v_cmd_W;   // [m/s] commanded velocity S_i u_i
  std::vector<bool> saturated;  // motor hit max_force during the last control period
  ClearanceReading clearance;   // at the last tick
  double error = 0;             // [m] ||p - p*|| at the last tick
  std::vector<Event> events;    // produced by the last tick

  World world;
  ClearanceMonitor monitor;
  BearingSensor sensor;

  // Bookkeeping of the loop (read-only for callers).
  std::vector<bool> saturated_now_;
  std::vector<Vec3> force_W_;  // [N] motor forces of the current step (reused: no per-step allocation)
  std::vector<RobotPair> below_gamma_prev_;
  std::vector<RobotPair> contacts_prev_;
};

// Sense, compute every follower's command, measure clearance, emit events.
void control_tick(const Model& m, State& s);
// Motors apply force toward v_cmd, Bullet advances one physics step.
void physics_step(const Model& m, State& s);
// One physics step, preceded by a control tick when one is due.
void step(const Model& m, State& s);

// Formation error ||p - p*|| over all robots.
double formation_error(const Model& m, const State& s);

// Everything a run measured; serialised as summary.json by the recorder.
struct Summary {
  std::string status = "completed";  // completed | interrupted
  long ticks = 0, steps = 0;
  double sim_seconds = 0;
  double error_initial = 0, error_final = 0;
  std::optional<double> error_at_T;
  std::optional<double> convergence_time;
  double min_separation = 0, min_separation_time = 0;
  RobotPair min_separation_pair{0, 0};
  double min_clearance = 0, min_clearance_time = 0;
  RobotPair min_clearance_pair{0, 0};
  long gamma_violations = 0;  // gamma_enter events
  long contacts = 0;          // contact onsets
  long saturation_events = 0;
  long bearing_undefined = 0;
  double max_control_norm = 0, max_control_norm_time = 0;  // stacked ||u|| over followers
  std::optional<double> control_jump_at_T;                 // ||u(T+) - u(T-)||
  std::optional<double> control_norm_T_minus_tick;         // ||u|| at the last tick before T
  std::optional<double> control_norm_T_minus_1;            // ||u|| at t = T - 1 s
  double max_control_rate = 0;  // max ||u_k - u_(k-1)|| / tick, jump at T excluded
  // Eq. (21) as printed (||delta|| <= e^(-a_bar t) mu^(-b_bar) ||delta0||) and as proved
  // (square roots: V = ||delta||^2 / 2): the largest measured ||delta|| / bound before T.
  std::optional<double> bound21_printed_ratio_max, bound21_proved_ratio_max;
  double wall_seconds = 0, real_time_factor = 0;
};

struct RunControl {
  const std::atomic<bool>* stop = nullptr;  // checked every tick
  // Called every tick with the state just measured; for recorders.
  std::function<void(const Model&, const State&)> on_tick;
  // Called about every 0.1 s of wall time: (t, duration).
  std::function<void(double, double)> on_progress;
};

Summary simulate(const Model& m, const RunControl& ctl = {});

}  // namespace bfsim
