// The simulation loop end to end: agreement with an ideal kinematic integration of the same law,
// finite-time against asymptotic, heterogeneous plants, collisions, events and determinism.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "bfsim/app/generate.hpp"
#include "bfsim/control/registry.hpp"
#include "bfsim/sim/simulate.hpp"
#include "observe.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

Scenario paper(const std::vector<Override>& sets = {}) {
  return load_scenario(test::source_path("scenarios/paper_square.yaml"), sets);
}

// Positions of every robot at every tick, from a full simulation.
struct Recording {
  std::vector<std::vector<Vec3>> p, u;
  Summary summary;
  std::vector<Event> events;
};

Recording record(const Model& m) {
  Recording r;
  RunControl ctl;
  ctl.on_tick = [&r](const Model&, const State& s) {
    r.p.push_back(s.p_W);
    r.u.push_back(s.u);
    r.events.insert(r.events.end(), s.events.begin(), s.events.end());
  };
  r.summary = simulate(m, ctl);
  return r;
}

// An independent reference: RK4 on p_dot_i = S_i u_i(p, t) with eq. (9) written out directly
// (continuous in time, no motors, no zero-order hold, no Bullet).
std::vector<Vec3> ideal_at(const Scenario& sc, const Formation& f, double t_end, double h) {
  std::vector<Vec3> p = f.p0_W;
  const ControllerSpec& c = sc.controller;
  auto rate = [&](const std::vector<Vec3>& q, double t) {
    std::vector<Vec3> v(q.size(), Vec3::Zero());
    const double gain = c.a + (t < c.T ? c.b * c.h / (c.T - t) : 0.0);
    for (int i : f.followers) {
      Vec3 sum = Vec3::Zero();
      for (const Neighbor& nb : f.neighbors[i]) {
        const Vec3 e = q[nb.j] - q[i];
        const Vec3 e_star = f.p_star_W[nb.j] - f.p_star_W[i];
        sum += e / e.norm() - e_star / e_star.norm();
      }
      // S_i U_i = I when the model is right: the plant moves with gain * sum.
      v[i] = gain * sum;
    }
    return v;
  };
  const long n = std::lround(t_end / h);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    auto add = [&](const std::vector<Vec3>& a, const std::vector<Vec3>& b, double s) {
      std::vector<Vec3> o(a.size());
      for (std::size_t i = 0; i < a.size(); ++i) o[i] = a[i] + s * b[i];
      return o;
    };
    const auto k1 = rate(p, t);
    const auto k2 = rate(add(p, k1, h / 2), t + h / 2);
    const auto k3 = rate(add(p, k2, h / 2), t + h / 2);
    const auto k4 = rate(add(p, k3, h), t + h);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return p;
}

double max_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double g = 0;
  for (std::size_t i = 0; i < a.size(); ++i) g = std::max(g, (a[i] - b[i]).norm());
  return g;
}

}  // namespace

TEST_CASE("physics agrees with an ideal kinematic integration of eq. (9)", "[simulation]") {
  // Differences come from the motor's first-order lag (tau = 0.02 s: the body trails the command
  // by about tau * |v|), its saturation during the first ~0.05 s (50 N on 1 kg against a 3-4 m/s
  // step), and the zero-order hold (about tick/2 * |v|). With |v| <= 4 m/s these give a few
  // centimetres early on, shrinking as both converge on p*. Measured (Debian 12, gcc 12):
  // 17 mm at 1 s, 7.7 mm at 5 s, 3.4 mm at 10 s, 0.13 mm at 30 s, 2.8 um at 45 s; the
  // tolerances below leave 3-7x margin over those.
  const Model m = make_model(paper());
  const Recording r = record(m);
  const std::map<double, double> tolerance{{1, 0.05}, {5, 0.03}, {10, 0.02}, {30, 1e-3}, {45, 2e-5}};
  for (const auto& [t, tol] : tolerance) {
    const long k = std::lround(t / m.scenario.controller.tick);
    const auto ideal = ideal_at(m.scenario, m.formation, t, 1e-4);
    const double gap = max_gap(r.p[k], ideal);
    INFO("t = " << t << " s: physics vs ideal gap " << gap << " m");
    CHECK(gap < tol);
  }
  // The comparison is not vacuous: the robots moved metres meanwhile.
  CHECK(max_gap(r.p[0], r.p[std::lround(10 / m.scenario.controller.tick)]) > 1.0);
}

TEST_CASE("finite-time reaches tolerance by T where the proportional law with the same a has not",
          "[simulation]") {
  const std::vector<Override> shorter{{"controller.T=20"}, {"duration=25"}};
  auto ft_sets = shorter;
  const Recording ft = record(make_model(paper(ft_sets)));
  auto p_sets = shorter;
  p_sets.push_back({"controller.law=proportional"});
  const Recording prop = record(make_model(paper(p_sets)));
  REQUIRE(ft.summary.error_at_T);
  REQUIRE(prop.summary.error_at_T);
  INFO("finite-time error at T = " << *ft.summary.error_at_T << " m, proportional "
                                   << *prop.summary.error_at_T << " m");
  CHECK(*ft.summary.error_at_T <= 1e-3);
  REQUIRE(ft.summary.convergence_time);
  CHECK(*ft.summary.convergence_time <= 20 + 0.01);
  CHECK(*prop.summary.error_at_T > 1e-3);
  CHECK((!prop.summary.convergence_time || *prop.summary.convergence_time > 20));
}

TEST_CASE("heterogeneous S change the commands u but not the closed loop (correct model)",
          "[simulation]") {
  const Recording same = record(make_model(paper({{"robots.F1.S=[1, 1]"}, {"robots.F2.S=[1, 1]"}})));
  const Recording het = record(make_model(paper({{"robots.F1.S=[3, 0.7]"}, {"robots.F2.S=[2, 2]"}})));
  REQUIRE(same.p.size() == het.p.size());
  double traj_gap = 0, u_ratio_err = 0;
  for (std::size_t k = 0; k < same.p.size(); k += 50) {
    traj_gap = std::max(traj_gap, max_gap(same.p[k], het.p[k]));
    // u_i = U_i (...) : F1's x command is 1/3 of the homogeneous one, y is 1/0.7 of it.
    const Vec3& u_same = same.u[k][2];
    const Vec3& u_het = het.u[k][2];
    if (u_same.norm() > 1e-6) {
      u_ratio_err = std::max(u_ratio_err, std::abs(u_het.x() - u_same.x() / 3) + std::abs(u_het.y() - u_same.y() / 0.7));
    }
  }
  CHECK(traj_gap < 1e-9);
  CHECK(u_ratio_err < 1e-9);
  CHECK((same.u[10][3] - het.u[10][3]).norm() > 0.1);  // the commands really differ
  // A controller with the wrong plant model (U = I for S = 2I) drives F2 twice as hard.
  const Recording wrong = record(make_model(paper({{"robots.F2.S_model=[1, 1]"}})));
  CHECK(max_gap(wrong.p[100], same.p[100]) > 0.05);
}

TEST_CASE("a pair that passes closer than gamma is reported entering and leaving", "[simulation]") {
  // F travels from (2, 3) to (2, -3) between leaders at (0, 0) and (4, 0): it passes within
  // about 2 m of each, inside gamma = 2.1 m, without touching.
  const std::string yaml =
      "name: pass\ndimension: 2\nduration: 12\n"
      "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 10, tick: 0.01}\n"
      "collision: {gamma: 2.1, radius: 0.2}\ngraph: complete\nrobots:\n"
      "  - {name: L1, role: leader, start: [0, 0]}\n"
      "  - {name: L2, role: leader, start: [4, 0]}\n"
      "  - {name: F, role: follower, start: [2, 3], target: [2, -3]}\n";
  const Recording r = record(make_model(parse_scenario(yaml, "pass.yaml")));
  std::map<std::string, int> kinds;
  for (const Event& e : r.events) kinds[std::string(to_string(e.kind))]++;
  CHECK(kinds["gamma_enter"] == 2);
  CHECK(kinds["gamma_leave"] == 2);
  CHECK(kinds["contact"] == 0);
  CHECK(r.summary.gamma_violations == 2);
  CHECK(r.summary.min_separation < 2.1);
  CHECK(r.summary.min_separation > 1.9);
  CHECK(r.summary.error_at_T.value() < 1e-3);
}

TEST_CASE("robots are bodies: a follower steered through a leader collides and goes round",
          "[simulation]") {
  // L1 sits on F's straight path to its target; the contact stops F from passing through.
  const std::string& yaml = test::kBumpScenario;
  const Recording r = record(make_model(parse_scenario(yaml, "bump.yaml")));
  int contacts = 0;
  for (const Event& e : r.events) contacts += e.kind == EventKind::contact;
  CHECK(contacts >= 1);
  CHECK(r.summary.contacts == contacts);
  CHECK(r.summary.min_clearance <= contact_tolerance(0.2));  // touching, per FCL
  CHECK(r.summary.min_clearance > -0.02);    // Bullet keeps penetration small
  CHECK(r.summary.min_separation > 0.38);
  CHECK(r.summary.error_final.value() < 1e-3);  // it still got there
}

TEST_CASE("the same scenario gives the identical trajectory twice", "[simulation]") {
  const Recording a = record(make_model(paper({{"duration=8"}})));
  const Recording b = record(make_model(paper({{"duration=8"}})));
  REQUIRE(a.p.size() == b.p.size());
  bool identical = true;
  for (std::size_t k = 0; k < a.p.size(); ++k) {
    for (std::size_t i = 0; i < a.p[k].size(); ++i) identical = identical && a.p[k][i] == b.p[k][i];
  }
  CHECK(identical);
}

TEST_CASE("the tick after T uses gain a: u is finite and continuous there", "[simulation]") {
  const Model m = make_model(paper());
  const Recording r = record(m);
  REQUIRE(r.summary.control_jump_at_T);
  CHECK(std::isfinite(*r.summary.control_jump_at_T));
  CHECK(*r.summary.control_jump_at_T < 1e-5);
  CHECK(m.tick_at_T == 5000);
  CHECK(r.summary.ticks == 6000);
  CHECK(r.summary.steps == 12000);
}

TEST_CASE("step(model, state) drives the same loop as simulate()", "[simulation]") {
  const Model m = make_model(paper({{"duration=1"}}));
  State s(m);
  const long steps = m.ticks * m.steps_per_tick;
  for (long k = 0; k < steps; ++k) step(m, s);
  control_tick(m, s);  // the tick at t = 1 s
  const Recording r = record(m);
  REQUIRE(r.p.size() == static_cast<std::size_t>(m.ticks + 1));
  CHECK(s.t == Approx(1.0));
  CHECK(s.tick == m.ticks + 1);
  CHECK(max_gap(s.p_W, r.p.back()) == 0.0);  // bit for bit
  CHECK((s.u[2] - r.u.back()[2]).norm() == 0.0);
}

using test::Observed;
using test::observe;

TEST_CASE("two threads give every tick bit-identical to one thread", "[simulation][threads]") {
  // Disturbances with white noise and an impulse (wind), moving leaders (convoy), occlusion with
  // switching (its line-of-sight queries read the Bullet world the worker steps), contacts and
  // mixed bodies (mixed_team), unicycles beside an omni robot (mixed_dynamics), and the paper.
  for (const char* name : {"paper_square", "wind", "convoy", "occlusion_30", "mixed_team", "mixed_dynamics"}) {
    INFO(name);
    const Model m = make_model(load_scenario(test::source_path(std::string("scenarios/") + name + ".yaml"),
                                             {{"duration=3"}}));
    const Observed a = observe(m, 1), b = observe(m, 2);
    REQUIRE(a.p.size() == static_cast<std::size_t>(m.ticks + 1));
    REQUIRE(b.p.size() == a.p.size());
    CHECK(test::differing_ticks(a, b) == 0);
    REQUIRE(a.events.size() == b.events.size());
    for (std::size_t e = 0; e < a.events.size(); ++e) {
      CHECK(a.events[e].kind == b.events[e].kind);
      CHECK(a.events[e].t == b.events[e].t);
      CHECK(a.events[e].value == b.events[e].value);
    }
    CHECK(a.summary.steps == b.summary.steps);
    CHECK(a.summary.disturbance_impulse_total == b.summary.disturbance_impulse_total);
    CHECK(a.summary.error_final == b.summary.error_final);
    CHECK(a.summary.readings == b.summary.readings);
  }
}

namespace {
// A generated triangular lattice plus, for every graph edge a -> b, the edge a -> c to the robot
// c beyond b on the same line (when there is one): its line of sight passes through b's body, so
// most are occluded and a few, with the start offsets, are not.
Scenario occluded_lattice(int robots, int dimension) {
  GenerateOptions g;
  g.robots = robots;
  g.dimension = dimension;
  g.leaders = robots / 100;
  Scenario sc = parse_scenario(generate_scenario(g), "lattice.yaml");
  std::map<std::array<long, 3>, int> at;
  const auto key = [](const Vec3& p) {
    return std::array<long, 3>{std::lround(p.x() * 100), std::lround(p.y() * 100), std::lround(p.z() * 100)};
  };
  for (std::size_t i = 0; i < sc.robots.size(); ++i) at[key(sc.robots[i].target_W)] = static_cast<int>(i);
  std::set<std::pair<int, int>> have;
  for (const Edge& e : sc.edges) have.insert({std::min(e.i, e.j), std::max(e.i, e.j)});
  const std::vector<Edge> lattice = sc.edges;
  for (const Edge& e : lattice) {
    for (const auto& [a, b] : {std::pair{e.i, e.j}, std::pair{e.j, e.i}}) {
      const auto c = at.find(key(2 * sc.robots[b].target_W - sc.robots[a].target_W));
      if (c == at.end() || !have.insert({std::min(a, c->second), std::max(a, c->second)}).second) continue;
      sc.edges.push_back({a, c->second});
    }
  }
  sc.sensing.present = true;
  sc.sensing.occlusion = true;
  sc.sensing.fov_deg = 300;  // some edges out of view: their line of sight is never asked
  sc.duration = 0.5;
  return sc;
}
}  // namespace

TEST_CASE("two threads give every tick of a large occluded team bit-identical to one thread",
          "[simulation][threads]") {
  // Large enough that the camera splits its classification over both threads (its edges across
  // the split decided after the first half's, as on one thread), in 2-D and 3-D.
  for (const int dimension : {2, 3}) {
    INFO("d = " << dimension);
    const Model m = make_model(occluded_lattice(dimension == 2 ? 600 : 700, dimension));
    REQUIRE(m.formation.followers.size() >= kCameraSplitFollowers);
    struct Sensed {
      std::vector<std::vector<std::vector<Measurement>>> measured;
      std::vector<long> occluded, fov, readings, changes;
    };
    const auto run = [&m](int threads, Observed& o, Sensed& se) {
      RunControl ctl;
      ctl.threads = threads;
      ctl.on_tick = [&](const Model&, const State& s) {
        o.p.push_back(s.p_W);
        o.u.push_back(s.u);
        o.events.insert(o.events.end(), s.events.begin(), s.events.end());
        se.measured.push_back(s.measured());
        se.occluded.push_back(s.sensed().missing_occluded);
        se.fov.push_back(s.sensed().missing_fov);
        se.readings.push_back(s.sensed().readings);
        se.changes.push_back(static_cast<long>(s.sensed().changes.size()));
      };
      o.summary = simulate(m, ctl);
    };
    Observed a, b;
    Sensed sa, sb;
    run(1, a, sa);
    run(2, b, sb);
    REQUIRE(a.p.size() == static_cast<std::size_t>(m.ticks + 1));
    REQUIRE(b.p.size() == a.p.size());
    // Occlusion really decides edges: hidden and seen ones at every tick, and some change.
    CHECK(sa.occluded.front() > static_cast<long>(m.formation.followers.size()));
    CHECK(sa.fov.front() > 0);
    CHECK(sa.readings.front() > sa.occluded.front());
    CHECK(a.summary.edge_changes > 0);
    std::size_t differing = 0;
    for (std::size_t k = 0; k < a.p.size(); ++k) {
      differing += a.p[k] != b.p[k] || a.u[k] != b.u[k] || sa.measured[k] != sb.measured[k] ||
                   sa.occluded[k] != sb.occluded[k] || sa.fov[k] != sb.fov[k] || sa.readings[k] != sb.readings[k] ||
                   sa.changes[k] != sb.changes[k];
    }
    CHECK(differing == 0);
    CHECK(a.events.size() == b.events.size());
    CHECK(a.summary.missing_occluded == b.summary.missing_occluded);
    CHECK(a.summary.edge_changes == b.summary.edge_changes);
    CHECK(a.summary.error_final == b.summary.error_final);
  }
}

TEST_CASE("two threads give every tick of a 5 000-robot team bit-identical to one thread", "[simulation][threads]") {
  // Enough followers that the ideal sensor and the law split them over both threads
  // (kIdealSplitFollowers); the finite-time law with a finish (memory per follower), and the
  // tracking law (an integrator per follower).
  GenerateOptions g;
  g.robots = 5000;
  g.leaders = 50;
  for (const char* law : {kFiniteTimeLaw, kTrackingLaw}) {
    INFO(law);
    Scenario sc = parse_scenario(generate_scenario(g), "lattice.yaml");
    sc.duration = 0.2;
    sc.controller.law = law;
    if (sc.finite_time()) sc.controller.finish = Finish::chebyshev;
    const Model m = make_model(std::move(sc));
    REQUIRE(m.formation.followers.size() >= kIdealSplitFollowers);
    REQUIRE(m.law->concurrent());
    const Observed a = observe(m, 1), b = observe(m, 2);
    REQUIRE(a.p.size() == static_cast<std::size_t>(m.ticks + 1));
    REQUIRE(b.p.size() == a.p.size());
    CHECK(test::differing_ticks(a, b) == 0);
    CHECK(a.summary.error_final == b.summary.error_final);
    CHECK(a.summary.error_final < a.summary.error_initial);  // the team did move toward its targets
  }
}

TEST_CASE("an observer that throws under two threads stops the run at that tick", "[simulation][threads]") {
  const Model m = make_model(paper({{"duration=2"}}));
  RunControl ctl;
  ctl.threads = 2;
  long calls = 0;
  ctl.on_tick = [&calls](const Model&, const State& s) {
    ++calls;
    if (s.tick - 1 == 37) throw std::runtime_error("refused");
  };
  CHECK_THROWS_WITH(simulate(m, ctl), "refused");
  CHECK(calls == 38);  // ticks 0 .. 37: none after the one that failed
  // The worker was joined: the same model runs again, to the end.
  ctl.on_tick = nullptr;
  CHECK(simulate(m, ctl).ticks == m.ticks);
}

TEST_CASE("threads = 0 runs Bullet beside the monitor only for large teams", "[simulation][threads]") {
  const Model small = make_model(paper({{"duration=1"}}));
  CHECK(resolve_threads(small, 0) == 1);
  CHECK(resolve_threads(small, 1) == 1);
  CHECK(resolve_threads(small, 2) == 2);
  GenerateOptions g;
  g.robots = kAutoThreadsRobots;
  const Model large = make_model(parse_scenario(generate_scenario(g), "lattice.yaml"));
  CHECK(resolve_threads(large, 0) == (usable_cores() >= 2 ? 2 : 1));
  CHECK(resolve_threads(large, 1) == 1);
}

// ---- Issue #23: commands at the edge of the double range, laws that return NaN ----------------

namespace {
// A law of a test's own: every follower gets `u` from `from` on (zero before).
class FixedLaw final : public ControlLaw {
 public:
  FixedLaw(Vec3 u, double from) : u_(u), from_(from) {}
  Vec3 command(int, std::span<const Measurement>, double t) const override { return t >= from_ ? u_ : Vec3::Zero(); }

 private:
  Vec3 u_;
  double from_;
};

Model fixed_law_model(const Vec3& u, double from, std::vector<Override> sets) {
  static int laws = 0;
  const std::string name = "test_fixed_" + std::to_string(++laws);
  register_law(name, [u, from](const LawDesign&) { return std::make_unique<FixedLaw>(u, from); });
  sets.push_back({"controller.law=" + name});
  return make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"), sets));
}
}  // namespace

TEST_CASE("regression: a 1e200 m/s command with max_speed moves the robot at max_speed in its direction",
          "[simulation][numerics]") {
  // ||(1e200, -1e200)|| overflows to inf: the cap's scale cap / inf was 0 and the robots stopped.
  const Model m = fixed_law_model(Vec3(1e200, -1e200, 0), 0, {{"duration=1"}, {"robots.F1.max_speed=0.5"},
                                                             {"robots.F2.max_speed=0.5"}});
  State st(m);
  for (int k = 0; k < 200; ++k) step(m, st);  // 1 s
  for (int i : {2, 3}) {
    INFO(m.scenario.robots[i].name);
    const Vec3 moved = st.p_W[i] - m.scenario.robots[i].start_W;
    CHECK(moved.norm() == Approx(0.5).margin(0.02));        // 1 s at 0.5 m/s, less the motor's lag
    CHECK(moved.x() == Approx(-moved.y()).epsilon(1e-6));   // along (1, -1)
    CHECK(st.v_cmd_W[i].norm() == Approx(0.5).epsilon(1e-12));
  }
  const Summary s = simulate(m);
  CHECK(s.status == RunStatus::completed);
  // ||u|| stacked over both followers: 2e200, not inf (nor null in summary.json).
  CHECK(s.max_control_norm == Approx(2e200).epsilon(1e-12));
}

TEST_CASE("regression: a numerical failure never reports convergence", "[simulation][numerics]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SECTION("NaN from the first tick: no finite error at all") {
    const Summary s = simulate(fixed_law_model(Vec3(nan, 0, 0), 0, {{"duration=1"}}));
    CHECK(s.status == RunStatus::numerical_failure);
    CHECK_FALSE(s.convergence_time.has_value());  // was 0.0
    CHECK_FALSE(s.error_final.has_value());       // was 0.0
  }
  SECTION("at the targets (error 0 <= tolerance) until the law returns NaN at t = 0.5 s") {
    const Summary s = simulate(fixed_law_model(Vec3(nan, 1, 0), 0.5,
                                               {{"duration=1"}, {"robots.F1.start=[1, -4]"}, {"robots.F2.start=[5, -4]"}}));
    CHECK(s.status == RunStatus::numerical_failure);
    CHECK(s.sim_seconds == Approx(0.49));
    CHECK_FALSE(s.convergence_time.has_value());  // was 0.0: "converged" from the start
    REQUIRE(s.error_final.has_value());
    CHECK(*s.error_final == Approx(0).margin(1e-9));  // the last finite error, at t = 0.49 s
  }
}

namespace {

// The paper's finite-time law, which throws Interrupted at its call number `at` (0-based).
class InterruptingLaw final : public ControlLaw {
 public:
  InterruptingLaw(const Scenario& sc, long at)
      : law_(make_law("finite_time", law_design(sc, build_formation(sc)))), at_(at) {}
  Vec3 command(int slot, std::span<const Measurement> measured, double t) const override {
    if (calls_++ == at_) throw Interrupted();
    return law_->command(slot, measured, t);
  }

 private:
  std::unique_ptr<ControlLaw> law_;
  long at_;
  mutable long calls_ = 0;
};

}  // namespace

TEST_CASE("regression: a law that throws Interrupted ends the run interrupted at the last whole tick",
          "[simulation][threads]") {
  const Scenario sc = paper({{"duration=2"}});
  std::vector<double> whole;  // the error of every tick of the uninterrupted run
  RunControl plain;
  plain.on_tick = [&whole](const Model&, const State& s) { whole.push_back(s.error); };
  simulate(make_model(sc), plain);
  for (const int threads : {1, 2}) {
    INFO("threads " << threads);
    ModelOptions opt;
    opt.law = std::make_shared<InterruptingLaw>(sc, 2 * 57 + 1);  // 2 followers: tick 57's second call
    const Model m = make_model(sc, opt);
    RunControl ctl;
    ctl.threads = threads;
    std::vector<double> seen;
    ctl.on_tick = [&seen](const Model&, const State& s) { seen.push_back(s.error); };
    const Summary s = simulate(m, ctl);
    CHECK(s.status == RunStatus::interrupted);
    CHECK(s.ticks == 56);  // ticks 0..56 stand; tick 57 is dropped half-computed
    CHECK(s.sim_seconds == Approx(0.56));
    REQUIRE(seen.size() == 57);
    CHECK(std::equal(seen.begin(), seen.end(), whole.begin()));
    CHECK(s.error_final == whole[56]);
  }
  // At tick 0 no tick stands: the exception reaches the caller.
  ModelOptions opt;
  opt.law = std::make_shared<InterruptingLaw>(sc, 1);
  CHECK_THROWS_AS(simulate(make_model(sc, opt)), Interrupted);
}
