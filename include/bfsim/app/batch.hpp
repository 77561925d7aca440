// Batches of runs: the regression suite behind `bfsim test` (and, later, sweeps), run in the
// library so that the CLI, the tests and other front ends share one pipeline.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bfsim/app/expect.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

struct ScenarioOutcome {
  std::string path;
  std::string scenario;           // name, or the path when it could not be read
  std::string error;              // bad input (or, with output_error, a refused write): one line
  bool output_error = false;      // the error is the disk refusing a write (exit 1, not 2)
  bool skipped = false;           // no expect block
  std::vector<CheckResult> checks;
  double wall_seconds = 0;
  bool interrupted = false;       // stopped by the stop flag before it finished
  bool not_run = false;           // the stop flag was set before it started: nothing was run
  bool passed() const;
};

struct BatchOptions {
  std::vector<Override> overrides;   // applied to every scenario
  std::filesystem::path out;         // each run's folder under out/<name>; empty: none written
  bool force = false;                // replace previous runs under `out`
  bool allow_nonunique = false;
  bool force_size = false;           // allow run folders above kMaxRunBytes (io/recorder.hpp)
  int jobs = 1;                      // scenarios run in parallel (threads)
  const std::atomic<bool>* stop = nullptr;
};

// Scenario files named by the user: files as given, folders searched (recursively) for *.yaml.
std::vector<std::string> collect_scenarios(const std::vector<std::string>& paths);

// With `opt.out`, two scenarios of one name would write one folder: refuses (InputError naming
// both files) before anything runs. Files that cannot be read are left to test_scenario.
void check_unique_names(const std::vector<std::string>& files, const BatchOptions& opt);

// Loads, runs and evaluates one scenario's expect block. Any error (bad input, a full disk, an
// exception of any type) becomes `error`, never a throw.
ScenarioOutcome test_scenario(const std::string& path, const BatchOptions& opt);

// Every file, `opt.jobs` at a time; outcomes in the order of `files`. Once `opt.stop` is set no
// further scenario starts (those are `not_run`). `on_done(done, total,
// outcome)` is called (serialised) as each finishes.
std::vector<ScenarioOutcome> run_batch(
    const std::vector<std::string>& files, const BatchOptions& opt,
    const std::function<void(std::size_t, std::size_t, const ScenarioOutcome&)>& on_done = {});

std::string junit_xml(const std::vector<ScenarioOutcome>& outcomes);

}  // namespace bfsim
