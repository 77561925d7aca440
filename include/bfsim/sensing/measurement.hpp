// What a follower's sensors give its control law at a tick: for each neighbour it tried to
// sense, the measured bearing (or none: out of range, out of view, occluded, dropped) and the
// desired bearing g*_ij of that edge. Never a position or a distance.
#pragma once

#include <cstdint>
#include <optional>

#include "bfsim/core/bearing.hpp"
#include "bfsim/core/frame.hpp"

namespace bfsim {

// Frame (core/frame.hpp): the frame a measured bearing is expressed in. The laws use the world
// frame; a body-mounted camera reads in its robot's frame, and express_in_world()
// (sensing/sensor.hpp) turns such readings back by the robot's estimated attitude before the law
// sees them.

struct Measurement {
  int neighbour = -1;          // robot index j
  std::optional<Bearing> g;    // measured g_ij, eq. (1); nullopt: no reading this tick
  Bearing g_star;              // desired g*_ij, oriented i -> j
  bool operator==(const Measurement&) const = default;
};

}  // namespace bfsim
