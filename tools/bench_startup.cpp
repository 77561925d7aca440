// Start-up benchmark: where the time goes from a scenario file to the first control tick, by
// stage, for generated lattices of growing size (each size in its own process, best of
// --repeat): read the file, parse the YAML, validate, build the formation (graph, g*, B_ff)
// and its eigenvalue checks, the rest of the model (sensor, law), the first tick (Bullet world
// and FCL trees built, one control tick), one after the other; `stages` is their sum. `total` is
// what a user waits for, timed end to end in a process of its own on `bfsim run`'s path: read,
// parse, prepare() (the model, with the first State's world built beside its eigen-checks) and
// the first tick, after warm_heap() as `bfsim run` calls it (app/heap.hpp). Also the growth per
// 10x robots, to show which stages are linear. Not a timed test: CI runs `--smoke`.
//
// --solves adds a line per size with each eigen-solve timed alone and the method that gave it.
//
// Usage: build/bench_startup [--smoke] [--markdown] [--cpu] [--solves] [--sizes 1000,10000,100000]
//                            [--repeat N]
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/app/heap.hpp"
#include "bfsim/control/registry.hpp"
#include "bfsim/sensing/sensor.hpp"
#include "bfsim/model/model.hpp"
#include "bfsim/sim/prepare.hpp"
#include "bfsim/sim/state.hpp"
#include "bfsim/sim/step.hpp"
#include "bfsim/scenario/validate.hpp"
#include "fresh_process.hpp"

using namespace bfsim;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kStages = 9;
const char* const kStageNames[kStages] = {"read",  "parse",      "validate", "formation", "eigen",
                                          "model", "first_tick", "stages",   "total"};
constexpr int kTotal = 8;  // measured on its own (measure_path), not a sum

struct Times {
  double s[kStages] = {};
  double solve[3] = {};  // --solves: lambda_min(B_ff), lambda_max(B_ff), lambda_max(L) alone
  EigenMethod solve_method[3] = {};
};
const char* const kSolveNames[3] = {"lmin_Bff", "lmax_Bff", "lmax_L"};

// --solves: also time each of the three eigen-solves alone (after the stages, one thread).
bool g_solves = false;

// --cpu: process CPU time (all threads) instead of wall time; steadier on a loaded machine, but
// it counts the second eigen-solve thread's work instead of hiding it.
bool g_cpu = false;

double now_s() {
  if (g_cpu) {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

double since(double t0) { return now_s() - t0; }

std::string read_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// `bfsim run`'s path to its first tick, end to end: the stages overlap there.
double measure_path(const std::string& file) {
  const double t0 = now_s();
  warm_heap(start_up_heap_bytes(std::filesystem::file_size(file)));  // as `bfsim run` does
  Scenario sc = parse_scenario(read_file(file), file);
  ModelOptions opt;
  opt.allow_nonunique = true;
  Prepared p = prepare(std::move(sc), opt);
  control_tick(p.model, p.state);
  return since(t0);
}

Times measure(const std::string& file) {
  Times t;
  auto t0 = now_s();
  const std::string text = read_file(file);
  t.s[0] = since(t0);
  t0 = now_s();
  Scenario sc = parse_scenario(text, file);  // includes one validate()
  t.s[1] = since(t0);
  t0 = now_s();
  validate(sc);
  t.s[2] = since(t0);
  t.s[1] -= t.s[2];  // parse alone
  // The formation without its eigen-checks is not a public step: time build_formation whole
  // and the three eigen-solves it contains on their own, and report the difference.
  t0 = now_s();
  const Formation f = build_formation(sc);
  const double whole = since(t0);
  // The three solves as build_formation runs them (formation_spectrum: two threads), with L, the
  // graph Laplacian, assembled outside the clock.
  const Eigen::SparseMatrix<double> L = graph_laplacian(f);
  t0 = now_s();
  (void)formation_spectrum(f.B_ff, L, 400);
  t.s[4] = since(t0);
  if (g_solves) {  // each solve alone on this thread
    t0 = now_s();
    t.solve_method[0] = lambda_min_psd_verified(f.B_ff, 400).method;
    t.solve[0] = since(t0);
    t0 = now_s();
    t.solve_method[1] = lambda_max_psd_verified(f.B_ff, 400).method;
    t.solve[1] = since(t0);
    t0 = now_s();
    t.solve_method[2] = lambda_max_psd_verified(L, 400).method;
    t.solve[2] = since(t0);
  }
  t.s[3] = std::max(0.0, whole - t.s[4]);
  // make_model = validate + build_formation + the rest (the scenario's copy, sensor, law, the
  // per-robot plant tables). The rest timed on its own with the formation above: as the
  // difference make_model - validate - build_formation it carried the run-to-run spread of the
  // eigen-solves (seconds at 100 000 robots), not its own cost.
  t0 = now_s();
  {
    const Scenario copy = sc;  // make_model takes the scenario by value
    auto sensor = make_sensor(copy, f);
    auto law = make_law(copy.controller.law, law_design(copy, f));
    std::vector<MotorSpec> motors;
    std::vector<int> driven;
    for (int i = 0; i < copy.n(); ++i) {
      motors.push_back({copy.robots[i].mass, copy.motor_tau_of(i), copy.max_force_of(i)});
      if (copy.body_of(i) == BodyKind::dynamic) driven.push_back(i);
    }
  }
  t.s[5] = since(t0);
  Model m = make_model(sc, true);
  t0 = now_s();
  State s(m);
  control_tick(m, s);
  t.s[6] = since(t0);
  // The stages one after the other: read + parse/validate + model + first tick (no repeated stages).
  t.s[7] = t.s[0] + t.s[1] + t.s[2] + whole + t.s[5] + t.s[6];
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false, markdown = false;
  std::vector<int> sizes = {1000, 10000, 100000};
  int repeat = 2;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--smoke")) smoke = true;
    if (!std::strcmp(argv[k], "--markdown")) markdown = true;
    if (!std::strcmp(argv[k], "--cpu")) g_cpu = true;
    if (!std::strcmp(argv[k], "--solves")) g_solves = true;
    if (!std::strcmp(argv[k], "--repeat") && k + 1 < argc) repeat = std::max(1, std::atoi(argv[++k]));
    if (!std::strcmp(argv[k], "--sizes") && k + 1 < argc) {
      sizes.clear();
      std::stringstream list(argv[++k]);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stoi(item));
    }
  }
  if (smoke) {
    sizes = {100, 1000};
    repeat = 1;
  }
  char dir[] = "/tmp/bfsim-bench-startup.XXXXXX";
  if (!mkdtemp(dir)) return 1;
  if (markdown) {
    std::printf("| robots |");
    for (const char* n : kStageNames) std::printf(" %s s |", n);
    std::printf("\n|---|");
    for (int k = 0; k < kStages; ++k) std::printf("---|");
    std::printf("\n");
  } else {
    std::printf("%8s", "robots");
    for (const char* n : kStageNames) std::printf(" %10s", n);
    std::printf("\n");
  }
  std::vector<Times> rows;
  for (int n : sizes) {
    GenerateOptions g;
    g.robots = n;
    const std::string file = std::string(dir) + "/lattice_" + std::to_string(n) + ".yaml";
    std::ofstream(file) << generate_scenario(g);
    Times best;
    for (double& v : best.s) v = INFINITY;
    for (int r = 0; r < repeat; ++r) {
      // Each measurement in a fresh process (a cold heap, as `bfsim run` has), and the path end
      // to end in a fresh process of its own (the stages' process has a warm heap by then).
      Times t;
      const bool ok = bench::in_fresh_process([&] { return measure(file); }, t) &&
                      bench::in_fresh_process([&] { return measure_path(file); }, t.s[kTotal]);
      if (!ok) {
        std::printf("%8d failed\n", n);
        return 1;
      }
      for (int k = 0; k < kStages; ++k) best.s[k] = std::min(best.s[k], t.s[k]);
      for (int k = 0; k < 3; ++k) {
        if (r == 0 || t.solve[k] < best.solve[k]) best.solve[k] = t.solve[k];
        best.solve_method[k] = t.solve_method[k];
      }
    }
    rows.push_back(best);
    std::printf(markdown ? "| %d |" : "%8d", n);
    for (double v : best.s) std::printf(markdown ? " %.3f |" : " %10.3f", v);
    std::printf("\n");
    if (g_solves) {
      std::printf("%8s solves alone:", "");
      for (int k = 0; k < 3; ++k) std::printf(" %s %.3f s (%s)", kSolveNames[k], best.solve[k], to_string(best.solve_method[k]));
      std::printf("\n");
    }
    std::remove(file.c_str());
  }
  rmdir(dir);
  // Growth per stage from one size to the next, per 10x robots (1.0 = linear).
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double ratio = static_cast<double>(sizes[r]) / sizes[r - 1];
    std::printf("growth %d -> %d robots, as a power of the size (1 = linear):", sizes[r - 1], sizes[r]);
    for (int k = 0; k < kStages; ++k) {
      const double a = rows[r - 1].s[k], b = rows[r].s[k];
      if (a > 1e-4 && b > 0) std::printf(" %s %.2f", kStageNames[k], std::log(b / a) / std::log(ratio));
    }
    std::printf("\n");
  }
  return 0;
}
