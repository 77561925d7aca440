// A State's physics world and clearance monitor: a cache of the State's values, built from the
// Model's scenario when a State first needs it (or after a copy). Private to src/sim/.
#pragma once

#include "bfsim/physics/world.hpp"
#include "bfsim/sim/clearance.hpp"
#include "bfsim/sim/obstacle_clearance.hpp"
#include "bfsim/sim/state.hpp"

#include <vector>

namespace bfsim::detail {

// The robots' positions and velocities at t = 0 (State(m)'s): their starts, their start
// velocities, and a moving leader's path velocity over the first step (leaders_move).
void initial_motion(const Scenario& sc, bool leaders_move, std::vector<Vec3>& p_W, std::vector<Vec3>& v_W);

// Throws std::invalid_argument naming `caller`: `s` was made for another Model than `m`.
[[noreturn]] void refuse_other_model(const Model& m, const State& s, const char* caller);
// The check of step(), control_tick(), physics_step() and simulate(): one comparison.
inline void require_own_model(const Model& m, const State& s, const char* caller) {
  if (s.model_id() != m.id) [[unlikely]] refuse_other_model(m, s, caller);
}

// After a world is built from a State's positions and velocities: its unicycle bodies take the
// State's yaw and yaw rate (a restored or copied State; at t = 0 they are the world's own).
struct Engine;
void restore_turning(const Model& m, const State& s, Engine& e);

struct Engine {
  Engine(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W)
      : Engine(sc, p_W, v_W, static_bodies(sc)) {}
  Engine(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W,
         const std::vector<StaticBody>& statics)
      : world(sc, p_W, v_W, statics), monitor(sc, p_W), obstacles(sc, statics), has_obstacles(!statics.empty()) {}
  World world;  // without obstacles, bit for bit the world of a scenario that has none
  ClearanceMonitor monitor;
  ObstacleClearance obstacles;  // robot-obstacle gaps (empty without obstacles: arena)
  bool has_obstacles = false;
};

// The loop's stages, for control_tick / physics_step (src/sim/step.cpp) and for simulate's
// two-thread schedule (src/sim/simulate.cpp), which runs the physics steps from tick k to k + 1 on
// a second thread while the monitor stage, the summary and the observers of tick k run on the first:
//   command(k)  ->  [ physics(k .. k+1)  ||  monitor(k), summary, on_tick(k) ]  ->  commit
// and, with occlusion on a large team, the sensing part of command(k) on both threads (the camera
// splits its per-edge classification over them, then keeps the order-dependent part on one).
// The two sides touch disjoint parts of the State: physics writes only the Bullet world, the motor
// scratch, the disturbance stream and the PhysicsFrame it is given; the other side reads the
// positions of tick k and writes the clearance, events and error. Same arithmetic in both orders,
// so the results are bit-identical.
struct PhysicsFrame {
  long step = 0;              // physics steps taken
  std::vector<Vec3> p_W, v_W;  // [m], [m/s] after them
  std::vector<double> yaw, yaw_rate;  // [rad], [rad/s] after them (change for unicycles only)
  double impulse = 0;         // [N s] State::disturbance_impulse after them
};

struct Stages {
  // Sensing -> law -> v_cmd = S_i u_i; motor-saturation events of the period just ended. Starts
  // the tick's events. `side`: a second thread the sensors may share their work with (idle
  // between commit and the next command stage), or none.
  static void command(const Model& m, State& s, SideThread* side = nullptr);
  // FCL clearance -> gamma / contact events; the formation error; ends the tick (++tick).
  static void monitor(const Model& m, State& s);
  // One physics step from step index `step`: motors track s.v_cmd_W from v_W, disturbances, moving
  // leaders, Bullet; p_W, v_W and impulse become those one step later (the State's own vectors in
  // physics_step, a PhysicsFrame's on the worker).
  static void physics(const Model& m, State& s, long step, std::vector<Vec3>& p_W, std::vector<Vec3>& v_W,
                      std::vector<double>& yaw, std::vector<double>& yaw_rate, double& impulse);
  static void physics(const Model& m, State& s, PhysicsFrame& f) {
    physics(m, s, f.step, f.p_W, f.v_W, f.yaw, f.yaw_rate, f.impulse);
    ++f.step;
  }
  // After a period's physics steps on the worker, with occlusion: the line-of-sight grid of the
  // positions they reached, which the next command stage would otherwise build first (the same
  // grid: it depends on the bodies' positions only).
  static void prepare_sensing(const Model& m, State& s);
  // The frame a worker starts from: the State's own values.
  static void begin(const Model& m, const State& s, PhysicsFrame& f) {
    f.step = s.step;
    f.p_W.resize(s.p_W.size());
    f.v_W = s.v_W;
    if (!m.turning.empty()) {  // only unicycles turn; an omni team copies nothing more
      f.yaw = s.yaw;
      f.yaw_rate = s.yaw_rate;
    }
    f.impulse = s.disturbance_impulse;
  }
  // The State takes the frame's values.
  static void commit(const Model& m, State& s, PhysicsFrame& f) {
    s.p_W.swap(f.p_W);
    s.v_W.swap(f.v_W);
    if (!m.turning.empty()) {
      s.yaw.swap(f.yaw);
      s.yaw_rate.swap(f.yaw_rate);
    }
    s.step = f.step;
    s.t = static_cast<double>(s.step) * m.scenario.physics.step;
    s.disturbance_impulse = f.impulse;
  }
};

}  // namespace bfsim::detail
