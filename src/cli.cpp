#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "bfsim/error.hpp"
#include "bfsim/expect.hpp"
#include "bfsim/formation.hpp"
#include "bfsim/recorder.hpp"
#include "bfsim/report.hpp"
#include "bfsim/scenario.hpp"
#include "bfsim/simulation.hpp"

namespace bfsim::cli {

namespace {

constexpr int kExitBadInput = 2;

// Set by SIGINT/SIGTERM; the run loop stops at the next tick and writes consistent outputs.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupted_exit_code() { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); }

std::string fmt(double v, int prec = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

std::string fmt_opt(const std::optional<double>& v, const char* unit = "") {
  return v ? fmt(*v) + unit : std::string("n/a");
}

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

struct RunArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out;
  bool allow_nonunique = false;
  bool quiet = false;
};

std::string human_summary(const Model& m, const Summary& s, const std::string& dir) {
  const Scenario& sc = m.scenario;
  const auto& names = sc.robots;
  std::string o;
  o += sc.name + ": " + s.status + ", " + fmt(s.sim_seconds) + " s simulated in " +
       fmt(s.wall_seconds, 3) + " s wall (" + fmt(s.real_time_factor, 3) + "x real time)\n";
  o += "  error ||p - p*||   initial " + fmt(s.error_initial) + " m, at T = " + fmt(sc.controller.T) +
       " s: " + fmt_opt(s.error_at_T, " m") + ", final " + fmt(s.error_final) + " m\n";
  o += "  convergence        " +
       (s.convergence_time ? "error <= " + fmt(sc.tolerance) + " m from t = " + fmt(*s.convergence_time) + " s"
                           : "not reached (tolerance " + fmt(sc.tolerance) + " m)") + "\n";
  o += "  min separation     " + fmt(s.min_separation) + " m (" + names[s.min_separation_pair.first].name +
       "-" + names[s.min_separation_pair.second].name + " at t = " + fmt(s.min_separation_time) +
       " s), gamma = " + fmt(sc.collision.gamma) + " m, " + std::to_string(s.gamma_violations) +
       " gamma violations, " + std::to_string(s.contacts) + " contacts\n";
  o += "  control            max ||u|| = " + fmt(s.max_control_norm) + " at t = " +
       fmt(s.max_control_norm_time) + " s; ||u|| at T - tick = " + fmt_opt(s.control_norm_T_minus_tick) +
       "; jump at T = " + fmt_opt(s.control_jump_at_T) + "\n";
  if (!dir.empty()) o += "  outputs            " + dir + "/{trajectory,metrics,events}.csv, summary.json\n";
  return o;
}

// Progress on a terminal only: one line, rewritten in place.
std::function<void(double, double)> progress_printer(const std::string& name) {
  if (!isatty(STDERR_FILENO)) return {};
  return [name](double t, double duration) {
    std::fprintf(stderr, "\r  %s: t = %.1f / %.1f s (%3.0f%%)", name.c_str(), t, duration,
                 100.0 * t / duration);
    std::fflush(stderr);
  };
}

int cmd_run(const RunArgs& a) {
  const Model m = make_model(load_scenario(a.scenario, to_overrides(a.sets)), a.allow_nonunique);
  const std::string dir = a.out.empty() ? "runs/" + m.scenario.name : a.out;
  Recorder rec(m, dir);
  RunControl ctl;
  ctl.stop = &g_stop;
  ctl.on_tick = [&rec](const Model& mm, const State& st) { rec.on_tick(mm, st); };
  if (!a.quiet) ctl.on_progress = progress_printer(m.scenario.name);
  const Summary s = simulate(m, ctl);
  if (ctl.on_progress) std::fprintf(stderr, "\r\033[K");
  rec.finish(m, s);
  if (!a.quiet) std::cout << human_summary(m, s, dir);
  return s.status == "interrupted" ? interrupted_exit_code() : 0;
}

struct TestArgs {
  std::vector<std::string> paths;
  std::vector<std::string> sets;
  int jobs = 1;
  std::string junit;
  std::string out;
  bool allow_nonunique = false;
};

// Scenario files named by the user: files as given, folders searched (recursively) for *.yaml.
std::vector<std::string> collect_scenarios(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::recursive_directory_iterator(p, ec)) {
        const auto ext = e.path().extension();
        if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml")) found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);  // a missing file is reported as that scenario's error
    }
  }
  return files;
}

ScenarioOutcome test_one(const std::string& path, const TestArgs& a) {
  ScenarioOutcome o;
  o.path = path;
  o.scenario = path;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Scenario sc = load_scenario(path, to_overrides(a.sets));
    o.scenario = sc.name;
    if (sc.expect.empty()) {
      o.skipped = true;
      return o;
    }
    const Model m = make_model(std::move(sc), a.allow_nonunique);
    RunControl ctl;
    ctl.stop = &g_stop;
    std::unique_ptr<Recorder> rec;
    if (!a.out.empty()) {
      rec = std::make_unique<Recorder>(m, std::filesystem::path(a.out) / m.scenario.name);
      ctl.on_tick = [&rec](const Model& mm, const State& st) { rec->on_tick(mm, st); };
    }
    const Summary s = simulate(m, ctl);
    if (rec) rec->finish(m, s);
    o.checks = evaluate(m, s);
  } catch (const InputError& e) {
    o.error = e.what();
  }
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

int cmd_test(const TestArgs& a) {
  const std::vector<std::string> files = collect_scenarios(a.paths);
  if (files.empty()) {
    std::cerr << "bfsim test: no scenario files (*.yaml) found in the given paths\n";
    return kExitBadInput;
  }
  std::vector<ScenarioOutcome> outcomes(files.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print_mutex;
  const bool tty = isatty(STDERR_FILENO);
  auto worker = [&] {
    for (std::size_t k = next++; k < files.size(); k = next++) {
      outcomes[k] = test_one(files[k], a);
      const std::size_t d = ++done;
      if (tty) {
        std::lock_guard<std::mutex> lock(print_mutex);
        std::fprintf(stderr, "\r\033[K  [%zu/%zu] %s", d, files.size(), outcomes[k].scenario.c_str());
        std::fflush(stderr);
      }
    }
  };
  const int jobs = std::clamp(a.jobs, 1, 64);
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(files.size())); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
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

int main(int argc, char** argv) {
  CLI::App app{"bfsim: finite-time bearing-only formation simulator (Bullet physics, FCL clearance)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "bfsim 0.1.0");

  CheckArgs check;
  CLI::App* c = app.add_subcommand("check", "Check uniqueness (Assumption 1) and conditions (13), (14)");
  c->add_option("scenario", check.scenario, "Scenario file (YAML)")->required();
  c->add_option("--set", check.sets, "Override a field: dotted.path=value (repeatable)");
  c->add_flag("--json", check.json, "Print one JSON object");

  RunArgs run;
  CLI::App* r = app.add_subcommand("run", "Simulate a scenario and write its outputs");
  r->add_option("scenario", run.scenario, "Scenario file (YAML)")->required();
  r->add_option("--out", run.out, "Output folder (default runs/<name>)");
  r->add_option("--set", run.sets, "Override a field: dotted.path=value (repeatable)");
  r->add_flag("--allow-nonunique", run.allow_nonunique,
              "Simulate even if the target formation is not unique (Assumption 1 fails)");
  r->add_flag("-q,--quiet", run.quiet, "No progress and no summary on the terminal");

  TestArgs test;
  CLI::App* t = app.add_subcommand("test", "Run scenarios with an expect: block as regression tests");
  t->add_option("paths", test.paths, "Scenario files or folders")->required();
  t->add_option("-j,--jobs", test.jobs, "Scenarios run in parallel")->check(CLI::Range(1, 64));
  t->add_option("--junit", test.junit, "Write JUnit XML here");
  t->add_option("--out", test.out, "Also write each run's outputs under this folder");
  t->add_option("--set", test.sets, "Override a field in every scenario (repeatable)");
  t->add_flag("--allow-nonunique", test.allow_nonunique, "Run non-unique formations too");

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
    install_signal_handlers();
    if (c->parsed()) return cmd_check(check);
    if (r->parsed()) return cmd_run(run);
    if (t->parsed()) return cmd_test(test);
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
