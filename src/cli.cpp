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
#include "bfsim/generate.hpp"
#include "bfsim/recorder.hpp"
#include "bfsim/renderer.hpp"
#include "bfsim/report.hpp"
#include "bfsim/scenario.hpp"
#include "bfsim/simulation.hpp"
#include "bfsim/video.hpp"

#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstring>
#include <map>

extern char** environ;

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

std::string fmt(double v, int prec = 4) { return format_g(v, prec); }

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

std::string python_exe() {
  if (const char* p = std::getenv("BFSIM_PYTHON")) return p;
  return "/usr/bin/python3";  // Debian's: it sees python3-matplotlib
}

std::string tools_dir() {
  if (const char* p = std::getenv("BFSIM_TOOLS_DIR")) return p;
  return BFSIM_TOOLS_DIR;
}

// Runs a program with an argument vector (no shell); returns its exit code, -1 if it cannot start.
int spawn_wait(const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// PNG plots of a run folder, by tools/plot.py on Debian's python3 + matplotlib.
void make_plots(const std::string& run_dir) {
  const std::string py = python_exe();
  const std::string script = tools_dir() + "/plot.py";
  if (access(py.c_str(), X_OK) != 0) {
    throw std::runtime_error(py + " not found: install the Debian packages python3 and python3-matplotlib");
  }
  const int rc = spawn_wait({py, script, run_dir});
  if (rc == 3) throw std::runtime_error("matplotlib is missing: install the Debian package python3-matplotlib");
  if (rc != 0) throw std::runtime_error("plotting failed (" + script + " exited " + std::to_string(rc) + ")");
}

struct RunArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out;
  bool allow_nonunique = false;
  bool quiet = false;
  bool plots = false;
  bool force = false;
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
  prepare_output_dir(dir, a.force);
  Recorder rec(m, dir);
  RunControl ctl;
  ctl.stop = &g_stop;
  ctl.on_tick = [&rec](const Model& mm, const State& st) { rec.on_tick(mm, st); };
  if (!a.quiet) ctl.on_progress = progress_printer(m.scenario.name);
  const Summary s = simulate(m, ctl);
  if (ctl.on_progress) std::fprintf(stderr, "\r\033[K");
  rec.finish(m, s);
  if (!a.quiet) std::cout << human_summary(m, s, dir);
  if (a.plots && s.status == "completed") {
    make_plots(dir);
    if (!a.quiet) std::cout << "  plots              " << dir << "/fig*.png\n";
  }
  if (s.status == "interrupted") return interrupted_exit_code();
  if (s.status != "completed") {
    std::cerr << "bfsim run: " << m.scenario.source << ": the simulation stopped: " << s.status
              << " at t = " << s.sim_seconds << " s (see events.csv)\n";
    return 1;
  }
  return 0;
}

struct TestArgs {
  std::vector<std::string> paths;
  std::vector<std::string> sets;
  int jobs = 1;
  std::string junit;
  std::string out;
  bool allow_nonunique = false;
  bool force = false;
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
      prepare_output_dir(std::filesystem::path(a.out) / m.scenario.name, a.force);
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

// ---- render -------------------------------------------------------------------------------

struct RenderArgs {
  std::vector<std::string> inputs;
  std::vector<std::string> sets;
  std::string out;
  int width = 1280, height = 720, fps = 30, jobs = 1;
  double speed = 0, zoom = 1;
  bool frames = false, allow_nonunique = false, force = false;
  std::string gl = "osmesa", view = "auto", preset = "veryfast";
};

// One input of a render batch: a run folder is rendered as recorded; a scenario is run first.
// Reports progress as lines "P done total" on `fd`, and the result as "OK frames seconds path".
int render_one(const std::string& input, const RenderArgs& a, bool many, int fd) {
  namespace fs = std::filesystem;
  auto say = [fd](const std::string& line) {
    const std::string l = line + "\n";
    (void)!::write(fd, l.data(), l.size());
  };
  try {
    fs::path run_dir;
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      run_dir = input;
    } else {
      const Model m = make_model(load_scenario(input, to_overrides(a.sets)), a.allow_nonunique);
      run_dir = a.out.empty() ? fs::path("runs") / m.scenario.name
                : many      ? fs::path(a.out) / m.scenario.name
                            : fs::path(a.out);
      prepare_output_dir(run_dir, a.force);
      Recorder rec(m, run_dir);
      RunControl ctl;
      ctl.stop = &g_stop;
      ctl.on_tick = [&rec](const Model& mm, const State& st) { rec.on_tick(mm, st); };
      const Summary sum = simulate(m, ctl);
      rec.finish(m, sum);
      if (sum.status == "interrupted") {
        say("ERR interrupted during the simulation");
        return interrupted_exit_code();
      }
    }
    const RecordedRun run = load_run(run_dir);
    fs::path out_dir = run_dir;
    if (fs::is_directory(input, ec) && !a.out.empty()) {
      out_dir = many ? fs::path(a.out) / run.scenario.name : fs::path(a.out);
    }
    VideoOptions vo;
    vo.render.width = a.width;
    vo.render.height = a.height;
    vo.render.gl = a.gl;
    vo.render.view = a.view;
    vo.render.zoom = a.zoom;
    vo.fps = a.fps;
    vo.speed = a.speed;
    vo.frames = a.frames;
    vo.preset = a.preset;
    if (const char* ff = std::getenv("BFSIM_FFMPEG")) vo.ffmpeg = ff;
    const VideoResult r = render_video(run, vo, out_dir, [&](int done, int total) {
      if (done % 5 == 0 || done == total) say("P " + std::to_string(done) + " " + std::to_string(total));
    }, &g_stop);
    if (r.interrupted) {
      say("ERR interrupted after " + std::to_string(r.frames) + " frames");
      return interrupted_exit_code();
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", r.seconds);
    say("OK " + std::to_string(r.frames) + " " + buf + " " + r.output.string());
    return 0;
  } catch (const InputError& e) {
    say(std::string("ERR ") + e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    say(std::string("ERR ") + e.what());
    return 1;
  }
}

struct Job {
  std::string input;
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;
  int done = 0, total = 0, exit_code = -1, frames = 0;
  std::string status = "waiting", message, output, seconds;
};

std::string base_name(const std::string& p) {
  std::string s = p;
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return std::filesystem::path(s).filename().string();
}

int cmd_render(const RenderArgs& a) {
  const auto providers = Renderer::providers();
  if (std::find(providers.begin(), providers.end(), a.gl) == providers.end()) {
    std::string list;
    for (const auto& p : providers) list += (list.empty() ? "" : ", ") + p;
    throw InputError({"--gl", 0, 0}, "--gl", "'" + a.gl + "' is not available; built with: " + list);
  }
  const bool many = a.inputs.size() > 1;
  const int jobs = std::clamp(a.jobs, 1, 64);
  // llvmpipe starts its own rasteriser threads; share the cores between parallel jobs.
  if (!std::getenv("LP_NUM_THREADS")) {
    const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
    setenv("LP_NUM_THREADS", std::to_string(std::max(1L, cores / jobs)).c_str(), 1);
  }
  std::vector<Job> all(a.inputs.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k].input = a.inputs[k];
  const bool tty = isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next = 0;
  int running = 0;
  auto start = [&](Job& j) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("cannot create a pipe");
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      _exit(render_one(j.input, a, many, fds[1]));
    }
    close(fds[1]);
    j.pid = pid;
    j.fd = fds[0];
    j.status = "running";
    ++running;
  };
  auto progress_line = [&] {
    if (!tty) return;
    int finished = 0;
    double frac_sum = 0;
    std::string parts;
    for (const Job& j : all) {
      if (j.status == "ok" || j.status == "failed") {
        ++finished;
        frac_sum += 1;
      } else if (j.status == "running") {
        const double f = j.total > 0 ? static_cast<double>(j.done) / j.total : 0;
        frac_sum += f;
        parts += "  " + base_name(j.input) + " " + std::to_string(static_cast<int>(100 * f)) + "%";
      }
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double frac = frac_sum / static_cast<double>(all.size());
    std::string eta = frac > 0.02 ? fmt(elapsed * (1 - frac) / frac, 2) + " s" : "?";
    std::fprintf(stderr, "\r\033[K render %d/%zu done, %3.0f%%, ETA %s |%s", finished, all.size(),
                 100 * frac, eta.c_str(), parts.c_str());
    std::fflush(stderr);
  };
  while (next < all.size() || running > 0) {
    while (running < jobs && next < all.size() && !g_stop.load()) start(all[next++]);
    if (g_stop.load()) {
      for (Job& j : all) {
        if (j.status == "running") kill(j.pid, SIGINT);
      }
    }
    std::vector<pollfd> pfds;
    std::vector<Job*> owners;
    for (Job& j : all) {
      if (j.status == "running") {
        pfds.push_back({j.fd, POLLIN, 0});
        owners.push_back(&j);
      }
    }
    if (pfds.empty()) break;
    const int n = poll(pfds.data(), pfds.size(), 200);
    if (n < 0 && errno != EINTR) break;
    for (std::size_t k = 0; k < pfds.size(); ++k) {
      if (!(pfds[k].revents & (POLLIN | POLLHUP))) continue;
      Job& j = *owners[k];
      char buf[4096];
      const ssize_t got = read(j.fd, buf, sizeof buf);
      if (got > 0) {
        j.buffer.append(buf, static_cast<std::size_t>(got));
        for (auto nl = j.buffer.find('\n'); nl != std::string::npos; nl = j.buffer.find('\n')) {
          const std::string line = j.buffer.substr(0, nl);
          j.buffer.erase(0, nl + 1);
          std::istringstream ls(line);
          std::string tag;
          ls >> tag;
          if (tag == "P") {
            ls >> j.done >> j.total;
          } else if (tag == "OK") {
            ls >> j.frames >> j.seconds;
            std::getline(ls >> std::ws, j.output);
          } else if (tag == "ERR") {
            std::getline(ls >> std::ws, j.message);
          }
        }
        continue;
      }
      // EOF: the child is done.
      close(j.fd);
      int st = 0;
      while (waitpid(j.pid, &st, 0) < 0 && errno == EINTR) {
      }
      j.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      if (j.exit_code != 0 && j.message.empty()) j.message = "crashed (exit " + std::to_string(j.exit_code) + ")";
      j.status = j.exit_code == 0 ? "ok" : "failed";
      --running;
    }
    progress_line();
  }
  if (tty) std::fprintf(stderr, "\r\033[K");
  int failed = 0, bad = 0;
  std::printf("%-34s %-8s %7s %8s  %s\n", "input", "status", "frames", "seconds", "output");
  for (const Job& j : all) {
    const bool ok = j.status == "ok";
    if (!ok) {
      ++failed;
      if (j.exit_code == kExitBadInput) ++bad;
    }
    std::printf("%-34s %-8s %7d %8s  %s\n", j.input.c_str(), ok ? "ok" : (j.status == "waiting" ? "skipped" : "FAILED"),
                j.frames, j.seconds.empty() ? "-" : j.seconds.c_str(), ok ? j.output.c_str() : j.message.c_str());
  }
  if (g_stop.load()) return interrupted_exit_code();
  if (failed == 0) return 0;
  return bad == failed ? kExitBadInput : 1;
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
  r->add_flag("--force", run.force, "Overwrite a previous run in the output folder");

  TestArgs test;
  CLI::App* t = app.add_subcommand("test", "Run scenarios with an expect: block as regression tests");
  t->add_option("paths", test.paths, "Scenario files or folders")->required();
  t->add_option("-j,--jobs", test.jobs, "Scenarios run in parallel")->check(CLI::Range(1, 64));
  t->add_option("--junit", test.junit, "Write JUnit XML here");
  t->add_option("--out", test.out, "Also write each run's outputs under this folder");
  t->add_option("--set", test.sets, "Override a field in every scenario (repeatable)");
  t->add_flag("--allow-nonunique", test.allow_nonunique, "Run non-unique formations too");
  t->add_flag("--force", test.force, "Overwrite previous runs under --out");

  RenderArgs render;
  CLI::App* v = app.add_subcommand("render", "Render run folders or scenarios to MP4 (or PNG frames)");
  v->add_option("inputs", render.inputs, "Run folders (rendered as recorded) or scenario files (run first)")->required();
  v->add_option("--out", render.out, "Output folder (default: the run folder)");
  v->add_option("--width", render.width, "Frame width [px]")->check(CLI::Range(16, 7680));
  v->add_option("--height", render.height, "Frame height [px]")->check(CLI::Range(16, 4320));
  v->add_option("--fps", render.fps, "Video frames per second")->check(CLI::Range(1, 240));
  v->add_option("--speed", render.speed, "Simulated seconds per video second (default: ~15 s video)")
      ->check(CLI::PositiveNumber);
  v->add_flag("--frames", render.frames, "Write numbered PNGs instead of video.mp4");
  v->add_option("-j,--jobs", render.jobs, "Inputs rendered in parallel (processes)")->check(CLI::Range(1, 64));
  v->add_option("--gl", render.gl, "OpenGL provider")->check(CLI::IsMember({"osmesa", "egl"}));
  v->add_option("--view", render.view, "Camera")->check(CLI::IsMember({"auto", "top", "three-quarter", "orbit"}));
  v->add_option("--zoom", render.zoom, "Camera zoom (> 1 closer)")->check(CLI::PositiveNumber);
  v->add_option("--preset", render.preset, "x264 preset")->check(CLI::IsMember({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow"}));
  v->add_option("--set", render.sets, "Override a field of scenario inputs (repeatable)");
  v->add_flag("--allow-nonunique", render.allow_nonunique, "Run non-unique formations too");
  v->add_flag("--force", render.force, "Overwrite previous runs when scenario inputs are run first");

  GenerateOptions gen;
  std::string gen_out;
  CLI::App* g = app.add_subcommand("generate", "Write a large bearing-rigid lattice scenario");
  g->add_option("--robots", gen.robots, "Robots")->required()->check(CLI::Range(3, 10000000));
  g->add_option("--dimension", gen.dimension, "2 or 3")->check(CLI::IsMember({2, 3}));
  g->add_option("--leaders", gen.leaders, "Leaders (spread by farthest-point sampling)")->check(CLI::Range(2, 10000000));
  g->add_option("--seed", gen.seed, "Seed of the start offsets");
  g->add_option("--offset", gen.offset, "Max start offset from the target [m] (default 0.15 spacing)")
      ->check(CLI::PositiveNumber);
  g->add_option("--spacing", gen.spacing, "Lattice spacing [m]")->check(CLI::PositiveNumber);
  g->add_option("--out", gen_out, "Scenario file to write")->required();

  std::string plot_dir;
  CLI::App* pl = app.add_subcommand("plot", "PNG plots of a run folder (Fig. 1-3 of the paper and more)");
  pl->add_option("run_dir", plot_dir, "Run folder")->required();
  r->add_flag("--plots", run.plots, "Also write the PNG plots into the output folder");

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
    if (v->parsed()) return cmd_render(render);
    if (g->parsed()) {
      std::string text;
      try {
        text = generate_scenario(gen);
      } catch (const std::invalid_argument& e) {
        throw InputError({"generate", 0, 0}, "", e.what());
      }
      write_file_atomically(gen_out, text);
      std::cout << "wrote " << gen_out << " (" << gen.robots << " robots, d = " << gen.dimension << ")\n";
      return 0;
    }
    if (pl->parsed()) {
      (void)load_run(plot_dir);  // a clear error for a folder that is not a run
      make_plots(plot_dir);
      std::cout << "plots written to " << plot_dir << "/fig{1_trajectories,2_controls,3_error,4_separation}.png\n";
      return 0;
    }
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
