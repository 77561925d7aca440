// Clearance monitor: FCL measures, at a control tick, how close the robots are — surface
// clearance between their collision shapes and centre-to-centre separation ||p_i - p_j||, the
// quantity condition (13) bounds by gamma. A broadphase (FCL's dynamic AABB tree) finds the pairs
// that can be near, so the cost grows about as n log n, not n^2. FCL types stay inside.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "bfsim/bearing.hpp"
#include "bfsim/scenario.hpp"

namespace bfsim {

using RobotPair = std::pair<int, int>;  // (i, j) with i < j

struct ClearanceReading {
  double min_separation = 0;   // [m] centre-to-centre, nearest pair
  double min_clearance = 0;    // [m] surface gap of the nearest pair (<= 0: touching/overlapping)
  RobotPair nearest{0, 0};
  std::vector<RobotPair> below_gamma;  // sorted pairs with separation < gamma
  // Sorted pairs in contact: clearance <= contact_tolerance(radius). Bullet resolves a contact
  // to bodies just touching, and FCL's GJK measures that as a gap of ~1e-7..1e-6 m, so "<= 0"
  // would miss real contacts.
  std::vector<std::pair<RobotPair, double>> contacts;
};

// [m] max(1e-6, 1e-4 radius): touching within FCL's distance accuracy.
double contact_tolerance(double radius);

class ClearanceMonitor {
 public:
  explicit ClearanceMonitor(const Scenario& sc);
  ~ClearanceMonitor();
  ClearanceMonitor(ClearanceMonitor&&) noexcept;
  ClearanceMonitor& operator=(ClearanceMonitor&&) noexcept;

  ClearanceReading measure(const std::vector<Vec3>& p_W);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfsim
