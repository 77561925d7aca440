#include "bfsim/sim/state.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine.hpp"

namespace bfsim {

namespace detail {

void initial_motion(const Scenario& sc, bool leaders_move, std::vector<Vec3>& p_W, std::vector<Vec3>& v_W) {
  const int n = sc.n();
  p_W.clear();
  for (const RobotSpec& r : sc.robots) p_W.push_back(r.start_W);
  v_W.assign(n, Vec3::Zero());
  for (int i = 0; i < n; ++i) {
    const RobotSpec& r = sc.robots[i];
    if (r.start_velocity) v_W[i] = *r.start_velocity;
  }
  if (leaders_move) {
    // A moving leader's velocity at t = 0 as the physics reports it after a step: the path's
    // difference over one step.
    const double dt = sc.physics.step;
    for (int i = 0; i < n; ++i) {
      if (sc.robots[i].role == Role::leader) v_W[i] = (leader_position(sc, i, dt) - leader_position(sc, i, 0)) / dt;
    }
  }
}

void adopt_engine(State& s, std::shared_ptr<Engine> e) { s.engine_.ptr = std::move(e); }

void refuse_other_model(const Model& m, const State& s, const char* caller) {
  throw std::invalid_argument(std::string(caller) + ": the State was made for another Model (model " +
                              std::to_string(s.model_id()) + ", this one is " + std::to_string(m.id) +
                              "); a State steps only with the Model it was made from");
}

}  // namespace detail

State::State(const Model& m) : rng(m.scenario.seed), model_id_(m.id) {
  const int n = m.formation.n;
  detail::initial_motion(m.scenario, m.moving != nullptr, p_W, v_W);
  p_star_W = m.formation.p_star_W;
  yaw.assign(n, 0.0);
  if (m.scenario.dimension == 2) {
    for (int i = 0; i < n; ++i) {
      if (const auto& h = m.scenario.robots[i].heading) yaw[i] = std::atan2(h->y(), h->x());
    }
  }
  law_memory.assign(m.formation.followers.size() * static_cast<std::size_t>(m.law->memory_size()), 0.0);
  u.assign(n, Vec3::Zero());
  v_cmd_W.assign(n, Vec3::Zero());
  saturated.assign(n, false);
  saturated_now_.assign(n, false);
  yaw_rate.assign(n, 0.0);
  skidding.assign(n, false);
  skidding_now_.assign(n, false);
  force_W_.assign(n, Vec3::Zero());
  sensor = m.sensor->initial_state(m.formation);
}

detail::Engine& engine(const Model& m, State& s) {
  if (!s.engine_.ptr) {
    s.engine_.ptr = std::make_shared<detail::Engine>(m.scenario, s.p_W, s.v_W);
    detail::restore_turning(m, s, *s.engine_.ptr);
  }
  return *s.engine_.ptr;
}

}  // namespace bfsim
