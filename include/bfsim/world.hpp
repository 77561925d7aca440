// The physics world: a Bullet (double precision) rigid-body world hosting the robots.
// d = 2: upright cylinders confined to the plane z = 0 by Bullet's linear factor (no ground, so no
// friction can eat the command). d = 3: free-flying spheres. No gravity; no rotation (angular
// factor 0: the robots are omnidirectional). Leaders are static bodies. Bullet types stay inside.
#pragma once

#include <memory>
#include <vector>

#include "bfsim/bearing.hpp"
#include "bfsim/scenario.hpp"

namespace bfsim {

class World {
 public:
  explicit World(const Scenario& sc);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // Applies `force_W[i]` [N] to each dynamic robot for one step of `dt` [s], then steps Bullet.
  void step(const std::vector<Vec3>& force_W, double dt);

  Vec3 position(int i) const;  // [m] centre, world frame
  Vec3 velocity(int i) const;  // [m/s]

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfsim
