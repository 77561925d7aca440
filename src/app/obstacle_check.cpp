#include "bfsim/app/obstacle_check.hpp"

#include "bfsim/core/error.hpp"
#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/sim/obstacle_clearance.hpp"

namespace bfsim {

ObstacleCheck check_obstacles(const Scenario& sc) {
  ObstacleCheck out;
  if (!has_static_bodies(sc)) return out;
  const std::vector<StaticBody> bodies = static_bodies(sc);
  out.obstacles = static_cast<int>(bodies.size());
  ObstacleClearance gaps(sc, bodies);
  for (int i = 0; i < sc.n(); ++i) {
    const RobotSpec& r = sc.robots[i];
    for (const bool target : {false, true}) {
      if (target && r.role == Role::leader) continue;  // a leader's target is its start
      const auto [gap, k] = gaps.gap_of(i, target ? r.target_W : r.start_W);
      const std::string field = "robots." + r.name + (target ? ".target" : ".start");
      if (gap <= 0) {
        throw InputError(sc.location_of(field), field,
                         "the robot's body " + std::string(gap < 0 ? "overlaps" : "touches") + " obstacle '" +
                             bodies[k].name + "' here (a robot must start and end clear of every obstacle)");
      }
      if (target && gap < sc.collision.gamma) out.near_targets.push_back({i, k, gap});
    }
  }
  return out;
}

}  // namespace bfsim
