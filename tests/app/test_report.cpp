// What `check` reports: the documented JSON keys and the verdicts in the text.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "bfsim/app/report.hpp"
#include "support.hpp"

using namespace bfsim;

TEST_CASE("check_json has the documented keys and the paper's figures", "[report]") {
  const Scenario sc = load_scenario(test::source_path("scenarios/paper_square.yaml"));
  const Formation f = build_formation(sc);
  const auto j = nlohmann::json::parse(check_json(sc, f));
  for (const char* k : {"assumption1", "condition13", "condition14", "H_norm", "ptilde_norm",
                        "min_target_separation", "min_target_pair", "a_bar", "b_bar", "robots",
                        "followers", "edges", "dimension"}) {
    CHECK(j.contains(k));
  }
  CHECK(j["assumption1"]["holds"] == true);
  CHECK(j["assumption1"]["lambda_min_Bff"].get<double>() == Approx(1 - 1 / std::sqrt(2.0)));
  CHECK(j["condition13"]["holds"] == false);
  CHECK(j["condition14"]["applies"] == true);
  CHECK(check_json(sc, f, -1).find('\n') == std::string::npos);  // indent < 0: one line
}

TEST_CASE("check_text states each verdict", "[report]") {
  const Scenario sc = load_scenario(test::source_path("scenarios/theorem_square.yaml"));
  const std::string t = check_text(sc, build_formation(sc));
  CHECK(t.find("Assumption 1") != std::string::npos);
  CHECK(t.find("(13)") != std::string::npos);
  CHECK(t.find("(14)") != std::string::npos);
}

TEST_CASE("format_g is printf's %g with the given digits", "[report]") {
  CHECK(format_g(0.2928932, 4) == "0.2929");
  CHECK(format_g(4.455e-10, 4) == "4.455e-10");
  CHECK(format_g(50, 4) == "50");
}
