// Expectation bounds written in terms of T: the grammar, located errors, the round trip.
#include <catch2/catch.hpp>

#include "bfsim/scenario/bound.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "bfsim/scenario/validate.hpp"
#include "support.hpp"

using namespace bfsim;

TEST_CASE("parse_relative_bound reads number, T, number*T, T*number joined by + and -", "[bound]") {
  struct Good {
    const char* text;
    double constant, per_T;
  };
  for (const Good& g : {Good{"T", 0, 1}, Good{"1.02*T", 0, 1.02}, Good{"T*1.02", 0, 1.02}, Good{"T + 0.5", 0.5, 1},
                        Good{"2*T - 1", -1, 2}, Good{" - 3 + T ", -3, 1}, Good{"1e1", 10, 0}, Good{"T - 0.5*T", 0, 0.5},
                        Good{".5*T+1.5e-1", 0.15, 0.5}}) {
    INFO(g.text);
    std::string problem;
    const auto b = parse_relative_bound(g.text, problem);
    REQUIRE(b);
    CHECK(problem.empty());
    CHECK(b->constant == Approx(g.constant));
    CHECK(b->per_T == Approx(g.per_T));
    CHECK(b->text == g.text);
    CHECK(b->at(10) == Approx(g.constant + 10 * g.per_T));
  }
  struct Bad {
    const char* text;
    const char* problem;
  };
  for (const Bad& b : {Bad{"", "at character 1: expected a number or T"}, Bad{"2*T*3", "at character 4: expected '+', '-' or the end"},
                       Bad{"t", "at character 1: expected a number or T"}, Bad{"T*", "at character 3: expected a number after 'T*'"},
                       Bad{"3*", "at character 3: expected T after '*'"}, Bad{"T +", "at character 4: expected a number or T"},
                       Bad{"inf*T", "at character 1"}, Bad{"1e999*T", "expected a finite number"}, Bad{"T T", "at character 3"},
                       Bad{"(T)", "at character 1"}}) {
    INFO(b.text);
    std::string problem;
    CHECK_FALSE(parse_relative_bound(b.text, problem));
    CHECK(problem.find(b.problem) != std::string::npos);
  }
}

TEST_CASE("convergence_time_max in terms of T: evaluated after --set, written back as given", "[bound][scenario]") {
  const std::string base = test::read_text(test::source_path("scenarios/theorem_square.yaml"));
  const std::string text = test::edit(base, "convergence_time_max: 10,", "convergence_time_max: \"1.02*T\",");
  Scenario sc = parse_scenario(text, "rel.yaml", {});
  REQUIRE(sc.expect.convergence_time_relative);
  CHECK(*sc.expect.convergence_time_max == Approx(10.2));
  sc = parse_scenario(text, "rel.yaml", {Override{"controller.T=20"}});
  CHECK(*sc.expect.convergence_time_max == Approx(20.4));
  CHECK(sc.expect.convergence_time_relative->at(sc.controller.T) == Approx(20.4));
  // Round trip: the resolved YAML keeps the expression, and reads back to the same bound.
  const std::string yaml = scenario_yaml(sc);
  CHECK(yaml.find("convergence_time_max: 1.02*T") != std::string::npos);
  const Scenario again = parse_scenario(yaml, "again.yaml", {});
  REQUIRE(again.expect.convergence_time_relative);
  CHECK(again.expect.convergence_time_relative->text == "1.02*T");
  CHECK(*again.expect.convergence_time_max == Approx(20.4));
  // A plain number stays a plain number.
  const Scenario plain = parse_scenario(base, "plain.yaml", {});
  CHECK_FALSE(plain.expect.convergence_time_relative);
  CHECK(scenario_yaml(plain).find("convergence_time_max: 10\n") != std::string::npos);
}

TEST_CASE("a bad bound text is one located error", "[bound][scenario]") {
  const std::string base = test::read_text(test::source_path("scenarios/theorem_square.yaml"));
  for (const auto& [value, problem] :
       std::vector<std::pair<std::string, std::string>>{{"\"2*T*3\"", "'2*T*3' at character 4: expected '+', '-' or the end"},
                                                        {"\"T - 20\"", "'T - 20' is -10 s at T = 10 s; a time bound must be >= 0"},
                                                        {"\"half T\"", "'half T' at character 1: expected a number or T"}}) {
    INFO(value);
    try {
      (void)parse_scenario(test::edit(base, "convergence_time_max: 10,", "convergence_time_max: " + value + ","), "bad.yaml", {});
      FAIL("accepted");
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find("bad.yaml:24:") == 0);
      CHECK(what.find("expect.convergence_time_max: " + problem) != std::string::npos);
    }
  }
  // T elsewhere: those bounds are not times.
  CHECK_THROWS_WITH(parse_scenario(test::edit(base, "error_at_T_max: 1.0e-3", "error_at_T_max: T"), "bad.yaml", {}),
                    Catch::Contains("expect.error_at_T_max: expected a number, got 'T'"));
}
