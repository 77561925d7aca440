// Instruction counts of simulate() alone, for comparing two builds exactly where wall-clock timing
// is too noisy (a shared machine): the bench_sim cases (generated lattice, seed 1; 0 = a scenario
// file), simulate() run REPS times. Built and run under callgrind by tools/count-sim.sh against
// any build tree, the previous release (4f6baec) included; not part of the CMake build.
// Usage: count_sim ROBOTS SECONDS [REPS] [SCENARIO.yaml when ROBOTS = 0]
#if __has_include("bfsim/app/generate.hpp")
#include "bfsim/app/generate.hpp"
#include "bfsim/sim/simulate.hpp"
#else
#include "bfsim/generate.hpp"
#include "bfsim/simulation.hpp"
#endif
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <string>
using namespace bfsim;
int main(int argc, char** argv) {
  const int robots = argc > 1 ? std::atoi(argv[1]) : 1000;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 5;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 1;
  Scenario sc;
  if (robots == 0) {
    sc = load_scenario(std::string(argv[4]));
  } else {
    GenerateOptions g;
    g.robots = robots;
    g.dimension = 2;
    g.leaders = std::max(2, robots / 10);
    g.seed = 1;
    sc = parse_scenario(generate_scenario(g), "generated");
  }
  sc.duration = seconds;
  const Model m = make_model(sc);
  double best = 1e9;
  for (int r = 0; r < reps; ++r) {
    timespec a, b;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
    const Summary s = simulate(m);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
    const double cpu = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
    best = std::min(best, cpu);
    std::printf("wall %.4f cpu %.4f err %.9g minsep %.9g\n", s.wall_seconds, cpu, s.error_final, s.min_separation);
  }
  std::printf("best %.4f\n", best);
}
