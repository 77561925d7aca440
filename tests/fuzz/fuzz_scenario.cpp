// libFuzzer target: the scenario reader. Any input must either parse or be rejected with an
// InputError; an accepted scenario must build its formation and survive a round trip through
// scenario_yaml(). Anything else (another exception, a crash, a sanitizer report) is a bug.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "bfsim/formation/formation.hpp"
#include "bfsim/app/report.hpp"
#include "bfsim/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 20000) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  bfsim::Scenario sc;
  try {
    sc = bfsim::parse_scenario(text, "fuzz.yaml");
  } catch (const bfsim::InputError&) {
    return 0;
  }
  if (sc.n() > 400) return 0;
  const bfsim::Formation f = bfsim::build_formation(sc);
  (void)bfsim::check_json(sc, f);
  const bfsim::Scenario again = bfsim::parse_scenario(bfsim::scenario_yaml(sc), "roundtrip.yaml");
  if (again.n() != sc.n() || again.edges.size() != sc.edges.size()) std::abort();
  return 0;
}
