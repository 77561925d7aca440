// expect: blocks evaluated against a Summary, by hand.
#include <catch2/catch.hpp>

#include "bfsim/app/expect.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {
Model model_with(const std::vector<Override>& expect) {
  std::vector<Override> sets = expect;
  sets.push_back({"duration=1"});
  return make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"), sets));
}
const CheckResult& find(const std::vector<CheckResult>& r, const std::string& name) {
  for (const auto& c : r) {
    if (c.check == name) return c;
  }
  FAIL("no check " << name);
  return r.front();
}
}  // namespace

TEST_CASE("each expect bound passes at its limit and fails just past it", "[expect]") {
  const Model m = model_with({{"expect={error_final_max: 0.5, min_separation_min: 2, contacts_max: 0, "
                               "convergence_time_max: 10}"}});
  Summary s;
  s.error_final = 0.5;
  s.min_separation = 2;
  s.contacts = 0;
  s.convergence_time = 10 + m.scenario.controller.tick;  // one tick of slack
  auto r = evaluate(m, s);
  REQUIRE(r.size() == 4);
  for (const auto& c : r) CHECK(c.pass);
  CHECK(find(r, "error_final").expected == "<= 0.5");
  CHECK(find(r, "min_separation").expected == ">= 2");
  s.error_final = 0.5000001;
  s.min_separation = 1.9999999;
  s.contacts = 1;
  s.convergence_time = 10 + 1.01 * m.scenario.controller.tick;
  r = evaluate(m, s);
  for (const auto& c : r) CHECK_FALSE(c.pass);
  CHECK(find(r, "contacts").measured == "1");
}

TEST_CASE("a run that never converged or did not complete fails", "[expect]") {
  const Model m = model_with({{"expect={convergence_time_max: 10}"}});
  Summary s;
  auto r = evaluate(m, s);  // convergence_time unset
  CHECK(find(r, "convergence_time").measured == "none");
  CHECK_FALSE(find(r, "convergence_time").pass);
  s.convergence_time = 1;
  s.status = RunStatus::interrupted;
  r = evaluate(m, s);
  CHECK(find(r, "convergence_time").pass);
  CHECK(find(r, "status").measured == "interrupted");
  CHECK_FALSE(find(r, "status").pass);
}
