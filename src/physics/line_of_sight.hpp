// Line of sight in the World: a uniform grid of the bodies' bounding spheres (RayGrid) that
// picks the bodies a segment may touch for Bullet's exact ray test, and the memo that keeps
// answers the bodies' motion cannot have changed (LosMemo, LineOfSight). Private to
// src/physics/; RayGrid is header-only so that its walks inline into the queries.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

#include "bfsim/core/vec.hpp"
#include "bfsim/physics/world.hpp"

namespace bfsim::detail {

// A uniform grid of the bodies' bounding spheres, for line-of-sight queries: a segment visits the
// cells it crosses (3-D DDA), and only the bodies listed there get Bullet's exact ray test. It
// replaces Bullet's broadphase ray traversal, which at 1 000 robots with occlusion took 40 % of
// the run (tools/bench_sim.cpp, occl-* cases). Built by the first query that needs it after a
// step; cells are sized so that there are about as many cells as bodies (and never fewer than
// one body diameter).
class RayGrid {
 public:
  // Which bodies one query has visited: one per thread that queries at once, each in its own
  // cache lines (two threads writing their counters into one line would take it from each other
  // at every query).
  struct alignas(64) Stamps {
    std::vector<unsigned> stamp;
    unsigned visit = 0;
    long memo_hits = 0, memo_hits_blocked = 0, exact = 0, kept = 0;  // World::LineOfSightStats
  };

  // From the bodies' centres `p` [m] (LineOfSight::los_p).
  void build(const std::vector<btRigidBody*>& bodies, const std::vector<double>& reach, const std::vector<Vec3>& p) {
    const std::size_t n = bodies.size();
    centre_.assign(p.begin(), p.end());
    if (reach_.size() != n) {
      // The given reach (bounding radius + margins) is a disc's for upright cylinders, which in
      // 3-D reach further at their rims: there take the sphere through the rims, with the same
      // slack, so that no body a segment can hit is left out of the grid.
      reach_.assign(reach.begin(), reach.end());
      for (std::size_t i = 0; i < n; ++i) {
        const btCollisionShape& shape = *bodies[i]->getCollisionShape();
        if (shape.getShapeType() != CYLINDER_SHAPE_PROXYTYPE) continue;
        const btVector3 h = static_cast<const btCylinderShape&>(shape).getHalfExtentsWithMargin();
        reach_[i] = std::max(reach[i], h.length() * 1.01 + 2 * shape.getMargin() + 1e-6);
      }
    }
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    double r_max = 0;
    for (std::size_t i = 0; i < n; ++i) {
      lo = lo.cwiseMin(centre_[i] - Vec3::Constant(reach_[i]));
      hi = hi.cwiseMax(centre_[i] + Vec3::Constant(reach_[i]));
      r_max = std::max(r_max, reach_[i]);
    }
    scale_ = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
    lo_ = lo;
    const Vec3 ext = (hi - lo).cwiseMax(1e-9);
    int dims = 0;
    double measure = 1;
    for (int a = 0; a < 3; ++a) {
      if (ext[a] > 2 * r_max * 1.0001) measure *= ext[a], ++dims;
    }
    cell_ = 2 * r_max;
    if (dims > 0) cell_ = std::max(cell_, std::pow(measure / static_cast<double>(std::max<std::size_t>(n, 1)), 1.0 / dims));
    for (;;) {
      for (int a = 0; a < 3; ++a) size_[a] = std::max(1, static_cast<int>(std::ceil(ext[a] / cell_)));
      const double cells = static_cast<double>(size_[0]) * size_[1] * size_[2];
      if (cells <= 4.0 * static_cast<double>(n) + 64) break;
      cell_ *= 1.5;
    }
    const std::size_t cells = static_cast<std::size_t>(size_[0]) * size_[1] * size_[2];
    // Counting sort of (cell, body) pairs: start_[c] .. start_[c + 1] index items_.
    start_.assign(cells + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) {
        for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
        items_.resize(start_[cells]);
        fill_.assign(start_.begin(), start_.end() - 1);
      }
      for (std::size_t i = 0; i < n; ++i) {
        int c0[3], c1[3];
        for (int a = 0; a < 3; ++a) {
          c0[a] = clamp_cell(a, std::floor((centre_[i][a] - reach_[i] - lo_[a]) / cell_));
          c1[a] = clamp_cell(a, std::floor((centre_[i][a] + reach_[i] - lo_[a]) / cell_));
        }
        for (int z = c0[2]; z <= c1[2]; ++z) {
          for (int y = c0[1]; y <= c1[1]; ++y) {
            for (int x = c0[0]; x <= c1[0]; ++x) {
              const std::size_t c = index(x, y, z);
              if (pass == 0) {
                ++start_[c + 1];
              } else {
                items_[fill_[c]++] = static_cast<int>(i);
              }
            }
          }
        }
      }
    }
    if (inner_.size() != n) {
      inner_.resize(n);
      inner_planar_.resize(n);
      for (std::size_t i = 0; i < n; ++i) inscribed(*bodies[i]->getCollisionShape(), inner_[i], inner_planar_[i]);
    }
  }

  const Vec3& centre(int i) const { return centre_[i]; }
  double reach(int i) const { return reach_[i]; }
  double cell() const { return cell_; }  // [m] edge of a cell
  // [m] The largest coordinate magnitude of any body's reach (for floating-point slack).
  double scale() const { return scale_; }

  // A radius [m] around body i's centre that the body surely fills, with a tolerance far above
  // Bullet's ray test's (its GJK stops within 0.01 m of the surface): a segment passing nearer
  // the centre than this, with both ends outside the body's reach, enters the body, and Bullet's
  // ray test reports it. `planar`: the segment lies in the plane z = centre z (d = 2), where a
  // cylinder or box fills its full cross-section. 0 for shapes without a known inscribed sphere
  // (meshes): those always go to Bullet.
  double inner(int i, bool planar) const { return planar ? inner_planar_[i] : inner_[i]; }
  // Calls f(body, distance²) once for every body whose bounding sphere the segment from -> to may
  // touch (distance² [m²]: from the body's centre to the segment), in the order the segment meets
  // their cells, until f returns true.
  // `st`: the calling thread's stamps.
  template <class F>
  void candidates(const Vec3& from, const Vec3& to, Stamps& st, F&& f) const {
    std::vector<unsigned>& stamp = st.stamp;
    const unsigned visit = next_visit(st);
    const Vec3 ab = to - from;
    const double len2 = ab.squaredNorm();
    const double inv_len2 = len2 > 0 ? 1 / len2 : 0.0;  // a point segment: t = 0
    const Vec3 a = (from - lo_) / cell_, dir = ab / cell_;
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 3; ++k) {  // clip the segment to the grid's box
      if (dir[k] == 0) {
        if (a[k] < 0 || a[k] > size_[k]) return;
        continue;
      }
      double ta = (0 - a[k]) / dir[k], tb = (size_[k] - a[k]) / dir[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return;
    int c[3], step[3];
    double t_max[3], t_delta[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = clamp_cell(k, std::floor(a[k] + t0 * dir[k]));
      step[k] = dir[k] > 0 ? 1 : dir[k] < 0 ? -1 : 0;
      t_delta[k] = dir[k] != 0 ? 1.0 / std::abs(dir[k]) : INFINITY;
      t_max[k] = dir[k] > 0 ? (c[k] + 1 - a[k]) / dir[k] : dir[k] < 0 ? (c[k] - a[k]) / dir[k] : INFINITY;
    }
    for (;;) {
      const std::size_t cell = index(c[0], c[1], c[2]);
      for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
        const int i = items_[k];
        if (stamp[i] == visit) continue;
        stamp[i] = visit;
        const double dist2 = distance2(i, from, ab, inv_len2);
        const double reach = reach_[i];
        if (dist2 <= reach * reach && f(i, dist2)) return;
      }
      const int k = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      if (t_max[k] > t1) break;
      c[k] += step[k];
      if (c[k] < 0 || c[k] >= size_[k]) break;
      t_max[k] += t_delta[k];
    }
  }

  // Calls f(body, distance²) once for every body listed in the cells that the segment's
  // bounding box grown by `grow` [m] on every side overlaps, until f returns true: every body
  // whose reach comes within `grow` of the segment is among them (its own box, which it is listed
  // under, then overlaps that grown box). distance² as candidates() computes it, to the bit.
  // Returns false, calling nothing, when that is more than `max_cells` cells.
  template <class F>
  bool around(const Vec3& from, const Vec3& to, double grow, std::size_t max_cells, Stamps& st, F&& f) const {
    // Padded for the rounding of the cell bounds (both sides' are within ulps of the exact ones).
    const double pad =
        grow * (1 + 1e-9) + 1e-9 * (1 + scale_ + from.cwiseAbs().maxCoeff() + to.cwiseAbs().maxCoeff());
    int c0[3], c1[3];
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
      c0[a] = clamp_cell(a, std::floor((std::min(from[a], to[a]) - pad - lo_[a]) / cell_));
      c1[a] = clamp_cell(a, std::floor((std::max(from[a], to[a]) + pad - lo_[a]) / cell_));
      cells *= static_cast<std::size_t>(c1[a] - c0[a] + 1);
    }
    if (cells > max_cells) return false;
    std::vector<unsigned>& stamp = st.stamp;
    const unsigned visit = next_visit(st);
    const Vec3 ab = to - from;
    const double len2 = ab.squaredNorm();
    const double inv_len2 = len2 > 0 ? 1 / len2 : 0.0;
    for (int z = c0[2]; z <= c1[2]; ++z) {
      for (int y = c0[1]; y <= c1[1]; ++y) {
        for (int x = c0[0]; x <= c1[0]; ++x) {
          const std::size_t cell = index(x, y, z);
          for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
            const int i = items_[k];
            if (stamp[i] == visit) continue;
            stamp[i] = visit;
            if (f(i, distance2(i, from, ab, inv_len2))) return true;
          }
        }
      }
    }
    return true;
  }

 private:
  // Squared distance [m²] from body i's centre to the segment from -> from + ab (ab's terms
  // computed once per segment by the caller).
  double distance2(int i, const Vec3& from, const Vec3& ab, double inv_len2) const {
    const Vec3 ap = centre_[i] - from;
    const double t = std::clamp(ap.dot(ab) * inv_len2, 0.0, 1.0);
    return (ap - t * ab).squaredNorm();
  }
  unsigned next_visit(Stamps& st) const {
    std::vector<unsigned>& stamp = st.stamp;
    if (stamp.size() != centre_.size()) {  // stamps of earlier builds stay below visit
      stamp.assign(centre_.size(), 0);
      st.visit = 0;
    }
    if (++st.visit == 0) {  // wrapped: clear the stamps
      std::fill(stamp.begin(), stamp.end(), 0u);
      st.visit = 1;
    }
    return st.visit;
  }
  int clamp_cell(int axis, double v) const {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(size_[axis] - 1)));
  }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * size_[1] + y) * size_[0] + x;
  }
  static void inscribed(const btCollisionShape& shape, double& inner, double& inner_planar) {
    double r = 0, r_planar = 0;  // [m] radius of the largest ball about the centre inside the body
    switch (shape.getShapeType()) {
      case SPHERE_SHAPE_PROXYTYPE:
        r = r_planar = static_cast<const btSphereShape&>(shape).getRadius();
        break;
      case CYLINDER_SHAPE_PROXYTYPE: {
        const auto& c = static_cast<const btCylinderShape&>(shape);
        const btVector3 h = c.getHalfExtentsWithMargin();  // the rounding stays outside the ball
        if (c.getUpAxis() == 2) {
          r = std::min({h.x(), h.y(), h.z()});
          r_planar = std::min(h.x(), h.y());
        }
        break;
      }
      case BOX_SHAPE_PROXYTYPE: {
        const btVector3 h = static_cast<const btBoxShape&>(shape).getHalfExtentsWithMargin();
        r = std::min({h.x(), h.y(), h.z()});
        r_planar = std::min(h.x(), h.y());
        break;
      }
      default: break;
    }
    inner = std::max(0.0, 0.9 * r - 0.02);
    inner_planar = std::max(0.0, 0.9 * r_planar - 0.02);
  }


  Vec3 lo_ = Vec3::Zero();
  double cell_ = 1;
  int size_[3] = {1, 1, 1};
  std::vector<Vec3> centre_;
  std::vector<double> reach_;  // [m] per body: a ball about its centre holding all of it
  std::vector<int> start_, items_, fill_;
  std::vector<double> inner_, inner_planar_;  // [m] per body, see inner()
  double scale_ = 0;
};

// What LineOfSight::blocked keeps of an exact answer under a memo key.
struct LosMemo {
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();  // [m] the segment then
  double moved = 0;   // [m] LineOfSight::moved then
  double room = -1;   // [m] how far the ends and the bodies may move before the answer may change; <= 0: none kept
  int ignore_a = -1, ignore_b = -1;
  int body = -1;            // blocked: the body the segment passes deep inside
  bool blocked = false;
  bool planar = false;      // blocked: the segment in the plane of that body's centre (RayGrid::inner)
  unsigned retry = 0;       // no new memo before this grid epoch (after an answer Bullet gave)
};

// The line-of-sight state of a World: the bodies' tracked centres, the motion bound, the grid
// and the memo; WorldQuery's queries (World forwards them here).
class LineOfSight {
 public:
  // `bodies`: the World's, by reference (they outlive this), indexed as robots.
  explicit LineOfSight(const std::vector<btRigidBody*>& bodies) : bodies_(bodies) {}

  // Body i's reach (bounding radius [m] plus margins and slack): in body order, once per body.
  void add_reach(double reach) { ray_reach.push_back(reach); }
  // A static body (World obstacle): Bullet's ray test whenever the segment's box meets its box.
  // Not in the grid (a wall's bounding sphere would size every cell), so few obstacles are cheap.
  void add_static(btRigidBody* body);
  // After a step: positions to be tracked again, the grid to be rebuilt.
  void stepped() {
    tracked = false;
    ray_grid_fresh.store(false, std::memory_order_relaxed);
  }

  std::optional<int> first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b);
  bool blocked(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric, int lane, int memo) {
    if (statics_.empty()) return blocked_by_robots(from_W, to_W, ignore_a, ignore_b, symmetric, lane, memo);
    return blocked_with_statics(from_W, to_W, ignore_a, ignore_b, symmetric, lane, memo);
  }
  void memo_keys(std::size_t keys) {
    if (memos.size() != keys) memos.assign(keys, LosMemo{});
  }
  int lanes(int wanted);
  void use_memo(bool on) {
    memo_on = on;
    memos.assign(memos.size(), LosMemo{});
  }
  World::LineOfSightStats stats() const;

 private:
  void track_motion();
  void fresh_ray_grid();
  bool blocked_by_robots(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric, int lane,
                         int memo);
  bool blocked_with_statics(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric,
                            int lane, int memo);
  // Calls f(body) for each static body whose box the segment's box meets, until f returns true.
  template <class F>
  bool for_statics_near(const Vec3& from_W, const Vec3& to_W, F&& f) const {
    const Vec3 lo = from_W.cwiseMin(to_W), hi = from_W.cwiseMax(to_W);
    for (const Static& s : statics_) {
      if ((lo.array() <= s.hi.array()).all() && (hi.array() >= s.lo.array()).all() && f(*s.body)) return true;
    }
    return false;
  }

  struct Static {
    btRigidBody* body;
    Vec3 lo, hi;  // [m] its box (Bullet's, margin included)
  };
  std::vector<Static> statics_;

  const std::vector<btRigidBody*>& bodies_;
  // Line of sight: per body, a radius around its centre that holds everything Bullet's ray test
  // can hit (the bounding radius plus the collision margin, with slack); the grid over them.
  std::vector<double> ray_reach;  // add_reach
  // The bodies' centres as of the last step (track_motion), and a bound on how far any
  // body has moved since the first tracking: the sum over trackings of the farthest any body
  // moved since the one before (triangle inequality: no body moved farther between two trackings
  // than the difference of their `moved`), rounded up.
  std::vector<Vec3> los_p;
  double moved = 0;  // [m]
  unsigned epoch = 0;   // trackings so far
  bool tracked = false;  // los_p are the current positions
  // The grid over los_p, built when a query first needs it (under grid_mutex: two lanes may ask
  // at once); most queries under a memo key need none.
  RayGrid ray_grid;
  std::atomic<bool> ray_grid_fresh{false};
  std::mutex grid_mutex;
  // Per memo key (WorldQuery::blocked): the kept answers. Queries under different keys touch
  // different entries, so the two lanes may query at once.
  std::vector<LosMemo> memos;
  bool memo_on = true;
  RayGrid::Stamps ray_stamps[2];  // per lane (WorldQuery::lanes)
};

}  // namespace bfsim::detail
