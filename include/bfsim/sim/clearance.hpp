// Clearance monitor: FCL measures, at a control tick, how close the robots are — surface
// clearance between their collision shapes (each robot its own shape and size) and
// centre-to-centre separation ||p_i - p_j||, the quantity condition (13) bounds by gamma. The two
// minima may belong to different pairs when bodies differ. A broadphase (FCL's dynamic AABB tree) finds the pairs
// that can be near, so the cost grows about as n log n, not n^2. FCL types stay inside.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

using RobotPair = std::pair<int, int>;  // (i, j) with i < j

struct ClearanceReading {
  double min_separation = 0;   // [m] centre-to-centre, nearest pair by centre
  double min_clearance = 0;    // [m] smallest surface gap of any pair (<= 0: touching/overlapping)
  RobotPair nearest{0, 0};          // the pair of min_separation
  RobotPair nearest_surface{0, 0};  // the pair of min_clearance
  std::vector<RobotPair> below_gamma;  // sorted pairs with separation < gamma
  // Sorted pairs in contact: clearance <= contact_tolerance(radius). Bullet resolves a contact
  // to bodies just touching, and FCL's GJK measures that as a gap of ~1e-7..1e-6 m, so "<= 0"
  // would miss real contacts.
  std::vector<std::pair<RobotPair, double>> contacts;
};

// [m] max(1e-6, 1e-4 radius): touching within FCL's distance accuracy.
double contact_tolerance(double radius);

// What one reading tells the next: the pairs that were nearest. Kept by the caller (the
// simulation State holds it as a value), so a restored State measures exactly as the original.
struct ClearanceHint {
  std::optional<RobotPair> nearest;
  std::optional<RobotPair> nearest_surface;
  bool operator==(const ClearanceHint&) const = default;
};

class ClearanceMonitor {
 public:
  explicit ClearanceMonitor(const Scenario& sc);  // bodies at their starts
  ClearanceMonitor(const Scenario& sc, const std::vector<Vec3>& p_W);
  ~ClearanceMonitor();
  ClearanceMonitor(ClearanceMonitor&&) noexcept;
  ClearanceMonitor& operator=(ClearanceMonitor&&) noexcept;

  ClearanceReading measure(const std::vector<Vec3>& p_W, ClearanceHint& hint);
  ClearanceReading measure(const std::vector<Vec3>& p_W);  // with a hint of its own

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfsim
