// Moving leaders end to end through build/bfsim: targets.csv and the summary key, check's
// motion report, scenario.yaml round trips, untouched outputs without motion, bad motion input.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sstream>

#include "bfsim/io/formats.hpp"
#include "bfsim/io/run_folder.hpp"
#include "bfsim/formation/motion.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

test::ProcessResult run(const std::vector<std::string>& args) {
  const auto r = test::run_bfsim(args);
  INFO(r.err);
  return r;
}

}  // namespace

TEST_CASE("a convoy run writes targets.csv with p*(t) and errors against it", "[motion][cli]") {
  test::TempDir dir;
  const auto out = dir.path() / "convoy";
  const auto r = run({"run", test::source_path("scenarios/convoy_tracking.yaml"), "-q", "--out", out.string()});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(test::read_text(out / "summary.json"));
  CHECK(j["law"] == "tracking");
  CHECK(j["moving_leaders"]["kind"] == "paths");
  CHECK(j["moving_leaders"]["g_star_rotates"] == false);
  CHECK(j["error_final"].get<double>() < 1e-3);
  const bfsim::Scenario sc = bfsim::load_scenario((out / "scenario.yaml").string());
  const bfsim::TrajectoryData targets = bfsim::read_targets(out / "targets.csv", sc);
  const bfsim::TrajectoryData traj = bfsim::read_trajectory(out / "trajectory.csv", sc);
  REQUIRE(targets.t == traj.t);
  CHECK(targets.t.back() == Approx(80));
  // The leaders' targets are their positions (0.2 m/s along x), the followers' the moving square.
  CHECK((targets.p_W.back()[0] - bfsim::Vec3(1 + 0.2 * 80, 0, 0)).norm() < 1e-9);
  CHECK((targets.p_W.back()[2] - bfsim::Vec3(1 + 0.2 * 80, -4, 0)).norm() < 1e-9);
  CHECK((traj.p_W.back()[0] - targets.p_W.back()[0]).norm() < 1e-12);
  CHECK((traj.p_W.back()[2] - targets.p_W.back()[2]).norm() < 1e-3);
  // load_run gives the renderer p*(t) between records.
  const bfsim::RecordedRun rec = bfsim::load_run(out);
  REQUIRE(rec.p_star_W.size() == rec.t.size());
  CHECK((rec.targets_at(40.005)[3] - bfsim::Vec3(5 + 0.2 * 40.005, -4, 0)).norm() < 1e-9);
  // The resolved scenario keeps the motion and the law's gain.
  REQUIRE(sc.robots[0].motion.kind == bfsim::MotionKind::velocity);
  CHECK(sc.robots[0].motion.velocity_W == bfsim::Vec3(0.2, 0, 0));
  REQUIRE(sc.controller.ki);
  CHECK(*sc.controller.ki == 1);
}

TEST_CASE("a run without motion writes no targets.csv and no moving_leaders key", "[motion][cli]") {
  test::TempDir dir;
  const auto out = dir.path() / "plain";
  REQUIRE(run({"run", test::source_path("scenarios/paper_square.yaml"), "-q", "--out", out.string(), "--set",
               "duration=2"}).exit_code == 0);
  CHECK_FALSE(fs::exists(out / "targets.csv"));
  const bfsim::RecordedRun rec = bfsim::load_run(out);
  CHECK(rec.p_star_W.empty());
  CHECK(rec.targets_at(1.0)[2] == bfsim::Vec3(1, -4, 0));
  const auto j = nlohmann::json::parse(test::read_text(out / "summary.json"));
  CHECK_FALSE(j.contains("moving_leaders"));
  const std::string yaml = test::read_text(out / "scenario.yaml");
  for (const char* k : {"motion", "maneuver", "start_velocity", "ki"}) CHECK(yaml.find(k) == std::string::npos);
}

TEST_CASE("scale_rotate: the maneuver round-trips through scenario.yaml and check reports it", "[motion][cli]") {
  test::TempDir dir;
  const auto r = run({"check", test::source_path("scenarios/scale_rotate.yaml"), "--json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["motion"]["kind"] == "maneuver");
  CHECK(j["motion"]["g_star_rotates"] == true);
  CHECK(j["motion"]["singular"] == false);
  CHECK(j["motion"]["samples"] == 21);
  // Rotation does not change lambda_min(B_ff): the minimum along the path is the start's.
  CHECK(j["motion"]["lambda_min_Bff_min"].get<double>() ==
        Approx(j["assumption1"]["lambda_min_Bff"].get<double>()).epsilon(1e-9));
  // The hexagon ends at 0.55 of its size: its nearest targets, 4 m apart, come to 2.2 m.
  CHECK(j["motion"]["min_target_separation_min"].get<double>() == Approx(4 * 0.55).epsilon(1e-9));
  const auto text = run({"check", test::source_path("scenarios/scale_rotate.yaml")});
  CHECK(text.out.find("Motion        leaders move (maneuver, g* rotates)") != std::string::npos);
  CHECK(text.out.find("unique throughout") != std::string::npos);

  const auto out = dir.path() / "sr";
  REQUIRE(run({"run", test::source_path("scenarios/scale_rotate.yaml"), "-q", "--out", out.string(), "--set",
               "duration=12"}).exit_code == 0);
  const bfsim::Scenario sc = bfsim::load_scenario((out / "scenario.yaml").string());
  CHECK(sc.maneuver.present);
  CHECK(sc.maneuver.rotate_deg_s == 3);
  CHECK(sc.maneuver.scale_rate == -0.015);
  CHECK(sc.maneuver.until == 40);
  const auto again = dir.path() / "again";
  REQUIRE(run({"run", (out / "scenario.yaml").string(), "-q", "--out", again.string()}).exit_code == 0);
  CHECK(test::read_text(out / "targets.csv") == test::read_text(again / "targets.csv"));
  CHECK(test::read_text(out / "trajectory.csv") == test::read_text(again / "trajectory.csv"));
}

TEST_CASE("bad motion input is one located line and exit 2", "[motion][cli]") {
  test::TempDir dir;
  const std::string base = test::read_text(test::source_path("scenarios/convoy.yaml"));
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"target: [1, -4], S: [1, 1]}", "target: [1, -4], S: [1, 1], motion: {velocity: [1, 0]}}",
       "robots.F1.motion: motion is for leaders"},
      {"start: [5, 0], motion: {velocity: [0.2, 0]}}",
       "start: [5, 0], motion: {waypoints: [[0, [5, 0]], [3, [6, 0]], [2, [7, 0]]]}}",
       "robots.L2.motion.waypoints[2][0]: waypoint times must increase: 2 s follows 3 s"},
      {"start: [5, 0], motion: {velocity: [0.2, 0]}}", "start: [5, 0], motion: {waypoints: [[0, [6, 0]]]}}",
       "robots.L2.motion.waypoints[0][1]: the path starts at its first waypoint"},
      {"start: [5, 0], motion: {velocity: [0.2, 0]}}",
       "start: [5, 0], motion: {circle: {centre: [5, 1], radius: 2, period: 10}}}",
       "robots.L2.motion.circle.radius: the leader starts on its circle"},
      {"start: [5, 0], motion: {velocity: [0.2, 0]}}", "start: [5, 0], motion: {velocity: [0.2, 0], circle: {}}}",
       "robots.L2.motion: give exactly one of velocity, waypoints, circle or ellipse"},
      {"start: [5, 0], motion: {velocity: [0.2, 0]}}", "start: [5, 0], body: static, motion: {velocity: [0.2, 0]}}",
       "robots.L2.body: a leader with motion is a kinematic body, got body: static"},
      {"graph: complete", "graph: complete\nmaneuver: {scale_rate: -0.1, until: 20}",
       "maneuver.scale_rate: the formation would shrink to scale -1 by until = 20 s"},
      {"graph: complete", "graph: complete\nmaneuver: {translate: [1, 0]}",
       "robots.L1.motion: give either robots[].motion or a team maneuver, not both"},
      {"  - {name: L1", "  - {name: X, role: leader, start: [9, 9], start_velocity: [1, 0]}\n  - {name: L1",
       "robots.X.start_velocity: only a dynamic body"},
      {"  T: 50", "  T: 50\n  ki: -1", "controller.ki: must be > 0, got -1"},
  };
  for (const Case& c : cases) {
    const auto file = dir.write("bad.yaml", test::edit(base, c.from, c.to));
    const auto r = test::run_bfsim({"check", file.string()});
    INFO(c.to << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expected) != std::string::npos);
    CHECK(r.err.rfind(file.string() + ":", 0) == 0);  // FILE:LINE:COL: first
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE("leaders on an ellipse: trajectory.csv has the closed form, the followers track", "[motion][cli]") {
  // The convoy_tracking square, its leaders on congruent ellipses (semi-axes 2 and 1, one turn
  // in 120 s) whose centres are their starts less (2, 0): the whole square moves along one
  // ellipse, so its bearings g* hold. The tracking (PI) law lags a reference that accelerates by
  // about |p''| / ki (0.19 m at a 60 s turn and ki = 1, 3.4e-3 m at 120 s and ki = 16).
  test::TempDir dir;
  std::string y = test::read_text(test::source_path("scenarios/convoy_tracking.yaml"));
  y = test::edit(y, "start: [1, 0], motion: {velocity: [0.2, 0]}",
                 "start: [1, 0], motion: {ellipse: {centre: [-1, 0], semi_axes: [2, 1], period: 120}}");
  y = test::edit(y, "start: [5, 0], motion: {velocity: [0.2, 0]}",
                 "start: [5, 0], motion: {ellipse: {centre: [3, 0], semi_axes: [2, 1], period: 120}}");
  y = test::edit(y, "  ki: 1\n", "  ki: 16\n");
  const auto file = dir.write("ellipse.yaml", y);
  const auto out = dir.path() / "ellipse";
  const auto r = run({"run", file.string(), "-q", "--out", out.string()});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(test::read_text(out / "summary.json"));
  CHECK(j["moving_leaders"]["kind"] == "paths");
  CHECK(j["error_initial"].get<double>() > 4);
  CHECK(j["error_final"].get<double>() < 1e-2);
  const bfsim::Scenario sc = bfsim::load_scenario((out / "scenario.yaml").string());
  REQUIRE(sc.robots[1].motion.kind == bfsim::MotionKind::ellipse);
  const bfsim::TrajectoryData traj = bfsim::read_trajectory(out / "trajectory.csv", sc);
  REQUIRE(traj.t.size() > 100);
  CHECK(traj.t.back() == Approx(80));
  // p(t) = centre + (2 cos(2 pi t / 120), sin(2 pi t / 120)): both start at phase 0.
  double worst = 0;
  for (std::size_t k = 0; k < traj.t.size(); ++k) {
    const double ph = 2 * 3.14159265358979323846 * traj.t[k] / 120;
    const bfsim::Vec3 e(2 * std::cos(ph), std::sin(ph), 0);
    worst = std::max(worst, (traj.p_W[k][0] - (bfsim::Vec3(-1, 0, 0) + e)).norm());
    worst = std::max(worst, (traj.p_W[k][1] - (bfsim::Vec3(3, 0, 0) + e)).norm());
  }
  CHECK(worst < 1e-9);
  // The followers end on their moving targets (the square's corners below the leaders).
  const double ph = 2 * 3.14159265358979323846 * traj.t.back() / 120;
  const bfsim::Vec3 shift(2 * std::cos(ph) - 2, std::sin(ph), 0);
  CHECK((traj.p_W.back()[2] - (bfsim::Vec3(1, -4, 0) + shift)).norm() < 1e-2);
  CHECK((traj.p_W.back()[3] - (bfsim::Vec3(5, -4, 0) + shift)).norm() < 1e-2);
}
