#include "line_of_sight.hpp"

#include "bullet.hpp"

namespace bfsim::detail {

namespace {
// Bullet's exact ray test of the segment from_W -> to_W against one body, into cb.
void ray_test(btRigidBody& b, const Vec3& from_W, const Vec3& to_W, btCollisionWorld::RayResultCallback& cb) {
  btTransform from, to;
  from.setIdentity();
  to.setIdentity();
  from.setOrigin(bt(from_W));
  to.setOrigin(bt(to_W));
  btCollisionWorld::rayTestSingle(from, to, &b, b.getCollisionShape(), b.getWorldTransform(), cb);
}
}  // namespace

// The bodies' centres after a step, and the motion bound (`moved`). One thread.
void LineOfSight::track_motion() {
  if (tracked) return;
  const std::size_t n = bodies_.size();
  const bool again = los_p.size() == n;  // los_p holds the last tracking's positions
  if (!again) los_p.resize(n);
  double moved2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = eig(bodies_[i]->getWorldTransform().getOrigin());
    if (again) moved2 = std::max(moved2, (c - los_p[i]).squaredNorm());
    los_p[i] = c;
  }
  // The computed norm of a difference is within a few ulps of the true one; the sum is scaled up
  // so that each addition's rounding cannot leave it below the exact sum.
  if (again) moved = (moved + std::sqrt(moved2) * (1 + 1e-12)) * (1 + 1e-15);
  if (!std::isfinite(moved)) moved = INFINITY;  // a body lost to infinity: no memo holds again
  ++epoch;
  tracked = true;
  ray_grid_fresh.store(false, std::memory_order_relaxed);
}

// The line-of-sight grid of the tracked positions (either lane may be first to need it).
void LineOfSight::fresh_ray_grid() {
  track_motion();
  if (ray_grid_fresh.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(grid_mutex);
  if (ray_grid_fresh.load(std::memory_order_relaxed)) return;
  ray_grid.build(bodies_, ray_reach, los_p);
  ray_grid_fresh.store(true, std::memory_order_release);
}

std::optional<int> LineOfSight::first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b) {
  fresh_ray_grid();
  // Bullet's exact ray test on each candidate body, keeping the closest hit.
  btCollisionWorld::ClosestRayResultCallback cb(bt(from_W), bt(to_W));
  ray_grid.candidates(from_W, to_W, ray_stamps[0], [&](int i, double) {
    if (i != ignore_a && i != ignore_b) ray_test(*bodies_[i], from_W, to_W, cb);
    return false;
  });
  for_statics_near(from_W, to_W, [&](btRigidBody& b) {
    ray_test(b, from_W, to_W, cb);  // the callback keeps the closest hit of all
    return false;
  });
  if (!cb.hasHit() || !cb.m_collisionObject) return std::nullopt;
  return cb.m_collisionObject->getUserIndex();
}

int LineOfSight::lanes(int wanted) {
  // The positions and the motion bound taken here, so that queries only read them; the grid is
  // built by the first query that needs it; each lane visits with its own stamps.
  track_motion();
  return std::clamp(wanted, 1, 2);
}

World::LineOfSightStats LineOfSight::stats() const {
  World::LineOfSightStats s;
  for (const RayGrid::Stamps& st : ray_stamps) {
    s.memo_hits += st.memo_hits;
    s.memo_hits_blocked += st.memo_hits_blocked;
    s.exact += st.exact;
    s.kept += st.kept;
  }
  return s;
}

namespace {
// Cells the memo's survey of a segment's surroundings may visit (beyond them the segment is
// long for the grid, and its answer is left to the exact query every tick).
constexpr std::size_t kMemoMaxCells = 64;
// How far around the segment the survey looks, in cells: the room a clear answer can have.
constexpr double kMemoGrowCells = 0.9;
// How many grid builds (ticks) an edge whose answer involved Bullet waits before a new survey.
constexpr unsigned kMemoRetryEpochs = 8;
}  // namespace

void LineOfSight::add_static(btRigidBody* body) {
  btVector3 lo, hi;
  body->getCollisionShape()->getAabb(body->getWorldTransform(), lo, hi);
  statics_.push_back({body, eig(lo), eig(hi)});
}

bool LineOfSight::blocked_with_statics(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b,
                                       bool* symmetric, int lane, int memo) {
  // An answer Bullet's ray test gave need not hold for the reversed segment: `symmetric` false.
  bool asked_bullet = false;
  const bool hit = for_statics_near(from_W, to_W, [&](btRigidBody& b) {
    asked_bullet = true;
    btCollisionWorld::ClosestRayResultCallback cb(bt(from_W), bt(to_W));
    ray_test(b, from_W, to_W, cb);
    return cb.hasHit();
  });
  if (hit) {
    if (symmetric) *symmetric = false;
    return true;
  }
  const bool robot = blocked_by_robots(from_W, to_W, ignore_a, ignore_b, symmetric, lane, memo);
  if (symmetric && asked_bullet) *symmetric = false;
  return robot;
}

bool LineOfSight::blocked_by_robots(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b,
                                    bool* symmetric, int lane, int memo) {
  track_motion();
  const RayGrid& grid = ray_grid;
  RayGrid::Stamps& stamps = ray_stamps[lane == 1 ? 1 : 0];
  const bool planar_line = from_W.z() == to_W.z();
  LosMemo* mm = nullptr;
  if (memo >= 0 && memo_on && static_cast<std::size_t>(memo) < memos.size() && from_W.allFinite() &&
      to_W.allFinite()) {
    mm = &memos[static_cast<std::size_t>(memo)];
    // The kept answer holds while every body and both ends moved less than its room: a body's
    // distance to the segment changes by at most its own motion plus the farther end's (the
    // segment's points are convex combinations of its ends), and so do the ends' distances to a
    // body's centre. The room was shrunk by a floating-point slack when it was kept.
    if (mm->room > 0 && mm->ignore_a == ignore_a && mm->ignore_b == ignore_b) {
      const double left = mm->room - (moved - mm->moved) - 1e-15 * moved;
      if (left > 0) {
        const double left2 = left * left;
        bool holds = ((from_W - mm->from).squaredNorm() < left2 && (to_W - mm->to).squaredNorm() < left2) ||
                     ((from_W - mm->to).squaredNorm() < left2 && (to_W - mm->from).squaredNorm() < left2);
        if (holds && mm->blocked) {
          const Vec3& c = los_p[static_cast<std::size_t>(mm->body)];
          holds = (planar_line && c.z() == from_W.z()) == mm->planar;  // the same inner()
        }
        if (holds) {
          ++stamps.memo_hits;
          stamps.memo_hits_blocked += mm->blocked;
          if (symmetric) *symmetric = true;
          return mm->blocked;
        }
      }
    }
    ++stamps.exact;
    mm->room = -1;
    fresh_ray_grid();
    // A survey of the bodies around the segment: when none is a candidate (its reach touching
    // the segment), the exact query below finds none either (it walks a subset of these cells)
    // and the segment is clear, with room: how far the nearest body's reach stays from it,
    // within the surveyed distance.
    if (epoch >= mm->retry) {
      const double grow = kMemoGrowCells * grid.cell();
      double room = grow;
      bool candidate = false;
      const bool surveyed = grid.around(from_W, to_W, grow, kMemoMaxCells, stamps, [&](int i, double dist2) {
        if (i == ignore_a || i == ignore_b) return false;
        const double reach = grid.reach(i);
        if (dist2 <= reach * reach) return candidate = true;
        if (dist2 < (reach + room) * (reach + room)) room = std::sqrt(dist2) - reach;
        return false;
      });
      if (surveyed && !candidate) {
        const double slack = 1e-9 * (1 + grid.scale() + from_W.cwiseAbs().maxCoeff() + to_W.cwiseAbs().maxCoeff());
        *mm = LosMemo{from_W, to_W, moved, room - slack, ignore_a, ignore_b, -1, false, false, 0};
        ++stamps.kept;
        if (symmetric) *symmetric = true;
        return false;
      }
      if (!surveyed) mm->retry = epoch + kMemoRetryEpochs;
    }
  }
  fresh_ray_grid();
  // Any hit, not the closest: stop at the first body on the segment. Whether Bullet's ray test
  // hits one body does not depend on the others (its callback only orders the hits), so this is
  // first_hit(...).has_value(). Bodies the segment passes deep inside (inner()) are hits without
  // asking Bullet; bodies it passes outside of their reach were never candidates. Both answers
  // hold for the reversed segment too; an answer Bullet gave need not (`symmetric` false).
  bool asked_bullet = false, hit = false, deep = false;
  int deep_body = -1;
  double deep_dist2 = 0, deep_inner = 0;
  grid.candidates(from_W, to_W, stamps, [&](int i, double dist2) {
    if (i == ignore_a || i == ignore_b) return false;
    const Vec3& c = grid.centre(i);
    const double reach = grid.reach(i);
    const double inner = grid.inner(i, planar_line && c.z() == from_W.z());
    if (dist2 < inner * inner && (from_W - c).squaredNorm() > reach * reach &&
        (to_W - c).squaredNorm() > reach * reach) {
      hit = deep = true;
      deep_body = i, deep_dist2 = dist2, deep_inner = inner;
      return true;
    }
    btCollisionWorld::ClosestRayResultCallback cb(bt(from_W), bt(to_W));
    ray_test(*bodies_[i], from_W, to_W, cb);
    asked_bullet = true;
    hit = cb.hasHit();
    return hit;
  });
  if (symmetric) *symmetric = deep || !asked_bullet;
  if (mm && deep) {
    // Hidden by a body the segment passes deep inside: it stays a hit while the segment stays
    // that deep and both ends outside the body's reach (whatever else is on the way).
    const Vec3& c = grid.centre(deep_body);
    const double reach = grid.reach(deep_body);
    const double room = std::min({deep_inner - std::sqrt(deep_dist2), std::sqrt((from_W - c).squaredNorm()) - reach,
                                  std::sqrt((to_W - c).squaredNorm()) - reach});
    const double slack = 1e-9 * (1 + grid.scale() + from_W.cwiseAbs().maxCoeff() + to_W.cwiseAbs().maxCoeff());
    if (room > slack) {
      *mm = LosMemo{from_W, to_W, moved, room - slack, ignore_a, ignore_b, deep_body, true,
                    planar_line && c.z() == from_W.z(), 0};
      ++stamps.kept;
    }
  } else if (mm && asked_bullet) {
    mm->retry = epoch + kMemoRetryEpochs;
  }
  return hit;
}

}  // namespace bfsim::detail
