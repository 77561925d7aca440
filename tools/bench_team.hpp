// The team of a benchmark case, shared by bench_sim and bench_render: the paper scenario for
// 0 robots, otherwise the generated lattice (seed 1) with a tenth of its robots as leaders, at
// least `min_leaders`.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim::bench {

inline Scenario team(int robots, int dimension, int min_leaders, const std::vector<Override>& sets = {}) {
  if (robots == 0) return load_scenario(BFSIM_SOURCE_DIR "/scenarios/paper_square.yaml", sets);
  GenerateOptions g;
  g.robots = robots;
  g.dimension = dimension;
  g.leaders = std::max(min_leaders, robots / 10);
  g.seed = 1;
  return parse_scenario(generate_scenario(g), "generated", sets);
}

}  // namespace bfsim::bench
