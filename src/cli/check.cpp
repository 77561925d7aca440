// bfsim check SCENARIO: Assumption 1 and conditions (13), (14), for people or as JSON.
#include <iostream>

#include "bfsim/app/report.hpp"
#include "bfsim/model/formation.hpp"
#include "bfsim/spec/validate.hpp"
#include "common.hpp"

namespace bfsim::cli {

namespace {
struct CheckArgs {
  std::string scenario;
  std::vector<std::string> sets;
  bool json = false;
};

int cmd_check(const CheckArgs& a) {
  const Scenario sc = load_scenario(a.scenario, to_overrides(a.sets));
  validate(sc);
  const Formation f = build_formation(sc);
  if (a.json) {
    std::cout << check_json(sc, f) << "\n";
  } else {
    std::cout << check_text(sc, f);
  }
  return 0;
}
}  // namespace

void add_check(CLI::App& app, Action& action) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* c = app.add_subcommand("check", "Check uniqueness (Assumption 1) and conditions (13), (14)");
  c->add_option("scenario", a->scenario, "Scenario file (YAML)")->required();
  c->add_option("--set", a->sets, "Override a field: dotted.path=value (repeatable)");
  c->add_flag("--json", a->json, "Print one JSON object");
  c->callback([a, &action] { action = [a] { return cmd_check(*a); }; });
}

}  // namespace bfsim::cli
