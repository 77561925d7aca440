// Expectations: a scenario's `expect:` block checked against what a run measured, for
// `bfsim test` and its JUnit XML.
#pragma once

#include <string>
#include <vector>

#include "bfsim/simulation.hpp"

namespace bfsim {

struct CheckResult {
  std::string check;     // e.g. "convergence_time"
  std::string measured;  // as text, "none" when the run has no value
  std::string expected;  // e.g. "<= 50"
  bool pass = false;
};

// convergence_time_max allows one control tick of slack (the metric is sampled per tick).
std::vector<CheckResult> evaluate(const Model& m, const Summary& s);

struct ScenarioOutcome {
  std::string path;
  std::string scenario;           // name, or the path when it could not be read
  std::string error;              // bad input: the one-line message
  bool skipped = false;           // no expect block
  std::vector<CheckResult> checks;
  double wall_seconds = 0;
  bool passed() const;
};

std::string junit_xml(const std::vector<ScenarioOutcome>& outcomes);

}  // namespace bfsim
