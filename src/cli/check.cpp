// bfsim check SCENARIO: Assumption 1 and conditions (13), (14), for people or as JSON; exit 0
// when the targets are unique, 1 when not (or, with --strict, when (13) or (14) fails), 2 bad input.
#include <iostream>

#include "bfsim/app/report.hpp"
#include "bfsim/formation/formation.hpp"
#include "bfsim/scenario/validate.hpp"
#include "common.hpp"

namespace bfsim::cli {

namespace {
struct CheckArgs {
  std::string scenario;
  std::vector<std::string> sets;
  bool json = false;
  bool strict = false;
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
  // Exit 1 when the targets are not unique (run would refuse them). (13) and (14) are sufficient
  // conditions only: they fail the check only under --strict ((14) when the law is finite_time).
  if (!f.uniqueness.holds) return 1;
  if (a.strict && (!f.condition13.holds || (sc.finite_time() && !f.condition14.holds))) return 1;
  return 0;
}
}  // namespace

void add_check(CLI::App& app, Action& action) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* c = app.add_subcommand("check", "Check uniqueness (Assumption 1) and conditions (13), (14)");
  c->add_option("scenario", a->scenario, "Scenario file (YAML)")->required();
  c->add_option("--set", a->sets, "Override a field: dotted.path=value (repeatable)");
  c->add_flag("--json", a->json, "Print one JSON object");
  c->add_flag("--strict", a->strict, "Exit 1 also when condition (13) or (14) fails (sufficient conditions)");
  c->callback([a, &action] { action = [a] { return cmd_check(*a); }; });
}

}  // namespace bfsim::cli
