// What a follower's sensors give its control law at a tick: for each neighbour it tried to
// sense, the measured bearing (or none: out of range, out of view, occluded, dropped) and the
// desired bearing g*_ij of that edge. Never a position or a distance.
#pragma once

#include <optional>

#include "bfsim/core/bearing.hpp"

namespace bfsim {

struct Measurement {
  int neighbour = -1;          // robot index j
  std::optional<Bearing> g;    // measured g_ij, eq. (1); nullopt: no reading this tick
  Bearing g_star;              // desired g*_ij, oriented i -> j
  bool operator==(const Measurement&) const = default;
};

}  // namespace bfsim
