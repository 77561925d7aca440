// Expectation bounds written in terms of the run's convergence time T (`expect:` in a scenario).
#pragma once

#include <optional>
#include <string>

namespace bfsim {

// A bound `constant + per_T * T`, written as text in the grammar
//   bound := ['-'] term (('+' | '-') term)*      term := number | 'T' | number '*' 'T' | 'T' '*' number
// e.g. "T", "1.02*T", "T*1.02", "T + 0.5", "2*T - 1" (spaces anywhere between tokens). Evaluated
// with controller.T after every --set; `text` is written back exactly as given.
struct RelativeBound {
  double constant = 0;  // [s]
  double per_T = 0;     // [1]
  std::string text;
  double at(double T) const { return constant + per_T * T; }  // [s]
};

// Parses `text`; on failure returns nullopt and sets `problem` (a sentence naming the character
// position, 1-based, and what was expected there).
std::optional<RelativeBound> parse_relative_bound(const std::string& text, std::string& problem);

}  // namespace bfsim
