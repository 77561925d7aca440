// obstacles: and arena: (src/scenario/read_obstacles.cpp, obstacles.cpp): read as written,
// resolved into static bodies, and written back into scenario.yaml so a rerun reads the same.
#include <catch2/catch.hpp>

#include <cmath>

#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

const std::string kRoom =
    "name: room\ndimension: 2\nduration: 2\n"
    "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 5, tick: 0.01}\n"
    "collision: {gamma: 0.5, radius: 0.2}\ngraph: complete\nrobots:\n"
    "  - {name: L1, role: leader, start: [0, 0]}\n"
    "  - {name: L2, role: leader, start: [4, 0]}\n"
    "  - {name: F1, role: follower, start: [2, -3], target: [2, -2]}\n"
    "obstacles:\n"
    "  - {name: wall, shape: box, position: [3, 2], size: [0.2, 4, 0.5], yaw_deg: 30}\n"
    "  - {name: pillar, shape: cylinder, position: [0, 3], radius: 0.3}\n"
    "  - {name: post, shape: cylinder, position: [-2, 3], radius: 0.1, height: 2}\n"
    "  - {name: rock, shape: mesh, mesh: ../assets/meshes/quadrotor.obj, position: [5, 5]}\n"
    "arena: {min: [-10, -8], max: [10, 9]}\n";

}  // namespace

TEST_CASE("obstacles and arena are read as written and resolved into static bodies", "[obstacles][scenario]") {
  // The mesh path is relative to the scenario file's folder.
  const Scenario sc = parse_scenario(kRoom, test::source_path("scenarios/room.yaml"));
  REQUIRE(sc.obstacles.size() == 4u);
  CHECK(sc.obstacles[0].shape == Shape::box);
  CHECK(sc.obstacles[0].size == Vec3(0.2, 4, 0.5));
  CHECK(sc.obstacles[0].yaw_deg == 30);
  CHECK(!sc.obstacles[1].height);
  CHECK(*sc.obstacles[2].height == 2);
  CHECK(sc.obstacles[3].mesh.find("/assets/meshes/quadrotor.obj") != std::string::npos);
  CHECK(sc.arena.present);

  const std::vector<StaticBody> b = static_bodies(sc);
  REQUIRE(b.size() == 8u);  // four obstacles, four walls
  CHECK(b[0].yaw == Approx(M_PI / 6).epsilon(1e-15));
  CHECK(b[1].shape.height == kObstacleHeight);
  CHECK(b[2].shape.height == 2);
  CHECK(b[3].shape.mesh != nullptr);
  // The walls' inner faces lie on the region's edges: x = -10, 10; y = -8, 9.
  CHECK(b[4].name == "arena_xmin");
  CHECK(b[4].position_W.x() + b[4].shape.size.x() / 2 == Approx(-10));
  CHECK(b[5].position_W.x() - b[5].shape.size.x() / 2 == Approx(10));
  CHECK(b[6].position_W.y() + b[6].shape.size.y() / 2 == Approx(-8));
  CHECK(b[7].position_W.y() - b[7].shape.size.y() / 2 == Approx(9));
  CHECK(b[7].shape.size.x() == Approx(20 + 2 * kArenaWall));  // the corners closed
  CHECK(static_body_names(sc) ==
        std::vector<std::string>{"wall", "pillar", "post", "rock", "arena_xmin", "arena_xmax", "arena_ymin", "arena_ymax"});
}

TEST_CASE("obstacles and arena round-trip through scenario.yaml", "[obstacles][scenario]") {
  const Scenario sc = parse_scenario(kRoom, test::source_path("scenarios/room.yaml"));
  const std::string once = scenario_yaml(sc);
  CHECK(once.find("obstacles:") != std::string::npos);
  CHECK(once.find("arena: {min: [-10, -8], max: [10, 9]}") != std::string::npos);
  const Scenario again = parse_scenario(once, "/elsewhere/scenario.yaml");  // absolute mesh path kept
  CHECK(scenario_yaml(again) == once);
  REQUIRE(again.obstacles.size() == sc.obstacles.size());
  for (std::size_t k = 0; k < sc.obstacles.size(); ++k) {
    const ObstacleSpec &a = sc.obstacles[k], &b = again.obstacles[k];
    CHECK(a.name == b.name);
    CHECK(a.shape == b.shape);
    CHECK(a.position_W == b.position_W);
    CHECK(a.yaw_deg == b.yaw_deg);
    CHECK(a.size == b.size);
    CHECK(a.radius == b.radius);
    CHECK(a.height == b.height);
    CHECK(a.mesh == b.mesh);
  }
  CHECK(again.arena.min_W == sc.arena.min_W);
  CHECK(again.arena.max_W == sc.arena.max_W);
  // A scenario without either writes neither.
  const std::string plain = scenario_yaml(parse_scenario(kRoom.substr(0, kRoom.find("obstacles:")), "p.yaml"));
  CHECK(plain.find("obstacles") == std::string::npos);
  CHECK(plain.find("arena") == std::string::npos);
}

TEST_CASE("a bad obstacle field is located at its line", "[obstacles][scenario]") {
  const std::string bad = test::edit(kRoom, "radius: 0.3}", "radius: 0}");
  try {
    (void)parse_scenario(bad, "r.yaml");
    FAIL("accepted a zero radius");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("r.yaml:13:") == 0);
    CHECK(std::string(e.what()).find("obstacles.pillar.radius: must be > 0") != std::string::npos);
  }
}
