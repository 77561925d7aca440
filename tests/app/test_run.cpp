// The library's run pipeline (run_scenario, run_batch) against the CLI: one pipeline, the same
// outputs byte for byte.
#include <catch2/catch.hpp>

#include "bfsim/app/batch.hpp"
#include "bfsim/app/run.hpp"
#include "support.hpp"

using namespace bfsim;

TEST_CASE("run_scenario writes the same run folder as bfsim run", "[run]") {
  test::TempDir dir;
  const std::string path = test::source_path("scenarios/paper_square.yaml");
  const Model m = make_model(load_scenario(path, {{"duration=3"}}));
  RunOptions ro;
  ro.out = dir.path() / "lib";
  long observed = 0;
  const Summary s = run_scenario(m, ro, [&](const Model&, const State&) { ++observed; });
  CHECK(s.status == RunStatus::completed);
  CHECK(observed == m.ticks + 1);  // the observer sees every tick
  REQUIRE(test::run_bfsim({"run", path, "--set", "duration=3", "-q", "--out", (dir.path() / "cli").string()})
              .exit_code == 0);
  for (const char* f : {"trajectory.csv", "metrics.csv", "events.csv", "scenario.yaml"}) {
    INFO(f);
    CHECK(test::read_text(dir.path() / "lib" / f) == test::read_text(dir.path() / "cli" / f));
  }
}

TEST_CASE("run --seed sets the run seed", "[run][cli]") {
  test::TempDir dir;
  const std::string path = test::source_path("scenarios/paper_square.yaml");
  REQUIRE(test::run_bfsim({"run", path, "--set", "duration=1", "--seed", "77", "-q", "--out",
                           (dir.path() / "s").string()})
              .exit_code == 0);
  CHECK(test::read_text(dir.path() / "s" / "summary.json").find("\"seed\": 77") != std::string::npos);
  CHECK(test::read_text(dir.path() / "s" / "scenario.yaml").find("seed: 77") != std::string::npos);
}

TEST_CASE("run_batch runs files in parallel and reports each outcome in order", "[run][batch]") {
  BatchOptions opt;
  opt.jobs = 2;
  opt.overrides = {{"duration=2"}};
  const auto files = collect_scenarios({test::source_path("scenarios/paper_square.yaml"),
                                        test::source_path("scenarios/square_nonunique.yaml"),
                                        "/nonexistent/x.yaml"});
  opt.overrides.push_back({"expect={error_final_max: 10}"});  // every scenario has a check
  std::size_t calls = 0;
  const auto out = run_batch(files, opt, [&](std::size_t done, std::size_t total, const ScenarioOutcome&) {
    ++calls;
    CHECK(total == 3);
    CHECK(done <= 3);
  });
  REQUIRE(out.size() == 3);
  CHECK(calls == 3);
  CHECK(out[0].scenario == "paper_square");
  CHECK(out[0].error.empty());
  CHECK(out[0].passed());
  CHECK(out[1].error.find("not unique") != std::string::npos);  // refused unless allowed
  CHECK(out[2].error.find("/nonexistent/x.yaml") != std::string::npos);
}
