// validate()'s checks that the reader needs before it can go on reading (internal to spec/).
#pragma once

#include "bfsim/spec/scenario.hpp"

namespace bfsim::spec_checks {

// dimension is 2 or 3: the reader needs it to read [x, y] / [x, y, z] lists.
void check_dimension(const Scenario& sc);

}  // namespace bfsim::spec_checks
