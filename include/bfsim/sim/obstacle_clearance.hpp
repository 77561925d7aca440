// Robot-to-obstacle clearance: FCL measures how close the robots come to static world geometry
// (StaticBody: boxes, cylinders, meshes at a pose), apart from the robot-robot minima of the
// ClearanceMonitor. No scenario field makes obstacles yet (issue #25). FCL types stay inside.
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
};

class ObstacleClearance {
 public:
  ObstacleClearance(const Scenario& sc, const std::vector<StaticBody>& obstacles);
  ~ObstacleClearance();
  ObstacleClearance(ObstacleClearance&&) noexcept;
  ObstacleClearance& operator=(ObstacleClearance&&) noexcept;

  // With the robots at p_W: measures only the robots whose bounding sphere (d = 2: disc) comes
  // within the best gap found so far of an obstacle's (a few obstacles: no tree).
  ObstacleReading measure(const std::vector<Vec3>& p_W);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfsim
