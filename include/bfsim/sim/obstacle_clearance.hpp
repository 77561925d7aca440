// Robot-to-obstacle clearance: FCL measures how close the robots come to static world geometry
// (StaticBody: boxes, cylinders, meshes at a pose), apart from the robot-robot minima of the
// ClearanceMonitor. The scenario's obstacles: and arena: (static_bodies()). FCL types stay inside.
#pragma once

#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

struct ObstacleReading {
  // [m] the smallest surface gap of any robot to any obstacle (<= 0: touching/overlapping);
  // infinity without obstacles.
  double min_clearance = std::numeric_limits<double>::infinity();
  std::pair<int, int> nearest{-1, -1};  // (robot, obstacle index) of min_clearance
  // (robot, obstacle) pairs in contact, sorted: gap <= contact_tolerance(collision.radius), the
  // robot-robot rule (Bullet rests a contact at a small penetration, so a tolerance of 0 would miss it).
  std::vector<std::pair<std::pair<int, int>, double>> contacts;
};

class ObstacleClearance {
 public:
  ObstacleClearance(const Scenario& sc, const std::vector<StaticBody>& obstacles);
  ~ObstacleClearance();
  ObstacleClearance(ObstacleClearance&&) noexcept;
  ObstacleClearance& operator=(ObstacleClearance&&) noexcept;

  // With the robots at p_W: measures only the robots whose bounding sphere (d = 2: disc) comes
  // within the best gap found so far (or the contact tolerance) of an obstacle's (a few
  // obstacles: no tree).
  ObstacleReading measure(const std::vector<Vec3>& p_W);
  // Robot i alone at p_W: its smallest gap [m] to any obstacle and that obstacle's index
  // (infinity, -1 without obstacles). Every obstacle measured (bfsim check's starts and targets).
  std::pair<double, int> gap_of(int i, const Vec3& p_W);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfsim
