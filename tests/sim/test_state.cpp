// The State is a value: snapshots restore bit for bit, a State outlives the Model object it was
// made from (it holds no pointer into it), reset() starts over.
#include <catch2/catch.hpp>

#include <memory>
#include <stdexcept>
#include <string>

#include "bfsim/sim/simulate.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

Model paper(const std::vector<Override>& sets = {}) {
  return make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"), sets));
}

void run_steps(const Model& m, State& s, long n) {
  for (long k = 0; k < n; ++k) step(m, s);
}

// Everything a State holds that a user can see, compared exactly.
bool same(const State& a, const State& b) {
  return a.step == b.step && a.tick == b.tick && a.t == b.t && a.p_W == b.p_W && a.v_W == b.v_W &&
         a.u == b.u && a.v_cmd_W == b.v_cmd_W && a.saturated == b.saturated && a.error == b.error &&
         a.events == b.events && a.sensor == b.sensor && a.rng == b.rng &&
         a.clearance.min_separation == b.clearance.min_separation &&
         a.clearance.min_clearance == b.clearance.min_clearance;
}

}  // namespace

TEST_CASE("snapshot, run on, restore, run on: bit-identical", "[state]") {
  const Model m = paper();
  State s(m);
  run_steps(m, s, 2 * 200 + 7);  // t = 2.035 s, mid control period
  const State snapshot = s;       // a copy: values only, no physics engine
  run_steps(m, s, 3 * 200);
  const State first = s;

  s = snapshot;  // restore
  REQUIRE(same(s, snapshot));
  run_steps(m, s, 3 * 200);
  CHECK(same(s, first));
  CHECK(s.p_W == first.p_W);  // bit for bit after 3 s from the restored snapshot

  // The snapshot itself was not changed by the runs.
  State again = snapshot;
  run_steps(m, again, 3 * 200);
  CHECK(same(again, first));
}

TEST_CASE("snapshots restore bit for bit through contacts, motor saturation and events", "[state]") {
  // F is steered through L1 (as in the collision test): contacts and saturations happen after
  // the first snapshot, and are going on at the second.
  const std::string& yaml = test::kBumpScenario;
  const Model m = make_model(parse_scenario(yaml, "bump.yaml"));
  auto max_gap = [](const State& x, const State& y) {
    double gap = 0;
    for (std::size_t i = 0; i < x.p_W.size(); ++i) gap = std::max(gap, (x.p_W[i] - y.p_W[i]).norm());
    return gap;
  };
  SECTION("snapshot before the contact: bit for bit") {
    State s(m);
    run_steps(m, s, 50);  // t = 0.25 s; the contact begins at 0.45 s
    const State snapshot = s;
    long contacts = 0;
    for (long k = 0; k < 1400; ++k) {
      step(m, s);
      for (const Event& e : s.events) contacts += e.kind == EventKind::contact;
    }
    REQUIRE(contacts >= 1);  // the interval really has contacts
    const State first = s;
    s = snapshot;
    run_steps(m, s, 1400);
    CHECK(max_gap(s, first) == 0.0);
    CHECK(same(s, first));
  }
  SECTION("snapshot during the contact: Bullet's warm start is a cache, not State") {
    // Bullet's contact solver warm-starts from the impulses of its cached contact points, which
    // live in the physics engine (rebuilt from the State's values), not in the State: a State
    // restored in mid-contact solves its first contact steps cold, so it agrees to within the
    // contact solver's tolerance, not necessarily bit for bit.
    State s(m);
    run_steps(m, s, 100);  // t = 0.5 s, touching L1
    REQUIRE(!s.clearance.contacts.empty());
    const State snapshot = s;
    run_steps(m, s, 1200);
    const State first = s;
    s = snapshot;
    run_steps(m, s, 1200);
    CHECK(max_gap(s, first) < 1e-6);  // measured: 0 here, but bfsim does not promise it
  }
}

TEST_CASE("a State outlives the Model object it was made from", "[state]") {
  // Build a State, move the Model, free the old one: the State reads nothing of it (ASan in CI
  // would catch a read of freed memory).
  auto original = std::make_unique<Model>(paper({{"duration=2"}}));
  State s(*original);
  run_steps(*original, s, 50);
  const Model moved = std::move(*original);
  original.reset();
  run_steps(moved, s, 250);
  State reference(moved);
  run_steps(moved, reference, 300);
  CHECK(same(s, reference));
}

TEST_CASE("reset() returns a State to t = 0 and the same run follows", "[state]") {
  const Model m = paper();
  State s(m);
  const State fresh = s;
  run_steps(m, s, 123);
  s.reset(m);
  CHECK(same(s, fresh));
  CHECK(s.t == 0);
  CHECK(s.p_W[2] == m.scenario.robots[2].start_W);
}

TEST_CASE("two States of one Model step independently", "[state]") {
  const Model m = paper();
  State a(m), b(m);
  run_steps(m, a, 300);
  run_steps(m, b, 100);
  run_steps(m, b, 200);
  CHECK(same(a, b));
}

TEST_CASE("regression: a State of another Model is refused, also of as many robots", "[state]") {
  const Model m = paper();
  const Model other = paper({{"controller.T=30"}});  // the same four robots, another Model
  State s(other);
  CHECK_THROWS_AS(step(m, s), std::invalid_argument);
  CHECK_THROWS_WITH(step(m, s), Catch::Contains("step: the State was made for another Model"));
  CHECK_THROWS_AS(control_tick(m, s), std::invalid_argument);
  CHECK_THROWS_AS(physics_step(m, s), std::invalid_argument);
  CHECK_THROWS_AS(simulate(m, s), std::invalid_argument);
  State of_m(m);
  CHECK_THROWS_AS(step(paper(), of_m), std::invalid_argument);  // built twice: two models
  CHECK(s.step == 0);
  // A model whose F1 is a leader: 4 robots, one follower (stepping its State with m crashed).
  std::string text = test::read_text(test::source_path("scenarios/paper_square.yaml"));
  const std::string f1 = "{name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1]}";
  REQUIRE(text.find(f1) != std::string::npos);
  text.replace(text.find(f1), f1.size(), "{name: F1, role: leader, start: [-1.5, -2]}");
  const Model one_follower = make_model(parse_scenario(text, "one_follower.yaml"));
  REQUIRE(one_follower.formation.n == m.formation.n);
  State t(one_follower);
  CHECK_THROWS_AS(step(m, t), std::invalid_argument);
  // A copy of the Model is the same model; a copy of the State belongs to it too.
  const Model copy = m;
  State mine(m);
  step(copy, mine);
  State snapshot = mine;
  step(m, snapshot);
  CHECK(snapshot.step == 2);
}
