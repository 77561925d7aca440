// Validation of a Scenario, separate from reading it: whatever built the Scenario (the YAML
// reader, C++ code, Python), the same checks and the same located messages (field paths; file,
// line and column where the reader recorded them).
#pragma once

#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// Throws InputError (one line: FILE:LINE:COL: FIELD: problem) on the first problem found.
void validate(const Scenario& sc);

}  // namespace bfsim
