// Sensing and disturbances end to end through build/bfsim: outputs, seeds, switching, wind, and
// bad sensing input as located exit-2 lines.
#include <catch2/catch.hpp>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {

nlohmann::json run_summary(const test::TempDir& dir, const std::string& scenario, const std::string& out,
                           const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"run", test::source_path("scenarios/" + scenario), "-q", "--out",
                                (dir.path() / out).string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::run_bfsim(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(test::read_text(dir.path() / out / "summary.json"));
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

TEST_CASE("a sensed run writes sensing.csv, three more metrics columns and the sensing keys", "[sensing][cli]") {
  test::TempDir dir;
  const auto j = run_summary(dir, "paper_camera.yaml", "cam", {"--set", "duration=5"});
  const std::string sensing = test::read_text(dir.path() / "cam" / "sensing.csv");
  std::istringstream in(sensing);
  std::string header, first;
  std::getline(in, header);
  CHECK(header == "t,robot,neighbour,visible,reason");
  // t = 0: one row per candidate edge of each follower (3 each on the complete graph).
  int at_zero = 0;
  for (std::string line; std::getline(in, line);) at_zero += line.rfind("0,", 0) == 0;
  CHECK(at_zero == 6);
  CHECK(sensing.find("0,F1,L1,1,visible") != std::string::npos);
  CHECK(sensing.find("0,F1,L2,0,fov") != std::string::npos);
  const std::string metrics = test::read_text(dir.path() / "cam" / "metrics.csv");
  CHECK(metrics.rfind("t,error,min_separation,min_clearance,bearing_error,visible_edges,lambda_min_sensed\n", 0) == 0);
  for (const char* k : {"seed", "sensing", "readings", "readings_missing", "edge_changes", "min_visible_neighbours",
                        "ticks_sensed_nonunique", "lambda_min_sensed_min"}) {
    CHECK(j.contains(k));
  }
  CHECK(j["readings_missing"]["fov"].get<long>() > 0);
  CHECK(j["ticks_sensed_nonunique"].get<long>() == 501);  // the sensed graph never fixes the formation
  // A run without a sensing block has none of it.
  const auto plain = run_summary(dir, "paper_square.yaml", "plain", {"--set", "duration=1"});
  CHECK_FALSE(fs::exists(dir.path() / "plain" / "sensing.csv"));
  CHECK_FALSE(plain.contains("readings"));
  CHECK(test::read_text(dir.path() / "plain" / "metrics.csv").rfind("t,error,min_separation,min_clearance\n", 0) == 0);
}

TEST_CASE("noise: the same seed gives identical bytes, another seed another run", "[sensing][cli]") {
  test::TempDir dir;
  for (const auto& [out, seed] : std::vector<std::pair<std::string, std::string>>{{"a", "1"}, {"b", "1"}, {"c", "2"}}) {
    (void)run_summary(dir, "paper_noise_capped.yaml", out, {"--set", "duration=3", "--seed", seed});
  }
  for (const char* f : {"trajectory.csv", "metrics.csv", "events.csv", "sensing.csv"}) {
    INFO(f);
    CHECK(test::read_text(dir.path() / "a" / f) == test::read_text(dir.path() / "b" / f));
  }
  CHECK(test::read_text(dir.path() / "a" / "trajectory.csv") != test::read_text(dir.path() / "c" / "trajectory.csv"));
}

TEST_CASE("the gain cap keeps bearing noise from blowing up the error at T", "[sensing][cli]") {
  test::TempDir dir;
  const auto capped = run_summary(dir, "paper_noise_capped.yaml", "capped");
  const auto uncapped = run_summary(dir, "paper_noise_capped.yaml", "uncapped", {"--set", "controller.max_gain=.inf"});
  const double e_capped = capped["error_at_T"].get<double>(), e_uncapped = uncapped["error_at_T"].get<double>();
  CHECK(e_capped < 0.05);
  CHECK(e_uncapped > 3 * e_capped);
  CHECK(uncapped["max_control_norm"].get<double>() > 10 * capped["max_control_norm"].get<double>());
}

TEST_CASE("occlusion hides the graph; switching (Remark 3) keeps the team converging", "[sensing][cli]") {
  test::TempDir dir;
  const auto on = run_summary(dir, "occlusion_30.yaml", "on");
  const auto off = run_summary(dir, "occlusion_30.yaml", "off", {"--set", "sensing.switching=none"});
  CHECK(on["readings_missing"]["occluded"].get<long>() > 1000);
  CHECK(on["min_visible_neighbours"].get<int>() >= 6);  // every follower kept min_neighbours
  CHECK(on["error_at_T"].get<double>() < 1e-3);
  CHECK(off["min_visible_neighbours"].get<int>() == 0);
  CHECK(off["error_at_T"].get<double>() > 0.5);
}

TEST_CASE("golden: occlusion_30's trajectory and sensing bytes are those of exact line-of-sight queries",
          "[sensing][cli][determinism]") {
  // The hashes are 74a4b7a's, before World::blocked kept answers between ticks (the memo): the
  // memo may only skip queries whose answer it can prove, so every byte stays. Lines of sight
  // open and close here (switching, occluded edges, robots crossing). Changes with the same
  // things as the paper scenario's golden hash (tests/cli/test_hardening.cpp).
  for (const char* threads : {"1", "2"}) {
    INFO("threads " << threads);
    test::TempDir dir;
    run_summary(dir, "occlusion_30.yaml", "g", {"--threads", threads});
    const std::string traj = test::read_text(dir.path() / "g" / "trajectory.csv");
    const std::string sensing = test::read_text(dir.path() / "g" / "sensing.csv");
    CHECK(traj.size() == 8441614u);
    CHECK(fnv1a(traj) == 0xfd342be86995cf07ULL);
    CHECK(sensing.size() == 78849u);
    CHECK(fnv1a(sensing) == 0xe70d8565688c2e2cULL);
    CHECK(count_lines(sensing) > 1000);  // many visibility changes
  }
}

TEST_CASE("a constant disturbance leaves a residual error after T that grows with the force", "[disturbance][cli]") {
  test::TempDir dir;
  double last = 0;
  for (const char* force : {"0.02", "0.05", "0.1"}) {
    const auto j = run_summary(dir, "wind.yaml", std::string("w") + force,
                               {"--set", std::string("disturbances=[{kind: constant, robots: all, force: [") + force + ", 0]}]"});
    const double e = j["error_final"].get<double>();
    INFO("force " << force);
    CHECK(e > last);
    last = e;
    CHECK(j["disturbance_impulse_total"].get<double>() == Approx(2 * std::stod(force) * 60).epsilon(1e-6));
  }
}

TEST_CASE("bad sensing and disturbance input is exit 2 with a located line", "[sensing][cli]") {
  const std::string sc = test::source_path("scenarios/paper_camera.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sensing.dropout=1.5", "sensing.dropout: a probability: must be within [0, 1], got 1.5"},
      {"sensing.latency=0.015", "sensing.latency: latency 0.015 s is not a whole multiple of controller.tick 0.01 s"},
      {"sensing.fov_deg=0", "sensing.fov_deg: must be within (0, 360] degrees, got 0"},
      {"sensing.switching=sometimes", "sensing.switching: expected none or nearest, got 'sometimes'"},
      {"sensing.noise={model: vmf}", "sensing.noise.kappa: required field is missing"},
      {"disturbances=[{kind: constant, robots: [Nobody], force: [1, 0]}]", "unknown robot 'Nobody'"},
      {"disturbances=[{kind: constant, robots: [L1], force: [1, 0]}]", "robot 'L1' is not a dynamic body"},
  };
  for (const auto& [set, message] : cases) {
    const auto r = test::run_bfsim({"check", sc, "--set", set});
    INFO(set << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK(r.err.rfind("--set '", 0) == 0);  // blamed on the override
    CHECK(count_lines(r.err) == 1);
  }
}

TEST_CASE("uniform noise: seeded, byte-identical on rerun, every tick's error within W; W = 0 refused", "[sensing][cli]") {
  test::TempDir dir;
  const std::vector<std::string> uniform{"--set", "duration=3", "--set", "sensing.noise={model: uniform, half_width_deg: 2}"};
  const auto a = run_summary(dir, "paper_noise_capped.yaml", "a", uniform);
  (void)run_summary(dir, "paper_noise_capped.yaml", "b", uniform);
  auto other = uniform;
  other.insert(other.end(), {"--seed", "7"});
  (void)run_summary(dir, "paper_noise_capped.yaml", "c", other);
  for (const char* f : {"trajectory.csv", "metrics.csv", "events.csv", "sensing.csv", "scenario.yaml"}) {
    INFO(f);
    CHECK(test::read_text(dir.path() / "a" / f) == test::read_text(dir.path() / "b" / f));
  }
  CHECK(test::read_text(dir.path() / "a" / "trajectory.csv") != test::read_text(dir.path() / "c" / "trajectory.csv"));
  CHECK(a["sensing"]["noise"]["model"] == "uniform");
  CHECK(a["sensing"]["noise"]["half_width_deg"].get<double>() == 2.0);
  CHECK_THAT(test::read_text(dir.path() / "a" / "scenario.yaml"), Catch::Contains("noise: {model: uniform, half_width_deg: 2}"));
  // metrics.csv's bearing_error (the tick's rms angle error, column 5) never exceeds W, and the
  // noise is there: the mean over the run is W / sqrt(3) = 0.0202 rad within 10 %.
  std::istringstream in(test::read_text(dir.path() / "a" / "metrics.csv"));
  std::string line;
  std::getline(in, line);
  double max_err = 0, sum = 0;
  int rows = 0;
  const double w = 2 * std::acos(-1.0) / 180;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (int c = 0; c < 5; ++c) std::getline(cells, cell, ',');
    const double e = std::stod(cell);
    max_err = std::max(max_err, e);
    sum += e;
    ++rows;
  }
  REQUIRE(rows == 301);
  CHECK(max_err <= w);
  CHECK(sum / rows == Approx(w / std::sqrt(3.0)).epsilon(0.1));

  // W = 0 (and beyond 180): one located exit-2 line from check and from run, by --set and in a file.
  for (const char* cmd : {"check", "run"}) {
    for (const char* w_bad : {"0", "180.5"}) {
      std::vector<std::string> args{cmd, test::source_path("scenarios/paper_noise_capped.yaml"), "--set",
                                    std::string("sensing.noise={model: uniform, half_width_deg: ") + w_bad + "}"};
      if (std::string(cmd) == "run") args.insert(args.end(), {"-q", "--out", (dir.path() / "bad").string()});
      const auto r = test::run_bfsim(args);
      INFO(cmd << " " << w_bad << " -> " << r.err);
      CHECK(r.exit_code == 2);
      CHECK(r.err.rfind("--set '", 0) == 0);
      CHECK_THAT(r.err, Catch::Contains(std::string("sensing.noise.half_width_deg: must be within (0, 180] degrees, got ") + w_bad));
      CHECK(count_lines(r.err) == 1);
    }
  }
  const fs::path file = dir.write(
      "w0.yaml", test::edit(test::read_text(test::source_path("scenarios/paper_noise_capped.yaml")),
                            "{model: angle, sigma_deg: 1}", "{model: uniform, half_width_deg: 0}"));
  const auto r = test::run_bfsim({"check", file.string()});
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.err.rfind(file.string() + ":17:", 0) == 0);
  CHECK_THAT(r.err, Catch::EndsWith("sensing.noise.half_width_deg: must be within (0, 180] degrees, got 0\n"));
  CHECK(count_lines(r.err) == 1);
  CHECK_FALSE(fs::exists(dir.path() / "bad"));
}
