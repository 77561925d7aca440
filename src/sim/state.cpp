#include "bfsim/sim/state.hpp"

#include "engine.hpp"

namespace bfsim {

State::State(const Model& m) : rng(m.scenario.seed) {
  const int n = m.formation.n;
  for (const RobotSpec& r : m.scenario.robots) p_W.push_back(r.start_W);
  v_W.assign(n, Vec3::Zero());
  u.assign(n, Vec3::Zero());
  v_cmd_W.assign(n, Vec3::Zero());
  saturated.assign(n, false);
  saturated_now_.assign(n, false);
  force_W_.assign(n, Vec3::Zero());
  sensor = m.sensor->initial_state(m.formation);
}

detail::Engine& engine(const Model& m, State& s) {
  if (!s.engine_.ptr) s.engine_.ptr = std::make_shared<detail::Engine>(m.scenario, s.p_W, s.v_W);
  return *s.engine_.ptr;
}

}  // namespace bfsim
