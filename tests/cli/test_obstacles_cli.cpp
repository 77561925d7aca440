// Obstacles and an arena end to end through build/bfsim (issue #25): walls hide bearings and stop
// robots, the clearance to them is measured exactly, `check` refuses a body inside one, and every
// bad obstacle field is one located exit-2 line.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sstream>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {

// Two static leaders and a follower; `extra` appends sections (obstacles:, arena:, sensing:).
std::string team(const std::string& follower, const std::string& extra, const std::string& controller =
                     "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 10, tick: 0.01}\n") {
  return "name: obst\ndimension: 2\nduration: 3\n" + controller +
         "collision: {gamma: 0.5, radius: 0.2}\ngraph: complete\nrobots:\n"
         "  - {name: L1, role: leader, start: [0, 0]}\n"
         "  - {name: L2, role: leader, start: [4, 0]}\n" + follower + extra;
}

std::vector<std::string> rows(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("a wall between a follower and a leader hides that bearing from t = 0", "[obstacles][cli]") {
  test::TempDir dir;
  // The segment F1 (2, -3) -> L1 (0, 0) passes through (1, -1.5), the wall's centre; F1 -> L2 does not.
  const auto sc = dir.write("s.yaml", team("  - {name: F1, role: follower, start: [2, -3], target: [2, -3.5]}\n",
                                           "obstacles:\n  - {name: wall, shape: box, position: [1, -1.5], "
                                           "size: [0.2, 1, 0.5], yaw_deg: 30}\n"
                                           "sensing: {occlusion: true}\n"));
  const auto r = test::run_bfsim({"run", sc.string(), "-q", "--out", (dir.path() / "run").string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto sensing = rows(test::read_text(dir.path() / "run" / "sensing.csv"));
  REQUIRE(sensing.size() >= 2u);
  CHECK(std::find(sensing.begin(), sensing.end(), "0,F1,L1,0,occluded") != sensing.end());
  for (const auto& row : sensing) CHECK(row.find("F1,L2,0") == std::string::npos);  // seen throughout
  // Without the wall the same edge is seen.
  const auto open = dir.write("o.yaml", team("  - {name: F1, role: follower, start: [2, -3], target: [2, -3.5]}\n",
                                             "sensing: {occlusion: true}\n"));
  REQUIRE(test::run_bfsim({"run", open.string(), "-q", "--out", (dir.path() / "open").string()}).exit_code == 0);
  CHECK(test::read_text(dir.path() / "open" / "sensing.csv").find("occluded") == std::string::npos);
}

TEST_CASE("a follower commanded through a wall stops at it with an obstacle_contact event", "[obstacles][cli]") {
  test::TempDir dir;
  // F's target lies beyond the wall, whose face is at y = -2.9: its body (r = 0.2) rests at y = -2.7.
  const auto sc = dir.write("s.yaml", team("  - {name: F, role: follower, start: [0, -2], target: [0, -5]}\n",
                                           "obstacles:\n  - {name: wall, shape: box, position: [0, -3], "
                                           "size: [6, 0.2, 0.5]}\n"));
  const auto r = test::run_bfsim({"run", sc.string(), "-q", "--out", (dir.path() / "run").string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "run" / "summary.json"));
  const double clearance = j["min_obstacle_clearance"].get<double>();
  CHECK(clearance <= 1e-4);   // it did reach the wall
  CHECK(clearance >= -0.01);  // penetration <= 1 cm
  CHECK(j["min_obstacle_clearance_pair"][0] == "F");
  CHECK(j["min_obstacle_clearance_pair"][1] == "wall");
  CHECK(j["obstacle_contacts"] == 1);
  const std::string events = test::read_text(dir.path() / "run" / "events.csv");
  CHECK(events.find(",obstacle_contact,F,wall,") != std::string::npos);
  // The last trajectory row: F at the wall, not past it.
  const auto traj = rows(test::read_text(dir.path() / "run" / "trajectory.csv"));
  std::istringstream last(traj.back());
  std::vector<std::string> f;
  for (std::string c; std::getline(last, c, ',');) f.push_back(c);
  REQUIRE(f.size() > 3u);
  CHECK(f[1] == "F");
  CHECK(std::stod(f[3]) > -2.71);
  CHECK(std::stod(f[3]) < -2.69);
}

TEST_CASE("min_obstacle_clearance is the analytic gap of a sphere beside a box", "[obstacles][cli]") {
  test::TempDir dir;
  // L1, a sphere r = 0.25 at the origin; the box's face nearest it at x = 1.5 - 0.5 = 1: gap 0.75.
  // Every other body is farther (L2 (4, 0): 2.75; F near (0, -4): > 3).
  const auto sc = dir.write(
      "s.yaml", "name: gap\ndimension: 2\nduration: 1\n"
                "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 5, tick: 0.01}\n"
                "collision: {gamma: 0.5, radius: 0.2}\ngraph: complete\nrobots:\n"
                "  - {name: L1, role: leader, start: [0, 0], shape: sphere, radius: 0.25}\n"
                "  - {name: L2, role: leader, start: [4, 0]}\n"
                "  - {name: F, role: follower, start: [0, -4], target: [0.2, -4.2]}\n"
                "obstacles:\n  - {name: block, shape: box, position: [1.5, 0], size: [1, 1, 1]}\n");
  const auto r = test::run_bfsim({"run", sc.string(), "-q", "--out", (dir.path() / "run").string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto metrics = rows(test::read_text(dir.path() / "run" / "metrics.csv"));
  REQUIRE(metrics.size() == 102u);  // header + ticks 0 .. 100
  CHECK(metrics[0] == "t,error,min_separation,min_clearance,min_obstacle_clearance");
  for (std::size_t k = 1; k < metrics.size(); ++k) {
    const double gap = std::stod(metrics[k].substr(metrics[k].rfind(',') + 1));
    CHECK(gap == Approx(0.75).margin(1e-6));
  }
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "run" / "summary.json"));
  CHECK(j["min_obstacle_clearance"].get<double>() == Approx(0.75).margin(1e-6));
  CHECK(j["obstacle_contacts"] == 0);
  // A run without obstacles keeps its four metrics columns and no obstacle keys.
  const auto plain = dir.write("p.yaml", team("  - {name: F, role: follower, start: [0, -4], target: [0.2, -4.2]}\n", ""));
  REQUIRE(test::run_bfsim({"run", plain.string(), "-q", "--out", (dir.path() / "plain").string()}).exit_code == 0);
  CHECK(rows(test::read_text(dir.path() / "plain" / "metrics.csv"))[0] == "t,error,min_separation,min_clearance");
  CHECK(!nlohmann::json::parse(test::read_text(dir.path() / "plain" / "summary.json")).contains("min_obstacle_clearance"));
}

TEST_CASE("check refuses a start inside a pillar and reports targets within gamma of an obstacle", "[obstacles][cli]") {
  test::TempDir dir;
  const std::string f = "  - {name: F1, role: follower, start: [2, -3], target: [2, -2]}\n";  // line 10
  const auto inside = dir.write("in.yaml", team(f, "obstacles:\n  - {name: pillar, shape: cylinder, position: [2.1, -3], radius: 0.3}\n"));
  const auto r = test::run_bfsim({"check", inside.string()});
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1u);
  CHECK(r.err.find(inside.string() + ":10:") == 0);
  CHECK(r.err.find("robots.F1.start") != std::string::npos);
  CHECK(r.err.find("pillar") != std::string::npos);
  // The same pillar 0.6 m from the target: surface gap 0.6 - 0.3 - 0.2 = 0.1 m < gamma = 0.5.
  const auto near = dir.write("near.yaml", team(f, "obstacles:\n  - {name: pillar, shape: cylinder, position: [2.6, -2], radius: 0.3}\n"));
  const auto c = test::run_bfsim({"check", near.string()});
  INFO(c.err);
  CHECK(c.exit_code == 0);
  CHECK(c.out.find("F1 0.1 m from pillar") != std::string::npos);
  const auto cj = test::run_bfsim({"check", near.string(), "--json"});
  REQUIRE(cj.exit_code == 0);
  const auto j = nlohmann::json::parse(cj.out);
  REQUIRE(j["obstacles"]["targets_within_gamma"].size() == 1u);
  CHECK(j["obstacles"]["targets_within_gamma"][0]["robot"] == "F1");
  CHECK(j["obstacles"]["targets_within_gamma"][0]["obstacle"] == "pillar");
  CHECK(j["obstacles"]["targets_within_gamma"][0]["gap"].get<double>() == Approx(0.1).margin(1e-6));
  // A check without obstacles has no such key.
  const auto plain = dir.write("p.yaml", team(f, ""));
  CHECK(!nlohmann::json::parse(test::run_bfsim({"check", plain.string(), "--json"}).out).contains("obstacles"));
}

TEST_CASE("bad obstacle and arena input: one located exit-2 line each", "[obstacles][cli]") {
  test::TempDir dir;
  fs::create_directories(dir.path() / "a_folder.stl");
  const std::string f = "  - {name: F1, role: follower, start: [2, -3], target: [2, -2]}\n";
  struct Case {
    std::string extra;
    std::string field;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"obstacles:\n  - {name: w, shape: box, position: [5, 5], size: [.nan, 1, 1]}\n", "obstacles.w.size[0]", "finite"},
      {"obstacles:\n  - {name: w, shape: box, position: [5, 5], size: [1, 0, 1]}\n", "obstacles.w.size[1]", "> 0"},
      {"obstacles:\n  - {name: w, shape: box, position: [5, .inf], size: [1, 1, 1]}\n", "obstacles.w.position[1]", "finite"},
      {"obstacles:\n  - {name: w, shape: cylinder, position: [5, 5], radius: -1}\n", "obstacles.w.radius", "> 0"},
      {"obstacles:\n  - {name: w, shape: cone, position: [5, 5]}\n", "obstacles.w.shape", "unknown shape"},
      {"obstacles:\n  - {name: w, shape: mesh, mesh: a_folder.stl, position: [5, 5]}\n", "obstacles.w.mesh", "regular file"},
      {"obstacles:\n  - {name: w, shape: mesh, mesh: nowhere.stl, position: [5, 5]}\n", "obstacles.w.mesh", "no such file"},
      {"obstacles:\n  - {name: w, shape: box, position: [5, 5]}\n", "obstacles.w.size", "missing"},
      {"obstacles:\n  - {name: w, shape: box, position: [5, 5], size: [1, 1, 1], radius: 2}\n", "obstacles.w.radius", "not a radius"},
      {"obstacles:\n  - {name: F1, shape: box, position: [5, 5], size: [1, 1, 1]}\n", "obstacles.F1.name", "already"},
      {"arena: {min: [-10, 5], max: [10, 5]}\n", "arena.max[1]", "must be > arena.min[1]"},
      {"arena: {min: [-10, -10]}\n", "arena.max", "missing"},
  };
  for (const Case& c : cases) {
    const auto sc = dir.write("bad.yaml", team(f, c.extra));
    const auto r = test::run_bfsim({"run", sc.string(), "-q", "--out", (dir.path() / "never").string()});
    INFO(c.extra << r.err);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == 1u);
    // The obstacle's line (12, after "obstacles:") or the arena's (11).
    CHECK(r.err.find(sc.string() + (c.extra.rfind("arena", 0) == 0 ? ":11:" : ":12:")) == 0);
    CHECK(r.err.find(c.field) != std::string::npos);
    CHECK(r.err.find(c.says) != std::string::npos);
  }
  // d = 3: an arena is refused, a cylinder needs its height.
  const std::string three = "name: t3\ndimension: 3\nduration: 1\n"
                            "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 5, tick: 0.01}\n"
                            "collision: {gamma: 0.5, radius: 0.2}\ngraph: complete\nrobots:\n"
                            "  - {name: A, role: leader, start: [0, 0, 0]}\n"
                            "  - {name: B, role: leader, start: [3, 0, 0]}\n"
                            "  - {name: C, role: leader, start: [0, 3, 0]}\n"
                            "  - {name: F, role: follower, start: [1, 1, 2], target: [1, 1, 3]}\n";
  for (const auto& [extra, field] : std::vector<std::pair<std::string, std::string>>{
           {"arena: {min: [-5, -5, -5], max: [5, 5, 5]}\n", "arena"},
           {"obstacles:\n  - {name: p, shape: cylinder, position: [5, 5, 0], radius: 0.3}\n", "obstacles.p.shape"}}) {
    const auto sc = dir.write("bad3.yaml", three + extra);
    const auto r = test::run_bfsim({"check", sc.string()});
    INFO(extra << r.err);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == 1u);
    CHECK(r.err.find(sc.string() + ":1") == 0);  // line 12 or 13
    CHECK(r.err.find(field + ": ") != std::string::npos);
  }
}

TEST_CASE("arena: the team crosses the room, the pillars hide bearings, nobody touches them", "[obstacles][cli]") {
  test::TempDir dir;
  const std::string shipped = test::source_path("scenarios/arena.yaml");
  const auto r = test::run_bfsim({"run", shipped, "-q", "--out", (dir.path() / "run").string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "run" / "summary.json"));
  CHECK(j["obstacle_contacts"] == 0);
  CHECK(j["min_obstacle_clearance"].get<double>() > 0.25);  // lanes 0.75 m from the pillars' centres
  CHECK(j["min_obstacle_clearance"].get<double>() < 0.4);
  CHECK(j["error_final"].get<double>() < 1e-5);
  // Their geometry for plots: three pillars, then the four walls (0.5 m thick, inner faces on the
  // region's edges: arena_xmin's centre at x = -7 - 0.25).
  const auto& obs = j["obstacles"];
  REQUIRE(obs.size() == 7u);
  CHECK(obs[1]["name"] == "P2");
  CHECK(obs[1]["shape"] == "cylinder");
  CHECK(obs[1]["radius"].get<double>() == 0.25);
  CHECK(obs[2]["position"][1].get<double>() == 1.5);
  CHECK(obs[3]["name"] == "arena_xmin");
  CHECK(obs[3]["shape"] == "box");
  CHECK(obs[3]["position"][0].get<double>() == Approx(-7.25).epsilon(1e-12));
  CHECK(obs[3]["size"][0].get<double>() == Approx(0.5).epsilon(1e-12));
  // bfsim plot draws them (fig. 1) and writes its four figures.
  const auto plot = test::run_bfsim({"plot", (dir.path() / "run").string()});
  INFO(plot.err);
  CHECK(plot.exit_code == 0);
  CHECK(fs::file_size(dir.path() / "run" / "fig1_trajectories.png") > 20000);
  auto occluded = [](const std::string& csv) {
    std::size_t n = 0;
    for (const auto& row : rows(csv)) n += row.ends_with(",0,occluded") ? 1 : 0;
    return n;
  };
  const std::size_t with_pillars = occluded(test::read_text(dir.path() / "run" / "sensing.csv"));
  // The same team in an empty room: only the robots hide one another (2 onsets).
  std::string open;
  for (const auto& line : rows(test::read_text(shipped))) {
    if (line.rfind("obstacles:", 0) == 0 || line.rfind("  - {name: P", 0) == 0 || line.rfind("arena:", 0) == 0) continue;
    open += line + "\n";
  }
  const auto sc = dir.write("open.yaml", open);
  REQUIRE(test::run_bfsim({"run", sc.string(), "-q", "--out", (dir.path() / "open").string()}).exit_code == 0);
  const std::size_t without = occluded(test::read_text(dir.path() / "open" / "sensing.csv"));
  CHECK(without == 2u);
  CHECK(with_pillars >= without + 10);
}
