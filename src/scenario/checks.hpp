// validate()'s checks that the reader needs before it can go on reading (internal to scenario/).
#pragma once

#include "bfsim/scenario/scenario.hpp"

namespace bfsim::spec_checks {

// dimension is 2 or 3: the reader needs it to read [x, y] / [x, y, z] lists.
void check_dimension(const Scenario& sc);

}  // namespace bfsim::spec_checks
