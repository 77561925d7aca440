// The recorder as an observer: what it writes per tick, and its outputs as a whole.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sstream>

#include "bfsim/app/run.hpp"
#include "bfsim/io/formats.hpp"
#include "bfsim/io/recorder.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}
}  // namespace

TEST_CASE("the recorder writes every tick's metrics, the strided trajectory, and the events", "[recorder]") {
  test::TempDir dir;
  const Model m = make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"),
                                           {{"duration=1"}, {"record.every=10"}}));
  Recorder rec(m, dir.path() / "r");
  RunControl ctl;
  long ticks = 0;
  ctl.on_tick = [&](const Model& mm, const State& s) {
    rec.on_tick(mm, s);
    ++ticks;
  };
  const Summary sum = simulate(m, ctl);
  // Before finish() only the .partial files exist.
  CHECK(std::filesystem::exists(dir.path() / "r" / "metrics.csv.partial"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "r" / "metrics.csv"));
  rec.finish(m, sum);
  const auto metrics = lines(test::read_text(dir.path() / "r" / "metrics.csv"));
  REQUIRE(metrics.size() == static_cast<std::size_t>(ticks + 1));
  CHECK(metrics[0] == "t,error,min_separation,min_clearance");
  const auto traj = lines(test::read_text(dir.path() / "r" / "trajectory.csv"));
  CHECK(traj.size() == 1 + 11 * 4);  // ticks 0, 10, ..., 100: 11 records of 4 robots
  CHECK(traj[0] == kTrajectoryHeader);
  CHECK(traj.back().rfind("1,F2,", 0) == 0);
  const auto events = lines(test::read_text(dir.path() / "r" / "events.csv"));
  CHECK(events[0] == kEventsHeader);
  CHECK(events[1].find(",motor_saturated,") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.path() / "r" / "metrics.csv.partial"));
}

TEST_CASE("summary.json carries the run seed; scenario.yaml keeps a non-default seed", "[recorder]") {
  test::TempDir dir;
  Scenario sc = load_scenario(test::source_path("scenarios/paper_square.yaml"), {{"duration=1"}});
  sc.seed = 12345;
  const Model m = make_model(sc);
  RunOptions ro;
  ro.out = dir.path() / "s";
  (void)run_scenario(m, ro);
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "s" / "summary.json"));
  CHECK(j["seed"] == 12345);
  CHECK(test::read_text(dir.path() / "s" / "scenario.yaml").find("seed: 12345") != std::string::npos);
  // The written scenario reads back with the seed.
  CHECK(load_scenario((dir.path() / "s" / "scenario.yaml").string()).seed == 12345);
}

TEST_CASE("regression: a scenario path that is not UTF-8 still gets its summary.json", "[recorder]") {
  test::TempDir dir;
  const std::string bad = std::string("sc\xff\xfe") + ".yaml";
  const auto path = dir.write(bad, test::read_text(test::source_path("scenarios/paper_square.yaml")));
  const auto r = test::run_bfsim({"run", path.string(), "--set", "duration=1", "-q", "--out", (dir.path() / "o").string()});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "o" / "summary.json"));
  CHECK(j["source"].get<std::string>().find("sc\xef\xbf\xbd") != std::string::npos);  // U+FFFD
  const auto c = test::run_bfsim({"check", path.string(), "--json"});
  CHECK(c.exit_code == 0);
  CHECK_NOTHROW(nlohmann::json::parse(c.out));
}
