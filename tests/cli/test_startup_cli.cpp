// End to end through build/bfsim: a generated lattice beyond the dense limit is checked by the
// sparse eigen-solvers of issue #16 (lambda_max by unrestarted Lanczos, lambda_min by the LDL^T
// shift-invert, on two threads), and `check --json` names them.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>

#include "bfsim/scenario/scenario.hpp"
#include "support.hpp"

TEST_CASE("check --json on a 1 000-robot lattice: the sparse eigen-methods, verified and named",
          "[cli][check][eigen]") {
  test::TempDir dir;
  const std::string file = (dir.path() / "lattice.yaml").string();
  REQUIRE(test::run_bfsim({"generate", "--robots", "1000", "--out", file}).exit_code == 0);
  const auto r = test::run_bfsim({"check", file, "--json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["eigen_methods"]["lambda_max_Bff"] == "lanczos_unrestarted");
  CHECK(j["eigen_methods"]["H_norm"] == "lanczos_unrestarted");
  CHECK(j["eigen_methods"]["lambda_min_Bff"] == "lanczos");
  // The triangulated lattice: lambda_max(B_ff) <= max degree (6), ||H||^2 = lambda_max(L) in
  // (8, 12], and B_ff non-singular.
  const double lmax = j["assumption1"]["lambda_max_Bff"].get<double>();
  const double h = j["H_norm"].get<double>();
  CHECK(lmax > 5);
  CHECK(lmax <= 6 + 1e-9);
  CHECK(h * h > 8);
  CHECK(h * h <= 12);
  CHECK(j["assumption1"]["holds"] == true);
  CHECK(j["assumption1"]["lambda_min_Bff"].get<double>() > 0);
}

TEST_CASE("run of a 1 000-robot lattice: its world built beside the checks (--threads 2) gives the bytes of --threads 1",
          "[cli][run][prepare]") {
  // --threads 2 builds the first State's world on a second thread while the eigen-checks run
  // (prepare()); --threads 1 builds it at the first tick. Same run, same files.
  test::TempDir dir;
  const std::string file = (dir.path() / "lattice.yaml").string();
  REQUIRE(test::run_bfsim({"generate", "--robots", "1000", "--out", file}).exit_code == 0);
  for (const char* threads : {"1", "2"}) {
    const auto r = test::run_bfsim({"run", file, "--set", "duration=0.3", "--threads", threads, "-q", "--out",
                                    (dir.path() / (std::string("t") + threads)).string()});
    REQUIRE(r.exit_code == 0);
  }
  for (const char* name : {"trajectory.csv", "metrics.csv", "events.csv", "scenario.yaml"}) {
    INFO(name);
    const std::string one = test::read_text(dir.path() / "t1" / name);
    CHECK(one.size() > 1000);
    CHECK(test::read_text(dir.path() / "t2" / name) == one);
  }
  // --threads 2 emitted scenario.yaml beside the run (--threads 1 before it): both are the
  // scenario as scenario_yaml() gives it, and it reads back to the same scenario.
  const std::string yaml = test::read_text(dir.path() / "t2" / "scenario.yaml");
  CHECK(yaml == bfsim::scenario_yaml(bfsim::load_scenario(file, {{"duration=0.3"}})));
  CHECK(bfsim::scenario_yaml(bfsim::parse_scenario(yaml, "scenario.yaml")) == yaml);
}
