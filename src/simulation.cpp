#include "bfsim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

#include "bfsim/error.hpp"

namespace bfsim {

Model make_model(Scenario sc, bool allow_nonunique) {
  Model m;
  m.formation = build_formation(sc);
  if (!m.formation.uniqueness.holds && !allow_nonunique) {
    std::ostringstream msg;
    msg << "the target formation is not unique: lambda_min(B_ff) = "
        << m.formation.uniqueness.lambda_min_Bff
        << " (Assumption 1 fails, B_ff is singular), so the followers have a continuum of "
           "equilibria; add edges or leaders, or pass --allow-nonunique to simulate anyway";
    throw InputError({sc.source, 0, 0}, "graph", msg.str());
  }
  m.law = make_law(sc, m.formation);
  for (const RobotSpec& r : sc.robots) {
    m.motors.push_back({r.mass, sc.physics.motor_tau, sc.physics.max_force});
  }
  m.steps_per_tick = sc.ticks_per_step_ratio();
  const double tick = sc.controller.tick;
  m.ticks = static_cast<long>(std::floor(sc.duration / tick + 1e-9));
  const long kT = static_cast<long>(std::ceil(sc.controller.T / tick - 1e-9));
  m.tick_at_T = kT <= m.ticks ? kT : -1;
  m.scenario = std::move(sc);
  return m;
}

State::State(const Model& m)
    : world(m.scenario), monitor(m.scenario), sensor(m.formation) {
  const int n = m.formation.n;
  for (int i = 0; i < n; ++i) {
    p_W.push_back(world.position(i));
    v_W.push_back(world.velocity(i));
  }
  u.assign(n, Vec3::Zero());
  v_cmd_W.assign(n, Vec3::Zero());
  saturated.assign(n, false);
  saturated_now_.assign(n, false);
  force_W_.assign(n, Vec3::Zero());
}

double formation_error(const Model& m, const State& s) {
  double e2 = 0;
  for (int i = 0; i < m.formation.n; ++i) e2 += (s.p_W[i] - m.formation.p_star_W[i]).squaredNorm();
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

namespace {

// Control tick, part 1: sense -> law -> commanded velocity, and the motor events of the period
// that just ended. Needs the positions of this tick only.
void command_tick(const Model& m, State& s) {
  const Formation& f = m.formation;
  const double t = m.tick_time(s.tick);
  s.events.clear();

  // Bearing sensor -> control law -> commanded velocity v = S_i u_i (the plant, eq. (7)).
  s.sensor.sense(s.p_W);
  for (const auto& [i, j] : s.sensor.undefined()) s.events.push_back({t, "bearing_undefined", i, j, 0});
  for (std::size_t slot = 0; slot < f.followers.size(); ++slot) {
    const int i = f.followers[slot];
    Vec3 u = m.law->command(static_cast<int>(slot), s.sensor.readings()[slot], t);
    if (f.d == 2) u.z() = 0;
    s.u[i] = u;
    s.v_cmd_W[i] = m.scenario.robots[i].S.cwiseProduct(u);
  }
  // Motor saturation over the control period that just ended.
  for (int i : f.followers) {
    if (s.saturated_now_[i] != s.saturated[i]) {
      s.events.push_back({t, s.saturated_now_[i] ? "motor_saturated" : "motor_released", i, -1,
                          s.v_cmd_W[i].norm()});
    }
    s.saturated[i] = s.saturated_now_[i];
    s.saturated_now_[i] = false;
  }
}

// Control tick, part 2: the FCL clearance monitor and its events.
void clearance_tick(const Model& m, State& s) {
  const double t = m.tick_time(s.tick);
  s.clearance = s.monitor.measure(s.p_W);
  for (const RobotPair& p : added(s.clearance.below_gamma, s.below_gamma_prev_)) {
    s.events.push_back({t, "gamma_enter", p.first, p.second, (s.p_W[p.first] - s.p_W[p.second]).norm()});
  }
  for (const RobotPair& p : added(s.below_gamma_prev_, s.clearance.below_gamma)) {
    s.events.push_back({t, "gamma_leave", p.first, p.second, (s.p_W[p.first] - s.p_W[p.second]).norm()});
  }
  s.below_gamma_prev_ = s.clearance.below_gamma;
  std::vector<RobotPair> contacts;
  for (const auto& [pair, c] : s.clearance.contacts) contacts.push_back(pair);
  for (const auto& [pair, c] : s.clearance.contacts) {
    if (!std::binary_search(s.contacts_prev_.begin(), s.contacts_prev_.end(), pair)) {
      s.events.push_back({t, "contact", pair.first, pair.second, c});
    }
  }
  s.contacts_prev_ = std::move(contacts);
}

}  // namespace

void control_tick(const Model& m, State& s) {
  command_tick(m, s);
  clearance_tick(m, s);
  s.error = formation_error(m, s);
  ++s.tick;
}

void physics_step(const Model& m, State& s) {
  const int n = m.formation.n;
  for (int i : m.formation.followers) {
    const MotorOutput out = motor_force(m.motors[i], s.v_cmd_W[i], s.v_W[i]);
    s.force_W_[i] = out.force_W;
    if (out.saturated) s.saturated_now_[i] = true;
  }
  s.world.step(s.force_W_, m.scenario.physics.step);
  ++s.step;
  s.t = static_cast<double>(s.step) * m.scenario.physics.step;
  for (int i = 0; i < n; ++i) {
    s.p_W[i] = s.world.position(i);
    s.v_W[i] = s.world.velocity(i);
  }
}

void step(const Model& m, State& s) {
  if (s.step % m.steps_per_tick == 0) control_tick(m, s);
  physics_step(m, s);
}

namespace {

// Positions within 1e9 m and every position, velocity and command finite.
bool state_is_sane(const Model& m, const State& s) {
  for (int i = 0; i < m.formation.n; ++i) {
    if (!s.p_W[i].allFinite() || !s.v_W[i].allFinite() || !s.u[i].allFinite()) return false;
    if (s.p_W[i].cwiseAbs().maxCoeff() > 1e9) return false;
  }
  return std::isfinite(s.clearance.min_separation) && std::isfinite(s.clearance.min_clearance);
}

Eigen::VectorXd stacked_u(const Model& m, const State& s) {
  const auto& fl = m.formation.followers;
  Eigen::VectorXd u(3 * fl.size());
  for (std::size_t k = 0; k < fl.size(); ++k) u.segment<3>(3 * k) = s.u[fl[k]];
  return u;
}

}  // namespace

Summary simulate(const Model& m, const RunControl& ctl) {
  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  auto last_progress = wall0;
  Summary sum;
  sum.min_separation = std::numeric_limits<double>::infinity();  // the first tick replaces it
  State s(m);
  const ControllerSpec& c = m.scenario.controller;
  const double tol = m.scenario.tolerance;
  const bool finite_time = c.law == Law::finite_time;
  const double delta0 = m.formation.condition13.delta0;

  long last_above_tol = -1;  // last tick whose error exceeded the tolerance
  Eigen::VectorXd u_prev;
  double error = 0;
  for (long k = 0; k <= m.ticks; ++k) {
    control_tick(m, s);  // tick k at t_k = k * tick
    if (!state_is_sane(m, s)) {
      // Never write a NaN: stop before recording this tick, and say why.
      s.events.assign(1, {m.tick_time(k), "numerical_failure", -1, -1, 0});
      sum.status = "numerical_failure";
      if (ctl.on_tick) ctl.on_tick(m, s);
      break;
    }
    const double t = m.tick_time(k);
    error = s.error;
    const Eigen::VectorXd u = stacked_u(m, s);
    const double u_norm = u.norm();

    if (k == 0) sum.error_initial = error;
    if (error > tol) last_above_tol = k;
    if (s.clearance.min_separation < sum.min_separation) {
      sum.min_separation = s.clearance.min_separation;
      sum.min_separation_pair = s.clearance.nearest;
      sum.min_separation_time = t;
    }
    if (k == 0 || s.clearance.min_clearance < sum.min_clearance) {
      sum.min_clearance = s.clearance.min_clearance;
      sum.min_clearance_pair = s.clearance.nearest;
      sum.min_clearance_time = t;
    }
    for (const Event& e : s.events) {
      if (e.kind == "gamma_enter") ++sum.gamma_violations;
      if (e.kind == "contact") ++sum.contacts;
      if (e.kind == "motor_saturated") ++sum.saturation_events;
      if (e.kind == "bearing_undefined") ++sum.bearing_undefined;
    }
    if (u_norm > sum.max_control_norm) {
      sum.max_control_norm = u_norm;
      sum.max_control_norm_time = t;
    }
    if (k > 0) {
      const double jump = (u - u_prev).norm();
      if (k == m.tick_at_T) {
        sum.control_jump_at_T = jump;
      } else {
        sum.max_control_rate = std::max(sum.max_control_rate, jump / c.tick);
      }
    }
    if (k == m.tick_at_T) sum.error_at_T = error;
    if (m.tick_at_T > 0 && k == m.tick_at_T - 1) sum.control_norm_T_minus_tick = u_norm;
    if (std::abs(t - (c.T - 1.0)) < 0.5 * c.tick) sum.control_norm_T_minus_1 = u_norm;
    if (finite_time && k > 0 && t < c.T - 1e-9 * c.T && delta0 > 0) {
      // Bound (21) as printed and with the square roots the proof gives.
      const double mu_t = mu(c, t);
      const double printed = std::exp(-m.formation.a_bar * t) * std::pow(mu_t, -m.formation.b_bar) * delta0;
      const double proved = std::exp(-m.formation.a_bar * t / 2) * std::pow(mu_t, -m.formation.b_bar / 2) * delta0;
      if (printed > 0) {
        sum.bound21_printed_ratio_max = std::max(sum.bound21_printed_ratio_max.value_or(0), error / printed);
      }
      if (proved > 0) {
        sum.bound21_proved_ratio_max = std::max(sum.bound21_proved_ratio_max.value_or(0), error / proved);
      }
    }
    u_prev = u;
    sum.ticks = k;

    if (ctl.on_tick) ctl.on_tick(m, s);
    if (ctl.stop && ctl.stop->load()) {
      sum.status = "interrupted";
      break;
    }
    if (ctl.on_progress) {
      const auto now = clock::now();
      if (now - last_progress > std::chrono::milliseconds(100)) {
        ctl.on_progress(t, m.scenario.duration);
        last_progress = now;
      }
    }
    if (k == m.ticks) break;
    for (int p = 0; p < m.steps_per_tick; ++p) physics_step(m, s);
  }
  sum.steps = s.step;
  sum.sim_seconds = m.tick_time(sum.ticks);
  sum.error_final = error;
  if (last_above_tol < sum.ticks) sum.convergence_time = m.tick_time(last_above_tol + 1);
  if (sum.status == "interrupted" && last_above_tol == sum.ticks) sum.convergence_time.reset();
  sum.wall_seconds = std::chrono::duration<double>(clock::now() - wall0).count();
  sum.real_time_factor = sum.wall_seconds > 0 ? sum.sim_seconds / sum.wall_seconds : 0;
  return sum;
}

}  // namespace bfsim
