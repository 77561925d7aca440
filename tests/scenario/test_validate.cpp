// validate(), separate from reading: a Scenario built in C++ gets the same checks and the same
// problem text as one read from YAML, with the field path, and {source, 0, 0} for a location.
#include <catch2/catch.hpp>
#include <chrono>
#include <functional>

#include "bfsim/app/generate.hpp"
#include "bfsim/model/model.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "bfsim/scenario/validate.hpp"

using namespace bfsim;

namespace {

// The same scenario as the bad-input catalogue's base file (test_scenario.cpp).
const std::string kYaml =
    "name: t\n"
    "dimension: 2\n"
    "duration: 5\n"
    "controller:\n"
    "  law: finite_time\n"
    "  a: 2\n"
    "  b: 5\n"
    "  h: 6\n"
    "  T: 4\n"
    "  tick: 0.01\n"
    "collision:\n"
    "  gamma: 0.5\n"
    "  radius: 0.2\n"
    "graph: complete\n"
    "robots:\n"
    "  - {name: L1, role: leader, start: [0, 0]}\n"
    "  - {name: L2, role: leader, start: [4, 0]}\n"
    "  - {name: F1, role: follower, start: [0.5, -3.5], target: [0, -4]}\n";

Scenario built() {
  Scenario sc;
  sc.source = "built-in-cpp";
  sc.name = "t";
  sc.dimension = 2;
  sc.duration = 5;
  sc.controller.law = kFiniteTimeLaw;
  sc.controller.a = 2;
  sc.controller.b = 5;
  sc.controller.h = 6;
  sc.controller.T = 4;
  sc.controller.tick = 0.01;
  sc.collision.gamma = 0.5;
  sc.collision.radius = 0.2;
  auto robot = [](const char* name, Role role, Vec3 start, Vec3 target) {
    RobotSpec r;
    r.name = name;
    r.role = role;
    r.start_W = start;
    r.target_W = target;
    return r;
  };
  sc.robots.push_back(robot("L1", Role::leader, {0, 0, 0}, {0, 0, 0}));
  sc.robots.push_back(robot("L2", Role::leader, {4, 0, 0}, {4, 0, 0}));
  sc.robots.push_back(robot("F1", Role::follower, {0.5, -3.5, 0}, {0, -4, 0}));
  sc.complete_graph = true;
  sc.edges = {{0, 1}, {0, 2}, {1, 2}};
  return sc;
}

std::string edit(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return s;
}

struct Case {
  const char* what;
  std::function<void(Scenario&)> mutate;  // the bad value, in C++
  std::string yaml;                       // the same bad value, in a file
  const char* field;
  const char* problem;  // the exact problem text
};

std::vector<Case> cases() {
  const std::string y = kYaml;
  return {
      {"T zero", [](Scenario& s) { s.controller.T = 0; }, edit(y, "  T: 4", "  T: 0"),
       "controller.T", "must be > 0, got 0"},
      {"tick longer than T", [](Scenario& s) { s.controller.tick = 5; },
       edit(y, "  tick: 0.01", "  tick: 5"), "controller.tick", "tick 5 s is longer than T = 4 s"},
      {"a below the lower bound", [](Scenario& s) { s.controller.a = 1e-300; },
       edit(y, "  a: 2", "  a: 1e-300"), "controller.a", "must be >= 1e-09, got 1e-300"},
      {"unknown law", [](Scenario& s) { s.controller.law = "pid"; },
       edit(y, "law: finite_time", "law: pid"), "controller.law", nullptr},
      {"dimension 4", [](Scenario& s) { s.dimension = 4; }, edit(y, "dimension: 2", "dimension: 4"),
       "dimension", "must be 2 or 3, got 4"},
      {"coordinate out of range", [](Scenario& s) { s.robots[2].start_W.x() = 2e6; },
       edit(y, "start: [0.5, -3.5]", "start: [2e6, -3.5]"), "robots.F1.start[0]",
       "must be within +-1000000 (simulator limit), got 2000000"},
      {"S entry zero", [](Scenario& s) { s.robots[2].S = Vec3(1, 0, 1); },
       edit(y, "target: [0, -4]}", "target: [0, -4], S: [1, 0]}"), "robots.F1.S[1]",
       "diagonal entries must be > 0, got 0"},
      {"mass zero", [](Scenario& s) { s.robots[2].mass = 0; },
       edit(y, "target: [0, -4]}", "target: [0, -4], mass: 0}"), "robots.F1.mass",
       "must be > 0, got 0"},
      {"leader target differs", [](Scenario& s) { s.robots[1].target_W = Vec3(4, 1, 0); },
       edit(y, "start: [4, 0]}", "start: [4, 0], target: [4, 1]}"), "robots.L2.target",
       "a leader's target is its start (a moving leader: its position at t = 0)"},
      {"duplicate robot name", [](Scenario& s) { s.robots[1].name = "L1"; },
       edit(y, "name: L2", "name: L1"), "robots[1].name", "duplicate robot name 'L1'"},
      {"bad robot name", [](Scenario& s) { s.robots[2].name = "F 1"; },
       edit(y, "name: F1", "name: \"F 1\""), "robots[2].name",
       "robot names use letters, digits, '_', '-' or '.' (at most 64), got 'F 1'"},
      {"no leader",
       [](Scenario& s) {
         for (auto& r : s.robots) r.role = Role::follower;
       },
       edit(edit(y, "L1, role: leader", "L1, role: follower, target: [0, 0]"), "L2, role: leader",
            "L2, role: follower, target: [4, 0]"),
       "robots", "no leader: at least one robot needs role: leader"},
      {"targets overlap", [](Scenario& s) { s.robots[2].target_W = Vec3(3.9, 0, 0); },
       edit(y, "target: [0, -4]", "target: [3.9, 0]"), "robots.F1.target", nullptr},
      {"self-loop",
       [](Scenario& s) {
         s.complete_graph = false;
         s.edges = {{0, 2}, {2, 2}};
       },
       edit(y, "graph: complete", "graph: {edges: [[L1, F1], [F1, F1]]}"), "graph.edges[1]",
       "self-loop: robot 'F1' joined to itself"},
      {"duplicate edge",
       [](Scenario& s) {
         s.complete_graph = false;
         s.edges = {{0, 2}, {2, 0}};
       },
       edit(y, "graph: complete", "graph: {edges: [[L1, F1], [F1, L1]]}"), "graph.edges[1]",
       "duplicate edge between 'F1' and 'L1' (edges are undirected)"},
      {"tick not a multiple of the step", [](Scenario& s) { s.physics.step = 0.003; },
       y + "physics: {step: 0.003}\n", "controller.tick",
       "tick 0.01 s is not a whole multiple of physics.step 0.003 s"},
      {"motor faster than physics", [](Scenario& s) { s.physics.motor_tau = 0.001; },
       y + "physics: {motor_tau: 0.001}\n", "physics.motor_tau",
       "motor_tau 0.001 s is shorter than the physics step 0.005 s (the discrete motor would overshoot)"},
      {"record.every zero", [](Scenario& s) { s.record_every = 0; }, y + "record: {every: 0}\n",
       "record.every", "must be >= 1 (a stride in control ticks)"},
      {"negative expect count", [](Scenario& s) { s.expect.contacts_max = -1; },
       y + "expect: {contacts_max: -1}\n", "expect.contacts_max", "must be >= 0"},
      {"box size on a sphere", [](Scenario& s) { s.robots[2].size = Vec3(1, 1, 1); },
       edit(y, "target: [0, -4]}", "target: [0, -4], size: [1, 1, 1]}"), "robots.F1.size",
       "size is for shape: box (edge lengths)"},
  };
}

}  // namespace

TEST_CASE("validate: a Scenario built in C++ with valid values passes", "[validate]") {
  const Scenario sc = built();
  CHECK_NOTHROW(validate(sc));
  CHECK_NOTHROW(make_model(sc));
  // ... and the YAML twin reads to the same values and passes too.
  const Scenario y = parse_scenario(kYaml, "twin.yaml");
  CHECK(y.robots[2].target_W == sc.robots[2].target_W);
  CHECK(y.edges.size() == sc.edges.size());
  CHECK_FALSE(y.locations.empty());
  CHECK(sc.locations.empty());
}

TEST_CASE("validate: a C++-built Scenario gets the field path and the YAML reader's problem text",
          "[validate]") {
  int n = 0;
  for (const Case& c : cases()) {
    INFO(c.what);
    Scenario sc = built();
    c.mutate(sc);
    std::string cpp_problem, cpp_what;
    try {
      validate(sc);
      FAIL("validate() accepted it");
    } catch (const InputError& e) {
      CHECK(e.field() == c.field);
      CHECK(e.where().file == "built-in-cpp");
      CHECK(e.where().line == 0);
      if (c.problem) CHECK(e.problem() == c.problem);
      CHECK(std::string(e.what()) == "built-in-cpp: " + std::string(c.field) + ": " + e.problem());
      cpp_problem = e.problem();
      cpp_what = e.what();
    }
    // make_model() validates too, with the same message.
    try {
      (void)make_model(sc);
      FAIL("make_model() accepted it");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()) == cpp_what);
    }
    // The YAML reader says the same thing about the same value, with a line and column.
    try {
      (void)parse_scenario(c.yaml, "twin.yaml");
      FAIL("the reader accepted it");
    } catch (const InputError& e) {
      CHECK(e.field() == c.field);
      CHECK(e.problem() == cpp_problem);
      CHECK(e.where().file == "twin.yaml");
      CHECK(e.where().line > 0);
    }
    ++n;
  }
  CHECK(n >= 10);
}

TEST_CASE("validate: the reader records where fields were written, --set arguments included",
          "[validate]") {
  const Scenario sc = parse_scenario(kYaml, "loc.yaml", {{"controller.a=3"}});
  const auto t = sc.locations.find("controller.T");
  REQUIRE(t);
  CHECK(t->file == "loc.yaml");
  CHECK(t->line == 9);
  CHECK(t->column == 6);
  const auto s = sc.locations.find("robots.F1.start[1]");
  REQUIRE(s);
  CHECK(s->line == 18);
  const auto a = sc.locations.find("controller.a");
  REQUIRE(a);
  CHECK(a->file == "--set 'controller.a=3'");
  CHECK(a->column == 14);
  // A value made bad after reading is reported at the place the reader recorded.
  Scenario bad = sc;
  bad.controller.T = -1;
  try {
    validate(bad);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "loc.yaml:9:6: controller.T: must be > 0, got -1");
  }
  CHECK(sc.location_of("no.such.field").file == "loc.yaml");
  CHECK(sc.location_of("no.such.field").line == 0);
}

TEST_CASE("validate: C++-only mistakes (edge indices, an inconsistent complete graph)", "[validate]") {
  Scenario sc = built();
  sc.complete_graph = false;
  sc.edges = {{0, 2}, {1, 7}};
  CHECK_THROWS_WITH(validate(sc), "built-in-cpp: graph.edges[1]: robot index 7 is not below the "
                                  "number of robots, 3");
  sc = built();
  sc.edges.pop_back();
  CHECK_THROWS_WITH(validate(sc), "built-in-cpp: graph: a complete graph of 3 robots has 3 edges, got 2");
  sc = built();
  sc.edges.clear();
  sc.complete_graph = false;
  CHECK_THROWS_WITH(validate(sc), "built-in-cpp: graph.edges: the graph has no edges");
  sc = built();
  sc.controller.T = std::nan("");
  CHECK_THROWS_WITH(validate(sc), "built-in-cpp: controller.T: must be > 0, got nan");
  sc = built();
  sc.collision.gamma = std::nan("");
  CHECK_THROWS_WITH(validate(sc), "built-in-cpp: collision.gamma: must be a finite number, got nan");
}

TEST_CASE("regression: a team on the line x = 0 is spacing-checked in O(n log n), not O(n^2)",
          "[validate][attack]") {
  // The sweep ran along x only: 100 000 robots with x = 0 made it 5e9 distance checks.
  Scenario sc = built();
  sc.robots.clear();
  sc.edges.clear();
  sc.complete_graph = false;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    RobotSpec r;
    r.name = "R" + std::to_string(k);
    r.role = k < 2 ? Role::leader : Role::follower;
    r.start_W = Vec3(0, k, 0);
    r.target_W = Vec3(0, k + 0.5, 0);
    if (r.role == Role::leader) r.target_W = r.start_W;
    sc.robots.push_back(r);
    if (k > 0) sc.edges.push_back({k - 1, k});
  }
  sc.duration = 0.01;
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_NOTHROW(validate(sc));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
}

TEST_CASE("spacing on a 3 000-robot lattice: the binned pre-pass passes it, and an overlap is "
          "still reported as the sweep words it", "[validate]") {
  GenerateOptions g;
  g.robots = 3000;
  const std::string text = generate_scenario(g);
  Scenario sc = parse_scenario(text, "lattice.yaml");  // validated: no overlap
  const std::string later = sc.robots[2500].name, earlier = sc.robots[1000].name;
  for (const bool targets : {false, true}) {
    Scenario bad = sc;
    RobotSpec& r = bad.robots[2500];
    if (targets) {
      r.target_W = bad.robots[1000].target_W + Vec3(0, 0.25, 0);
    } else {
      r.start_W = bad.robots[1000].start_W + Vec3(0.25, 0, 0);
    }
    std::string what;
    try {
      validate(bad);
    } catch (const InputError& e) {
      what = e.what();
    }
    const std::string field = targets ? "target" : "start";
    const std::string want = ": robots." + later + "." + field + ": " + field + " is 0.25 m from robot '" +
                             earlier + "', closer than 2*radius = 0.4 m (the bodies would overlap)";
    CHECK(what.rfind("lattice.yaml:", 0) == 0);
    REQUIRE(what.size() > want.size());
    CHECK(what.substr(what.size() - want.size()) == want);
  }
}
