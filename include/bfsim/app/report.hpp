// What `bfsim check` reports: the formation model's verdicts, for people and for tools.
#pragma once

#include <string>

#include <optional>

#include "bfsim/formation/formation.hpp"
#include "bfsim/formation/motion.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// One JSON object (the keys of `check --json`), indented by `indent` spaces (< 0: one line).
std::string check_json(const Scenario& sc, const Formation& f, int indent = 2);
std::string check_text(const Scenario& sc, const Formation& f);

// Moving leaders: lambda_min(B_ff(g*(t))) sampled over [0, duration] (21 times; 5 for teams
// beyond 400 unknowns) and the nearest pair of targets p*(t) at those times (teams up to 500).
struct MotionCheck {
  MotionUniqueness u;
  std::optional<double> min_sep;  // [m]
  double min_sep_t = 0;           // [s]
};
MotionCheck motion_check(const Scenario& sc, const Formation& f);


// printf's %g with `significant` digits: the one number format of bfsim's terminal reports.
std::string format_g(double v, int significant = 4);

}  // namespace bfsim
