// A State's physics world and clearance monitor: a cache of the State's values, built from the
// Model's scenario when a State first needs it (or after a copy). Private to src/sim/.
#pragma once

#include "bfsim/physics/world.hpp"
#include "bfsim/sim/clearance.hpp"
#include "bfsim/sim/state.hpp"

namespace bfsim::detail {

struct Engine {
  Engine(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W)
      : world(sc, p_W, v_W), monitor(sc, p_W) {}
  World world;
  ClearanceMonitor monitor;
};

}  // namespace bfsim::detail
