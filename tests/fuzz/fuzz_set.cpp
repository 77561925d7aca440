// libFuzzer target: --set overrides. Each input line is one override applied to the paper
// scenario; the result must parse or be an InputError.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "bfsim/scenario/scenario.hpp"

namespace {
const char* kBase = R"(name: paper_square
dimension: 2
duration: 60
controller: {law: finite_time, a: 2, b: 5, h: 6, T: 50, tick: 0.01}
collision: {gamma: 0.5, radius: 0.2}
graph: complete
robots:
  - {name: L1, role: leader,   start: [1, 0]}
  - {name: L2, role: leader,   start: [5, 0]}
  - {name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1]}
  - {name: F2, role: follower, start: [7.5, -1.5], target: [5, -4], S: [2, 2]}
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4000) return 0;
  std::vector<bfsim::Override> sets;
  std::stringstream in(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(in, line) && sets.size() < 8;) sets.push_back({line});
  try {
    (void)bfsim::parse_scenario(kBase, "paper.yaml", sets);
  } catch (const bfsim::InputError&) {
  }
  return 0;
}
