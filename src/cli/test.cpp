// bfsim test PATHS: the regression suite of expect: blocks, with JUnit XML.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "bfsim/app/batch.hpp"
#include "bfsim/io/files.hpp"
#include "common.hpp"

namespace bfsim::cli {

namespace {
struct TestArgs {
  std::vector<std::string> paths;
  std::vector<std::string> sets;
  int jobs = 1;
  std::string junit;
  std::string out;
  bool allow_nonunique = false;
  bool force = false;
};

int cmd_test(const TestArgs& a) {
  const std::vector<std::string> files = collect_scenarios(a.paths);
  if (files.empty()) {
    std::cerr << "bfsim test: no scenario files (*.yaml) found in the given paths\n";
    return kExitBadInput;
  }
  BatchOptions opt;
  opt.overrides = to_overrides(a.sets);
  opt.out = a.out;
  opt.force = a.force;
  opt.allow_nonunique = a.allow_nonunique;
  opt.jobs = a.jobs;
  opt.stop = &g_stop;
  const bool tty = isatty(STDERR_FILENO);
  const auto outcomes = run_batch(files, opt, [tty](std::size_t done, std::size_t total, const ScenarioOutcome& o) {
    if (!tty) return;
    std::fprintf(stderr, "\r\033[K  [%zu/%zu] %s", done, total, o.scenario.c_str());
    std::fflush(stderr);
  });
  if (tty) std::fprintf(stderr, "\r\033[K");

  int failed = 0, bad = 0, passed = 0, skipped = 0;
  std::printf("%-22s %-20s %-14s %-14s %s\n", "scenario", "check", "measured", "expected", "result");
  for (const auto& o : outcomes) {
    if (!o.error.empty()) {
      ++bad;
      std::printf("%-22s %-20s %s\n", o.scenario.c_str(), "(load)", ("ERROR " + o.error).c_str());
      continue;
    }
    if (o.skipped) {
      ++skipped;
      std::printf("%-22s %-20s %-14s %-14s %s\n", o.scenario.c_str(), "-", "-", "-", "skipped (no expect block)");
      continue;
    }
    for (const auto& c : o.checks) {
      std::printf("%-22s %-20s %-14s %-14s %s\n", o.scenario.c_str(), c.check.c_str(),
                  c.measured.c_str(), c.expected.c_str(), c.pass ? "pass" : "FAIL");
    }
    (o.passed() ? passed : failed)++;
  }
  std::printf("%d passed, %d failed, %d errors, %d skipped (scenarios)\n", passed, failed, bad, skipped);
  if (!a.junit.empty()) write_file_atomically(a.junit, junit_xml(outcomes));
  if (g_stop.load()) return interrupted_exit_code();
  if (bad > 0) return kExitBadInput;
  if (failed > 0) return 1;
  if (passed == 0) {
    std::cerr << "bfsim test: none of the scenarios has an expect block\n";
    return kExitBadInput;
  }
  return 0;
}
}  // namespace

void add_test(CLI::App& app, Action& action) {
  auto a = std::make_shared<TestArgs>();
  CLI::App* t = app.add_subcommand("test", "Run scenarios with an expect: block as regression tests");
  t->add_option("paths", a->paths, "Scenario files or folders")->required();
  t->add_option("-j,--jobs", a->jobs, "Scenarios run in parallel")->check(CLI::Range(1, 64));
  t->add_option("--junit", a->junit, "Write JUnit XML here");
  t->add_option("--out", a->out, "Also write each run's outputs under this folder");
  t->add_option("--set", a->sets, "Override a field in every scenario (repeatable)");
  t->add_flag("--allow-nonunique", a->allow_nonunique, "Run non-unique formations too");
  t->add_flag("--force", a->force, "Overwrite previous runs under --out");
  t->callback([a, &action] { action = [a] { return cmd_test(*a); }; });
}

}  // namespace bfsim::cli
