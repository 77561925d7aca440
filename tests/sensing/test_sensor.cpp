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

TEST_CASE("the sensor table: the camera for a sensing block, the ideal sensor otherwise", "[sensing]") {
  Scenario sc = load_scenario(test::source_path("scenarios/paper_square.yaml"));
  CHECK(std::string(sensor_entry_for(sc).name) == "ideal");
  CHECK(dynamic_cast<const IdealBearingSensor*>(make_model(sc).sensor.get()) != nullptr);
  sc.sensing.present = true;
  CHECK(std::string(sensor_entry_for(sc).name) == "camera");
  CHECK(dynamic_cast<const CameraSensor*>(make_model(sc).sensor.get()) != nullptr);
  // The last entry takes any scenario (make_sensor() never runs out of entries); names are unique.
  const auto all = sensor_models();
  REQUIRE(!all.empty());
  CHECK(all.back().selects(sc));
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = a + 1; b < all.size(); ++b) CHECK(std::string(all[a].name) != all[b].name);
  }
}

TEST_CASE("a body-frame reading rotated by the robot's heading is the world bearing", "[sensing][frame]") {
  // A robot at heading 30 deg sees a neighbour at world bearing 75 deg: in its body frame 45 deg.
  const double deg = std::acos(-1.0) / 180;
  const double psi = 30 * deg;
  const Bearing g_B = *Bearing::from_unit(Vec3(std::cos(45 * deg), std::sin(45 * deg), 0));
  const Bearing g_W = body_to_world(g_B, planar_attitude(psi));
  CHECK(std::abs(g_W.g().x() - std::cos(75 * deg)) < 1e-15);
  CHECK(std::abs(g_W.g().y() - std::sin(75 * deg)) < 1e-15);
  CHECK(g_W.g().z() == 0.0);
  // d = 3: R_WB a rotation of 90 deg about x; body +y is world +z.
  Mat3 R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  CHECK((body_to_world(*Bearing::from_unit(Vec3::UnitY()), R).g() - Vec3::UnitZ()).norm() < 1e-15);

  // express_in_world(): every reading of each slot by that slot's attitude; g* and missing
  // readings untouched; a world-frame output is left bit for bit as it is.
  SenseOutput out;
  out.measured = {{{1, g_B, g_B}, {2, std::nullopt, g_B}}, {{0, g_B, g_B}}};
  const auto world_copy = out.measured;
  express_in_world(out);
  CHECK(out.measured == world_copy);
  out.frame = Frame::body;
  out.attitude_WB = {planar_attitude(psi), planar_attitude(-45 * deg)};
  express_in_world(out);
  CHECK(out.frame == Frame::world);
  CHECK((out.measured[0][0].g->g() - g_W.g()).norm() < 1e-15);
  CHECK(!out.measured[0][1].g);
  CHECK(out.measured[0][0].g_star == g_B);
  CHECK((out.measured[1][0].g->g() - Vec3::UnitX()).norm() < 1e-15);
  // Body-frame readings without one attitude per follower are a programming error, not a guess.
  out.frame = Frame::body;
  out.attitude_WB.pop_back();
  CHECK_THROWS_AS(express_in_world(out), std::logic_error);
}
