// Expectations: a scenario's `expect:` block checked against what a run measured, for
// `bfsim test` and its JUnit XML.
#pragma once

#include <string>
#include <vector>

#include "bfsim/sim/simulate.hpp"

namespace bfsim {

struct CheckResult {
  std::string check;     // e.g. "convergence_time"
  std::string measured;  // as text, "none" when the run has no value
  std::string expected;  // e.g. "<= 50"
  bool pass = false;
};

// convergence_time_max allows one control tick of slack (the metric is sampled per tick).
std::vector<CheckResult> evaluate(const Model& m, const Summary& s);


}  // namespace bfsim
