// bfsim test PATHS: the regression suite of expect: blocks, with JUnit XML.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "bfsim/app/batch.hpp"
#include "bfsim/io/files.hpp"
#include "bfsim/core/error.hpp"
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
  bool force_size = false;
};

// The JUnit target is checked before hours of running, not after: a regular file or nothing, in
// an existing folder, and not one of the scenario files.
void check_junit_target(const std::string& junit, const std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  check_output_file(junit, "--junit");
  const fs::path parent = fs::path(junit).has_parent_path() ? fs::path(junit).parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError({junit, 0, 0}, "--junit", "its folder does not exist");
  for (const auto& f : files) {
    if (fs::equivalent(junit, f, ec)) throw InputError({junit, 0, 0}, "--junit", "is one of the scenario files");
  }
}

int cmd_test(const TestArgs& a) {
  const std::vector<std::string> files = collect_scenarios(a.paths);
  if (files.empty()) {
    std::cerr << "bfsim test: no scenario files (*.yaml) found in the given paths\n";
    return kExitBadInput;
  }
  if (!a.junit.empty()) check_junit_target(a.junit, files);
  if (!a.out.empty()) check_output_folder(a.out, "--out");
  StopScope scope;
  BatchOptions opt;
  opt.overrides = to_overrides(a.sets);
  opt.out = a.out;
  opt.force = a.force;
  opt.force_size = a.force_size;
  opt.allow_nonunique = a.allow_nonunique;
  opt.jobs = a.jobs;
  opt.stop = &g_stop;
  check_unique_names(files, opt);  // before anything runs
  const bool tty = isatty(STDERR_FILENO);
  const auto outcomes = run_batch(files, opt, [tty](std::size_t done, std::size_t total, const ScenarioOutcome& o) {
    if (!tty) return;
    std::fprintf(stderr, "\r\033[K  [%zu/%zu] %s", done, total, o.scenario.c_str());
    std::fflush(stderr);
  });
  if (tty) std::fprintf(stderr, "\r\033[K");

  int failed = 0, bad = 0, passed = 0, skipped = 0, broken = 0;
  std::printf("%-22s %-20s %-14s %-14s %s\n", "scenario", "check", "measured", "expected", "result");
  for (const auto& o : outcomes) {
    if (!o.error.empty()) {
      ++(o.output_error ? broken : bad);
      std::printf("%-22s %-20s %s\n", o.scenario.c_str(), "(load)", ("ERROR " + o.error).c_str());
      continue;
    }
    if (o.not_run) {
      ++skipped;
      std::printf("%-22s %-20s %-14s %-14s %s\n", o.scenario.c_str(), "-", "-", "-", "not run (interrupted)");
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
  std::printf("%d passed, %d failed, %d errors, %d skipped (scenarios)\n", passed, failed, bad + broken, skipped);
  std::fflush(stdout);  // a closed pipe (`| head`) fails here harmlessly: SIGPIPE is ignored
  if (!a.junit.empty()) write_file_atomically(a.junit, junit_xml(outcomes), "--junit");
  if (g_stop.load()) return interrupted_exit_code();
  if (bad > 0) return kExitBadInput;
  if (failed > 0 || broken > 0) return 1;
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
  t->add_flag("--force-size", a->force_size, "Allow run folders larger than 2 GiB under --out");
  t->callback([a, &action] { action = [a] { return cmd_test(*a); }; });
}

}  // namespace bfsim::cli
