// prepare(): the Model and its first State, the State's physics world built beside the
// formation's eigen-checks (issue #16, start-up). The run from it must be the run from
// make_model + State(model), tick for tick and bit for bit, and the world must really be built.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/sim/prepare.hpp"
#include "bfsim/sim/simulate.hpp"
#include "bfsim/core/error.hpp"
#include "observe.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

void require_same(const test::Observed& a, const test::Observed& b) {
  REQUIRE(a.p.size() == b.p.size());
  REQUIRE(a.p.size() > 2);
  CHECK(test::differing_ticks(a, b) == 0);
  CHECK(a.events.size() == b.events.size());
  CHECK(a.summary.status == b.summary.status);
  CHECK(a.summary.error_final == b.summary.error_final);
  CHECK(a.summary.min_separation == b.summary.min_separation);
  CHECK(a.summary.contacts == b.summary.contacts);
  CHECK(a.summary.readings == b.summary.readings);
  CHECK(a.summary.edge_changes == b.summary.edge_changes);
}

// The run from prepare()'s State (its world built beside the checks) against the run from
// make_model + a fresh State, on `threads` threads each.
void check_prepared_run(const Scenario& sc, int threads) {
  Prepared p = prepare(sc, {}, 2);
  REQUIRE(p.state.world_built());  // built beside make_model, not at the first tick
  CHECK(p.state.tick == 0);
  CHECK(p.state.step == 0);
  const test::Observed prepared = test::observe(p.model, threads, &p.state);
  const Model m = make_model(sc);
  {
    const State fresh(m);
    CHECK_FALSE(fresh.world_built());
    CHECK(fresh.p_W == State(p.model).p_W);
  }
  require_same(prepared, test::observe(m, threads));
}

Scenario shipped(const std::string& name, double duration) {
  Scenario sc = load_scenario(test::source_path("scenarios/" + name));
  sc.duration = duration;
  return sc;
}

}  // namespace

TEST_CASE("prepare: a 600-robot lattice run from the prepared world is the plain run bit for bit",
          "[prepare][sim]") {
  GenerateOptions g;
  g.robots = 600;
  Scenario sc = parse_scenario(generate_scenario(g), "lattice_600.yaml");
  sc.duration = 0.3;
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    check_prepared_run(sc, threads);
  }
}

TEST_CASE("prepare: moving leaders start with their path velocity in the prepared world too",
          "[prepare][sim][motion]") {
  // convoy: leaders on paths, so State(m) gives them v_W != 0 at t = 0 and the world built beside
  // the checks must have been given the same.
  const Scenario sc = shipped("convoy.yaml", 1.0);
  REQUIRE(sc.leaders_move());
  Prepared p = prepare(sc, {}, 2);
  bool leader_moves = false;
  for (int i = 0; i < sc.n(); ++i) {
    if (sc.robots[i].role == Role::leader && p.state.v_W[i].norm() > 0) leader_moves = true;
  }
  CHECK(leader_moves);
  check_prepared_run(sc, 1);
}

TEST_CASE("prepare: a camera with occlusion and a 3-D team, prepared and plain, bit for bit",
          "[prepare][sim][camera]") {
  check_prepared_run(shipped("occlusion_30.yaml", 2.0), 2);
  check_prepared_run(shipped("tetra_3d.yaml", 2.0), 1);
}

TEST_CASE("prepare: one thread, or a small team on auto, leaves the world to the first tick",
          "[prepare][sim]") {
  const Scenario sc = shipped("paper_square.yaml", 1.0);
  CHECK_FALSE(prepare(sc, {}, 1).state.world_built());
  CHECK_FALSE(prepare(sc, {}, 0).state.world_built());  // 4 robots < kPrepareWorldRobots
  CHECK(prepare(sc, {}, 2).state.world_built());
  GenerateOptions g;
  g.robots = 600;
  const Scenario big = parse_scenario(generate_scenario(g), "lattice_600.yaml");
  CHECK_FALSE(prepare(big, {}, 1).state.world_built());
  if (usable_cores() >= 2) CHECK(prepare(big, {}, 0).state.world_built());
}

TEST_CASE("regression: prepare of a non-unique formation refuses it as make_model does",
          "[prepare][sim]") {
  // The world's thread is still running when the model throws: it must be joined, and the
  // message must be make_model's.
  const Scenario sc = shipped("square_nonunique.yaml", 1.0);
  std::string plain, prepared;
  try {
    (void)make_model(sc);
  } catch (const InputError& e) {
    plain = e.what();
  }
  try {
    (void)prepare(sc, {}, 2);
  } catch (const InputError& e) {
    prepared = e.what();
  }
  REQUIRE_FALSE(plain.empty());
  CHECK(prepared == plain);
  ModelOptions allow;
  allow.allow_nonunique = true;
  CHECK(prepare(sc, allow, 2).state.world_built());
}

TEST_CASE("simulate refuses a State that has already run", "[prepare][sim]") {
  const Model m = make_model(shipped("paper_square.yaml", 1.0));
  State s(m);
  step(m, s);
  CHECK_THROWS_AS(simulate(m, s), std::invalid_argument);
  State fresh(m);
  CHECK(simulate(m, fresh).status == RunStatus::completed);
  CHECK(fresh.tick == m.ticks + 1);  // ticks 0 .. ticks were taken
}
