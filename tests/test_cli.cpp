// End-to-end: the bfsim executable as a user runs it.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "support.hpp"

TEST_CASE("bfsim check prints a report and JSON with the documented keys", "[cli]") {
  const std::string paper = test::source_path("scenarios/paper_square.yaml");
  auto r = test::run_bfsim({"check", paper});
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("Assumption 1  holds") != std::string::npos);
  CHECK(r.out.find("Condition 13  fails") != std::string::npos);
  r = test::run_bfsim({"check", paper, "--json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["assumption1"]["holds"] == true);
  CHECK(j["assumption1"]["lambda_min_Bff"].get<double>() == Approx(0.2928932));
  CHECK(j["condition13"]["holds"] == false);
  CHECK(j["condition13"]["gamma_max"].is_null());
  CHECK(j["condition13"]["delta0"].get<double>() == Approx(4.7696960));
  CHECK(j["condition13"]["bound"].get<double>() == Approx(1.75));
  CHECK(j["condition14"]["holds"] == false);
  CHECK(j["condition14"].contains("lhs"));
  CHECK(j["condition14"].contains("rhs"));
  CHECK(j["H_norm"].get<double>() == Approx(2.0));
  CHECK(j["ptilde_norm"].get<double>() == Approx(5.656854));
  CHECK(j["min_target_separation"].get<double>() == Approx(4.0));
}

TEST_CASE("bfsim check --set changes the verdict", "[cli]") {
  const std::string paper = test::source_path("scenarios/paper_square.yaml");
  // Starting on target: delta(0) = 0, so (13) holds for any gamma below the min separation.
  auto r = test::run_bfsim({"check", paper, "--json", "--set", "robots.F1.start=[1, -4]", "--set",
                            "robots.F2.start=[5, -4]"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["condition13"]["holds"] == true);
  CHECK(j["condition13"]["gamma_max"].get<double>() == Approx(4.0));
}

TEST_CASE("bfsim usage errors exit 2 with one line", "[cli]") {
  auto r = test::run_bfsim({});
  CHECK(r.exit_code == 2);
  r = test::run_bfsim({"check"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("scenario is required") != std::string::npos);
  r = test::run_bfsim({"frobnicate"});
  CHECK(r.exit_code == 2);
  r = test::run_bfsim({"--help"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("check") != std::string::npos);
}
