#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "bfsim/error.hpp"
#include "bfsim/formation.hpp"
#include "bfsim/report.hpp"
#include "bfsim/scenario.hpp"

namespace bfsim::cli {

namespace {

constexpr int kExitBadInput = 2;

std::vector<Override> to_overrides(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const auto& s : sets) out.push_back({s});
  return out;
}

struct CheckArgs {
  std::string scenario;
  std::vector<std::string> sets;
  bool json = false;
};

int cmd_check(const CheckArgs& a) {
  const Scenario sc = load_scenario(a.scenario, to_overrides(a.sets));
  const Formation f = build_formation(sc);
  if (a.json) {
    std::cout << check_json(sc, f).dump(2) << "\n";
  } else {
    std::cout << check_text(sc, f);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bfsim: finite-time bearing-only formation simulator (Bullet physics, FCL clearance)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "bfsim 0.1.0");

  CheckArgs check;
  CLI::App* c = app.add_subcommand("check", "Check uniqueness (Assumption 1) and conditions (13), (14)");
  c->add_option("scenario", check.scenario, "Scenario file (YAML)")->required();
  c->add_option("--set", check.sets, "Override a field: dotted.path=value (repeatable)");
  c->add_flag("--json", check.json, "Print one JSON object");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << "bfsim 0.1.0\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "bfsim: " << e.what() << " (see bfsim --help)\n";
    return kExitBadInput;
  }

  try {
    if (c->parsed()) return cmd_check(check);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "bfsim: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace bfsim::cli
