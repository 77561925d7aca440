// The mutable half of a simulation: a State holds values only — time, positions, velocities,
// commands, the sensors' memory, the random streams, the loop's bookkeeping — and no pointer or
// reference into the Model. It can be copied (a snapshot), restored by assignment, and reset.
// The Bullet world and the FCL trees are a cache rebuilt from these values when needed (a copy
// starts without one), so they never make a State depend on where a Model lives.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bfsim/model/model.hpp"
#include "bfsim/sensing/sensor.hpp"
#include "bfsim/sim/clearance.hpp"
#include "bfsim/sim/events.hpp"
#include "bfsim/sim/obstacle_clearance.hpp"
#include "bfsim/core/random.hpp"

namespace bfsim {

class State;

namespace detail {
struct Engine;   // the physics world and clearance monitor of a State (src/sim/engine.hpp)
struct Stages;   // the stages of a tick and of a physics step (src/sim/engine.hpp)
// Owns an Engine; copies start empty (the copy rebuilds its own from the copied values).
class EngineSlot {
 public:
  EngineSlot() = default;
  EngineSlot(const EngineSlot&) {}
  EngineSlot& operator=(const EngineSlot&) {
    ptr.reset();
    return *this;
  }
  EngineSlot(EngineSlot&&) noexcept = default;
  EngineSlot& operator=(EngineSlot&&) noexcept = default;
  std::shared_ptr<Engine> ptr;
};
// Gives a fresh State (tick 0, no world yet) the physics world built for it beside make_model
// (sim/prepare.hpp): the Engine that engine(m, s) would build from the same scenario and starts.
void adopt_engine(State& s, std::shared_ptr<Engine> e);
}  // namespace detail

class State {
 public:
  State() = default;
  explicit State(const Model& m);  // t = 0, robots at their starts, at rest
  void reset(const Model& m) { *this = State(m); }

  long step = 0;  // physics steps taken
  long tick = 0;  // control ticks taken (the next tick has index `tick`)
  double t = 0;   // [s] = step * physics.step
  std::vector<Vec3> p_W, v_W;   // [m], [m/s] per robot
  std::vector<double> yaw;      // [rad] per robot: its orientation about z (d = 2: the heading's
                                // angle from +x; d = 3: 0). Constant for omni robots
  std::vector<double> yaw_rate; // [rad/s] per robot (0 but for unicycle robots)
  std::vector<Vec3> u;          // control input u_i per robot (zero for leaders), eq. (9)
  std::vector<Vec3> v_cmd_W;    // [m/s] commanded velocity S_i u_i
  std::vector<bool> saturated;  // motor hit max_force during the last control period
  std::vector<bool> skidding;   // a unicycle's wheels slid sideways during the last control period
  ClearanceReading clearance;   // at the last tick
  ObstacleReading obstacle_clearance;  // at the last tick (infinite without obstacles)
  double error = 0;             // [m] ||p - p*(t)|| at the last tick
  std::vector<Vec3> p_star_W;   // [m] p*(t) of every robot at the last tick (fixed unless leaders move)
  std::vector<double> law_memory;  // the law's memory (ControlLaw::memory_size() per follower)
  std::vector<Event> events;    // produced by the last tick
  SensorState sensor;           // the sensor model's memory
  RandomStreams rng;            // seeded by the scenario's seed, one stream per purpose

  // [N s] sum of |external force| dt over robots and steps; an impulse J adds |J| itself.
  double disturbance_impulse = 0;

  // Per follower slot, what its sensors gave its law at the last tick.
  const std::vector<std::vector<Measurement>>& measured() const { return sensed_.measured; }
  // Everything the sensing stage reported at the last tick (edge changes, counts, sensed graph).
  const SenseOutput& sensed() const { return sensed_; }
  // Whether this State's physics world exists yet: built at its first tick or step, or already by
  // prepare() (sim/prepare.hpp); a copy has none (values only) and builds its own.
  bool world_built() const { return engine_.ptr != nullptr; }
  // Model::id of the Model this State was made from (0 for State()): step(), control_tick(),
  // physics_step() and simulate() throw std::invalid_argument for a State of another Model, whose
  // vectors may not even fit it.
  std::uint64_t model_id() const { return model_id_; }

 private:
  friend struct detail::Stages;
  friend detail::Engine& engine(const Model& m, State& s);
  friend void detail::adopt_engine(State& s, std::shared_ptr<detail::Engine> e);

  // The loop's bookkeeping.
  std::vector<bool> saturated_now_;
  std::vector<bool> skidding_now_;
  std::vector<Vec3> force_W_;  // [N] motor forces of the current step (reused)
  std::vector<RobotPair> below_gamma_prev_;
  std::vector<RobotPair> contacts_prev_;
  std::vector<std::pair<int, int>> obstacle_contacts_prev_;  // (robot, obstacle) touching at the last tick
  ClearanceHint clearance_hint_;
  SenseOutput sensed_;         // scratch of the sensing stage (reused)
  std::vector<Vec3> leader_p_;        // scratch: the leaders' path positions of the next step
  std::vector<Measurement> rotated_;  // scratch: one follower's measurements with g*(t) (rotating maneuver)
  detail::EngineSlot engine_;
  std::uint64_t model_id_ = 0;
};

}  // namespace bfsim
