#include "bfsim/sim/step.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>

#include "engine.hpp"

namespace bfsim {

double formation_error(const Model& m, const State& s) {
  double e2 = 0;
  for (int i = 0; i < m.formation.n; ++i) e2 += (s.p_W[i] - s.p_star_W[i]).squaredNorm();  // p*(t)
  return std::sqrt(e2);
}

namespace {

// Pairs in `now` but not in `before` (both sorted).
template <typename T>
std::vector<T> added(const std::vector<T>& now, const std::vector<T>& before) {
  std::vector<T> out;
  std::set_difference(now.begin(), now.end(), before.begin(), before.end(), std::back_inserter(out));
  return out;
}

}  // namespace

void control_tick(const Model& m, State& s) {
  detail::require_own_model(m, s, "control_tick");
  detail::Stages::command(m, s);
  detail::Stages::monitor(m, s);
}

void detail::Stages::command(const Model& m, State& s, SideThread* side) {
  const Formation& f = m.formation;
  const double t = m.tick_time(s.tick);
  detail::Engine& eng = engine(m, s);
  s.events.clear();

  // Sensing stage -> control law -> commanded velocity v = S_i u_i (the plant, eq. (7)).
  SenseInput in;
  in.t = t;
  in.tick = s.tick;
  in.p_W = &s.p_W;
  in.world = &eng.world;
  in.yaw = &s.yaw;
  in.side = side;
  m.sensor->sense(f, in, s.sensor, s.rng, s.sensed_);
  express_in_world(s.sensed_);  // the laws take world-frame bearings
  for (const auto& [i, j] : s.sensed_.undefined) s.events.push_back({t, EventKind::bearing_undefined, i, j, 0});
  if (m.moving) m.moving->targets_at(m.scenario, t, s.p_star_W);  // p*(t)
  const Mat3 R_star = m.g_star_rotates ? g_star_rotation(m.scenario, t) : Mat3::Identity();
  const int memory = m.law->memory_size();
  // Followers [begin, end): each slot reads its own readings and writes its own u, command and
  // memory (s.rotated_ is one scratch row, so a rotating g* keeps one thread).
  const auto command_slots = [&](std::size_t begin, std::size_t end) {
    for (std::size_t slot = begin; slot < end; ++slot) {
      const int i = f.followers[slot];
      std::span<const Measurement> measured = s.sensed_.measured[slot];
      if (m.g_star_rotates) {
        // g*_ij(t) = R(t) g*_ij(0): the sensors report the desired bearings of the formation at
        // t = 0; the law gets them as eq. (9) writes them, at time t.
        s.rotated_.assign(measured.begin(), measured.end());
        for (Measurement& mm : s.rotated_) {
          if (const auto g = Bearing::from_unit(R_star * mm.g_star.g())) mm.g_star = *g;
        }
        measured = s.rotated_;
      }
      Vec3 u = memory > 0 ? m.law->command_with_memory(static_cast<int>(slot), measured, t,
                                                       std::span<double>(s.law_memory).subspan(slot * memory, memory))
                          : m.law->command(static_cast<int>(slot), measured, t);
      if (f.d == 2) u.z() = 0;
      s.u[i] = u;
      // The plant (physics/dynamics.hpp) maps u_i to what its drive tracks: S_i u_i for omni.
      s.v_cmd_W[i] = plant_command(m.plants[i], u, {s.v_W[i], s.yaw[i]});
    }
  };
  const std::size_t slots = f.followers.size();
  if (side && slots >= kIdealSplitFollowers && m.law->concurrent() && !m.g_star_rotates) {
    run_beside(*side, [&] { command_slots(slots / 2, slots); }, [&] { command_slots(0, slots / 2); });
  } else {
    command_slots(0, slots);
  }
  // Motor saturation over the control period that just ended.
  for (int i : m.driven) {
    if (s.saturated_now_[i] != s.saturated[i]) {
      s.events.push_back({t, s.saturated_now_[i] ? EventKind::motor_saturated : EventKind::motor_released, i,
                          -1, s.v_cmd_W[i].norm()});
    }
    s.saturated[i] = s.saturated_now_[i];
    s.saturated_now_[i] = false;
  }
  // Unicycles whose wheels started to slide sideways during that period (value: the axle's
  // sideways speed now [m/s]).
  for (int i : m.turning) {
    if (s.skidding_now_[i] && !s.skidding[i]) {
      const double n_dot_v = -std::sin(s.yaw[i]) * s.v_W[i].x() + std::cos(s.yaw[i]) * s.v_W[i].y();
      s.events.push_back({t, EventKind::skid, i, -1, n_dot_v - m.unicycles[i].offset * s.yaw_rate[i]});
    }
    s.skidding[i] = s.skidding_now_[i];
    s.skidding_now_[i] = false;
  }
}

void detail::Stages::monitor(const Model& m, State& s) {
  const double t = m.tick_time(s.tick);
  detail::Engine& eng = engine(m, s);
  // The FCL clearance monitor and its events.
  s.clearance = eng.monitor.measure(s.p_W, s.clearance_hint_);
  for (const RobotPair& p : added(s.clearance.below_gamma, s.below_gamma_prev_)) {
    s.events.push_back({t, EventKind::gamma_enter, p.first, p.second, (s.p_W[p.first] - s.p_W[p.second]).norm()});
  }
  for (const RobotPair& p : added(s.below_gamma_prev_, s.clearance.below_gamma)) {
    s.events.push_back({t, EventKind::gamma_leave, p.first, p.second, (s.p_W[p.first] - s.p_W[p.second]).norm()});
  }
  s.below_gamma_prev_ = s.clearance.below_gamma;
  std::vector<RobotPair> contacts;
  for (const auto& [pair, c] : s.clearance.contacts) contacts.push_back(pair);
  for (const auto& [pair, c] : s.clearance.contacts) {
    if (!std::binary_search(s.contacts_prev_.begin(), s.contacts_prev_.end(), pair)) {
      s.events.push_back({t, EventKind::contact, pair.first, pair.second, c});
    }
  }
  s.contacts_prev_ = std::move(contacts);
  if (eng.has_obstacles) {
    // Robot-obstacle gaps and contact onsets, as for robot pairs.
    s.obstacle_clearance = eng.obstacles.measure(s.p_W);
    std::vector<std::pair<int, int>> touching;
    for (const auto& [pair, c] : s.obstacle_clearance.contacts) {
      touching.push_back(pair);
      if (!std::binary_search(s.obstacle_contacts_prev_.begin(), s.obstacle_contacts_prev_.end(), pair)) {
        s.events.push_back({t, EventKind::obstacle_contact, pair.first, pair.second, c});
      }
    }
    s.obstacle_contacts_prev_ = std::move(touching);
  }
  s.error = formation_error(m, s);
  ++s.tick;
}

namespace {

// External forces of the scenario's disturbances during physics step `step` (from t = step dt to
// (step + 1) dt). Their windows are step indices (Model::disturbance_steps): an impulse acts in
// exactly one step, and `impulse` gains exactly its norm.
void add_disturbances(const Model& m, RandomStreams& rng, std::vector<Vec3>& force_W,
                      double& impulse, long step, double dt) {
  const Scenario& sc = m.scenario;
  const double t = static_cast<double>(step) * dt;
  for (std::size_t k = 0; k < sc.disturbances.size(); ++k) {
    const DisturbanceSpec& d = sc.disturbances[k];
    const DisturbanceSteps& at = m.disturbance_steps[k];
    const bool window = step >= at.from && step < at.until;
    if (d.kind == DisturbanceKind::impulse ? step != at.at : !window) continue;
    auto apply = [&](int i) {
      if (sc.body_of(i) != BodyKind::dynamic) return;
      Vec3 F = Vec3::Zero();
      switch (d.kind) {
        case DisturbanceKind::constant:
        case DisturbanceKind::step:
          F = d.force;
          break;
        case DisturbanceKind::impulse: {
          Vec3 J = d.impulse;
          if (sc.dimension == 2) J.z() = 0;
          force_W[i] += J / dt;  // the whole impulse in one step
          impulse += J.norm();   // not |J / dt| dt, which may differ from |J| in the last bit
          return;
        }
        case DisturbanceKind::sine:
          F = d.amplitude * std::sin(2 * std::numbers::pi * t / d.period);
          break;
        case DisturbanceKind::white:
          {  // per (disturbance, robot, step): common random numbers (core/random.hpp)
            KeyedDraws w(rng.seed(), Stream::disturbance, k, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(step));
            for (int a = 0; a < sc.dimension; ++a) F[a] = d.sigma * w.normal();
          }
          break;
      }
      if (sc.dimension == 2) F.z() = 0;
      force_W[i] += F;
      impulse += F.norm() * dt;
    };
    if (d.robots.empty()) {
      for (int i : m.formation.followers) apply(i);
    } else {
      for (int i : d.robots) apply(i);
    }
  }
}

}  // namespace

void detail::Stages::physics(const Model& m, State& s, long step, std::vector<Vec3>& p_W,
                             std::vector<Vec3>& v_W, std::vector<double>& yaw, std::vector<double>& yaw_rate,
                             double& impulse) {
  detail::Engine& eng = engine(m, s);
  const double dt = m.scenario.physics.step;
  for (int i : m.driven) {
    switch (m.dynamics[i]) {
      case DynamicsKind::omni: {
        // (`yaw` holds values only in teams with a unicycle: an omni drive does not read it.)
        const MotorOutput out = plant_drive(m.motors[i], s.v_cmd_W[i], {v_W[i], 0.0});
        s.force_W_[i] = out.force_W;
        if (out.saturated) s.saturated_now_[i] = true;
        break;
      }
      case DynamicsKind::unicycle: {
        // The wheel controller maps the held command at this step's heading, the drive tracks it.
        const unicycle::Params& up = m.unicycles[i];
        const unicycle::Wheels target = unicycle::map_si(up, s.v_cmd_W[i], yaw[i], dt);
        const unicycle::DriveOutput out = unicycle::drive(up, m.motors[i], target, {v_W[i], yaw[i], yaw_rate[i]}, dt);
        s.force_W_[i] = out.force_W;
        eng.world.set_yaw_rate(i, out.w);
        if (out.saturated) s.saturated_now_[i] = true;
        if (out.skidding) s.skidding_now_[i] = true;
        break;
      }
    }
  }
  if (!m.scenario.disturbances.empty()) {
    add_disturbances(m, s.rng, s.force_W_, impulse, step, dt);
  }
  if (m.moving) {
    // Kinematic leaders: placed on their paths at the end of this step; Bullet derives their
    // velocity from the displacement (so contacts see them move), never a jump.
    const double t_next = static_cast<double>(step + 1) * dt;
    leader_positions(m.scenario, t_next, s.leader_p_);
    for (int i : m.formation.leaders) eng.world.set_kinematic_position(i, s.leader_p_[i]);
  }
  eng.world.step(s.force_W_, dt, p_W, v_W);
  for (int i : m.turning) {
    yaw[i] = eng.world.yaw(i);
    yaw_rate[i] = eng.world.yaw_rate(i);
  }
}

void detail::restore_turning(const Model& m, const State& s, Engine& e) {
  for (int i : m.turning) {
    e.world.set_yaw(i, s.yaw[i]);
    e.world.set_yaw_rate(i, s.yaw_rate[i]);
  }
}

void detail::Stages::prepare_sensing(const Model& m, State& s) {
  if (m.scenario.sensing.present && m.scenario.sensing.occlusion) engine(m, s).world.lanes(2);
}

void physics_step(const Model& m, State& s) {
  detail::require_own_model(m, s, "physics_step");
  detail::Stages::physics(m, s, s.step, s.p_W, s.v_W, s.yaw, s.yaw_rate, s.disturbance_impulse);
  ++s.step;
  s.t = static_cast<double>(s.step) * m.scenario.physics.step;
}

void step(const Model& m, State& s) {
  detail::require_own_model(m, s, "step");  // before reading s with m's sizes
  if (s.step % m.steps_per_tick == 0) control_tick(m, s);
  physics_step(m, s);
}

}  // namespace bfsim
