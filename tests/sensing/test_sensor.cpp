// The sensing stage: the ideal bearing sensor gives every graph neighbour's exact bearing with
// its g*, holds the last reading when robots coincide, and keeps its memory in a SensorState.
#include <catch2/catch.hpp>

#include "bfsim/model/model.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {
Model paper() { return make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"))); }
}  // namespace

TEST_CASE("the ideal sensor measures every neighbour exactly, with g* of the edge", "[sensing]") {
  const Model m = paper();
  const Formation& f = m.formation;
  SensorState st = m.sensor->initial_state(f);
  RandomStreams rng(0);
  SenseOutput out;
  std::vector<Vec3> p = f.p0_W;
  SenseInput in;
  in.p_W = &p;
  m.sensor->sense(f, in, st, rng, out);
  REQUIRE(out.measured.size() == f.followers.size());
  CHECK(out.undefined.empty());
  for (std::size_t slot = 0; slot < f.followers.size(); ++slot) {
    const int i = f.followers[slot];
    REQUIRE(out.measured[slot].size() == f.neighbors[i].size());
    for (std::size_t k = 0; k < f.neighbors[i].size(); ++k) {
      const Measurement& ms = out.measured[slot][k];
      CHECK(ms.neighbour == f.neighbors[i][k].j);
      REQUIRE(ms.g);
      CHECK((ms.g->g() - (p[ms.neighbour] - p[i]).normalized()).norm() < 1e-15);
      CHECK((ms.g_star.g() - (f.p_star_W[ms.neighbour] - f.p_star_W[i]).normalized()).norm() < 1e-15);
    }
  }
}

TEST_CASE("the bearing sensor holds its last reading when two robots coincide", "[sensing]") {
  const Model m = paper();
  const Formation& f = m.formation;
  SensorState st = m.sensor->initial_state(f);
  RandomStreams rng(0);
  SenseOutput out;
  std::vector<Vec3> p = f.p0_W;
  SenseInput in;
  in.p_W = &p;
  m.sensor->sense(f, in, st, rng, out);
  const auto before = out.measured;
  p[2] = p[0];  // F1 on top of L1
  m.sensor->sense(f, in, st, rng, out);
  REQUIRE(out.undefined.size() == 1);  // only F1 senses L1 (leaders sense nothing)
  CHECK(out.undefined[0] == std::make_pair(2, 0));
  // F1's bearing to L1 is the held one, and finite.
  const int slot = f.follower_slot[2];
  for (std::size_t k = 0; k < f.neighbors[2].size(); ++k) {
    if (f.neighbors[2][k].j == 0) {
      REQUIRE(out.measured[slot][k].g);
      CHECK((out.measured[slot][k].g->g() - before[slot][k].g->g()).norm() == 0.0);
    }
  }
}
