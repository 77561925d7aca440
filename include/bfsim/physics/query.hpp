// What a sensor may ask of the physical world: line of sight. The physics world (World)
// implements it; sensing (one floor up) asks through it, so it lives here, with the physics.
#pragma once

#include <cstddef>
#include <optional>

#include "bfsim/core/vec.hpp"

namespace bfsim {

class WorldQuery {
 public:
  virtual ~WorldQuery() = default;
  // The first body (robot index) that the segment from `from_W` to `to_W` passes through,
  // ignoring robots `ignore_a` and `ignore_b` (pass -1 for none); nullopt when the segment is
  // clear.
  virtual std::optional<int> first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a,
                                       int ignore_b) const = 0;
  // Whether any body (but robots `ignore_a`, `ignore_b`) is on the segment: first_hit(...) has a
  // value. When `symmetric` is given it is set true if the answer is known to hold for the
  // reversed segment too (decided by geometry alone, far from every body's surface), so a
  // caller may reuse it for the opposite line of sight.
  // `lane`: which of the threads that lanes() allowed is asking (0 on a single thread).
  // `memo`: a key 0 .. memo_keys() - 1 under which the caller asks about the same line of sight
  // tick after tick (the camera: the graph edge), or -1. Under a key the world may answer from
  // an earlier exact test that the bodies' motion since provably cannot have changed: the
  // answer (and `symmetric`, when it is true) is the one the exact test would give now.
  virtual bool blocked(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b,
                       bool* symmetric = nullptr, int lane = 0, int memo = -1) const {
    (void)lane;
    (void)memo;
    if (symmetric) *symmetric = false;
    return first_hit(from_W, to_W, ignore_a, ignore_b).has_value();
  }
  // Makes keys 0 .. keys - 1 valid for blocked(..., memo) (forgetting what was kept when the
  // count changes). Called on one thread, before the queries of a tick.
  virtual void memo_keys(std::size_t keys) const { (void)keys; }
  // How many threads (1 .. wanted) may call blocked() at once, each with its own lane, until
  // the world next changes; prepares what their queries share. 1 unless the world says more.
  virtual int lanes(int wanted) const {
    (void)wanted;
    return 1;
  }
};

}  // namespace bfsim
