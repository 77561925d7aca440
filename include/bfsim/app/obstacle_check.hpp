// What `bfsim check` says about obstacles and the arena: a start or target whose body is inside
// or overlaps an obstacle is refused (one located InputError, exit 2); targets whose body comes
// closer than gamma (condition (13)'s bound) to an obstacle's surface are reported.
#pragma once

#include <string>
#include <vector>

#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

struct ObstacleGap {
  int robot = -1;
  int obstacle = -1;  // index in static_bodies()
  double gap = 0;     // [m] surface gap of the robot's body at its target
};

struct ObstacleCheck {
  int obstacles = 0;                      // static bodies (arena walls included)
  std::vector<ObstacleGap> near_targets;  // gap < collision.gamma, by robot
};

// Nothing to check (obstacles = 0) without obstacles or an arena. Throws InputError at
// robots.NAME.start or .target for a body with a gap <= 0 to an obstacle.
ObstacleCheck check_obstacles(const Scenario& sc);

}  // namespace bfsim
