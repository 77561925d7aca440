// A State's physics world and clearance monitor: a cache of the State's values, built from the
// Model's scenario when a State first needs it (or after a copy). Private to src/sim/.
#pragma once

#include "bfsim/physics/world.hpp"
#include "bfsim/sim/clearance.hpp"
#include "bfsim/sim/state.hpp"

namespace bfsim::detail {

struct Engine {
  Engine(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W)
      : world(sc, p_W, v_W), monitor(sc, p_W) {
    plant.reserve(sc.robots.size());
    for (const RobotSpec& r : sc.robots) plant.push_back({r.S, r.max_speed});
  }
  World world;
  ClearanceMonitor monitor;
  // Per robot, the two fields of its RobotSpec the control tick reads for every follower at every
  // tick, packed (a RobotSpec spans several cache lines and these two sit in different ones).
  struct Plant {
    Vec3 S;            // diagonal of S_i, eq. (7)
    double max_speed;  // [m/s] cap on the commanded speed
  };
  std::vector<Plant> plant;
};

}  // namespace bfsim::detail
