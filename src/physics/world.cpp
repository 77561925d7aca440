#include "bfsim/physics/world.hpp"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <tuple>

namespace bfsim {

namespace {
btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

// A mesh body in Bullet: the convex hull of its vertices (btConvexHullComputer), shrunk by the
// collision margin and then given that margin back, so the body Bullet collides is the hull itself
// (its edges rounded by the margin) rather than the hull inflated by it.
std::unique_ptr<btCollisionShape> hull_shape(const TriangleMesh& mesh, double bound) {
  std::vector<double> xyz;
  xyz.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
  const double margin = std::min(0.04, 0.05 * bound);  // [m] Bullet's default, or less for small bodies
  btConvexHullComputer hull;
  double shrunk = hull.compute(xyz.data(), 3 * static_cast<int>(sizeof(double)),
                               static_cast<int>(mesh.vertices.size()), margin, 0.25);
  if (shrunk < 0 || hull.vertices.size() < 4) {
    shrunk = hull.compute(xyz.data(), 3 * static_cast<int>(sizeof(double)),
                          static_cast<int>(mesh.vertices.size()), 0, 0);
  }
  auto shape = std::make_unique<btConvexHullShape>();
  for (int k = 0; k < hull.vertices.size(); ++k) shape->addPoint(hull.vertices[k], false);
  shape->recalcLocalAabb();
  shape->setMargin(shrunk > 0 ? shrunk : 1e-3 * bound);
  return shape;
}

std::vector<Vec3> starts(const Scenario& sc) {
  std::vector<Vec3> p;
  for (const RobotSpec& r : sc.robots) p.push_back(r.start_W);
  return p;
}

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

  // From the bodies' centres `p` [m] (World::Impl::los_p).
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

// What World::blocked keeps of an exact answer under a memo key.
struct LosMemo {
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();  // [m] the segment then
  double moved = 0;   // [m] World::Impl::moved then
  double room = -1;   // [m] how far the ends and the bodies may move before the answer may change; <= 0: none kept
  int ignore_a = -1, ignore_b = -1;
  int body = -1;            // blocked: the body the segment passes deep inside
  bool blocked = false;
  bool planar = false;      // blocked: the segment in the plane of that body's centre (RayGrid::inner)
  unsigned retry = 0;       // no new memo before this grid epoch (after an answer Bullet gave)
};
}  // namespace

// Bullet's dynamics world with shortcuts for bfsim's bodies, which never rotate (angular factor 0,
// no gyroscopic terms), feel no damping, have no motion states and never sleep: every shortcut
// does, for such a body, exactly the floating-point operations Bullet would do (or skips work
// whose result Bullet would throw away), so trajectories are bit for bit those of the plain
// btDiscreteDynamicsWorld (tests/physics/test_world.cpp steps both side by side). Where a
// body or a step is outside those conditions, Bullet's own code runs. At 10 000 robots Bullet's
// own step spent ~20 % of its time integrating rotations (three times per body per step, for
// CCD, the AABB sweep and the move) and ~25 % converting every body into a solver body and back
// although no body touched another (tools/bench_sim.cpp, README "Simulation at scale").
//  * A body whose basis is exactly the identity and whose angular velocity is exactly +0:
//    Bullet's exponential-map integration returns the identity again (checked on the first body
//    by seal()), so the predicted transform is the origin moved by v dt and the same basis, and
//    the inverse world inertia (a function of the basis) need not be recomputed. Bodies over
//    the CCD motion threshold go through Bullet's own sweep code.
//  * A step in which no contact manifold holds a point (and there are no joints and no
//    predictive contacts): the solver has no constraint rows, and what it does to each body is
//    v += F / m dt (and the same for w). Islands (union-find and sort of all bodies) are then
//    not built either: they only group the solver's work.
//  * Gravity is zero and applied by World::step with the command (same additions, same order);
//    damping is zero (v * pow(1, dt) = v); no motion states to synchronise; DISABLE_DEACTIVATION
//    bodies make updateActivationState a no-op.
class PlanarWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;

  // Called once all bodies are in: checks the conditions above and turns the shortcuts on.
  void seal(bool enable) {
    bool ok = enable && m_constraints.size() == 0 && m_actions.size() == 0 && !m_applySpeculativeContactRestitution &&
              !m_synchronizeAllMotionStates && m_gravity.isZero();
    // Kinematic bodies (mass 0) are not in m_nonStaticRigidBodies: Bullet finds them among all
    // collision objects for saveKinematicState.
    kinematic_.clear();
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      btRigidBody* b = btRigidBody::upcast(m_collisionObjects[i]);
      if (b && b->isKinematicObject()) kinematic_.push_back(b);
    }
    btRigidBody* probe = nullptr;
    for (int i = 0; i < m_nonStaticRigidBodies.size() && ok; ++i) {
      btRigidBody* b = m_nonStaticRigidBodies[i];
      ok = b->getMotionState() == nullptr && b->getActivationState() == DISABLE_DEACTIVATION;
      if (b->isStaticOrKinematicObject()) continue;
      ok = ok && b->getLinearDamping() == 0 && b->getAngularDamping() == 0 &&
           (b->getFlags() & (BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_WORLD |
                             BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY)) == 0 &&
           b->getGravity().isZero();
      if (!probe && upright(*b)) probe = b;
    }
    if (ok && probe) {
      // Bullet's own integration (its compiled code) of a body that does not turn must give
      // back the same basis bit for bit and the origin moved by v dt, for the shortcut to be exact.
      btTransform predicted;
      probe->predictIntegratedTransform(btScalar(0.005), predicted);
      ok = same_basis(predicted.getBasis(), identity()) &&
           same(predicted.getOrigin(), probe->getWorldTransform().getOrigin() + probe->getLinearVelocity() * btScalar(0.005));
    }
    sealed_ = ok;
    // Sealed, World::step clears the forces before applying them rather than Bullet after the
    // step: either way none may be left over at the switch.
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) m_nonStaticRigidBodies[i]->clearForces();
  }
  bool sealed() const { return sealed_; }

 protected:
  void saveKinematicState(btScalar dt) override {
    if (!sealed_) return btDiscreteDynamicsWorld::saveKinematicState(dt);
    for (btRigidBody* b : kinematic_) {
      if (b->getActivationState() != ISLAND_SLEEPING) b->saveKinematicState(dt);
    }
  }

  void applyGravity() override {
    if (!sealed_) btDiscreteDynamicsWorld::applyGravity();  // else done by World::step
  }

  // predictUnconstraintMotion and createPredictiveContacts in one pass over the bodies: the first
  // only writes each body's interpolation transform (damping is v *= pow(1 - 0, dt) = v), which
  // the second's CCD sweeps do not read (they test the other bodies at their world transforms).
  void predictUnconstraintMotion(btScalar dt) override {
    if (!sealed_) btDiscreteDynamicsWorld::predictUnconstraintMotion(dt);
  }

  void createPredictiveContacts(btScalar dt) override {
    if (!sealed_) return btDiscreteDynamicsWorld::createPredictiveContacts(dt);
    releasePredictiveContacts();
    const bool ccd = getDispatchInfo().m_useContinuous;
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* b = m_nonStaticRigidBodies[i];
      const bool dynamic = !b->isStaticOrKinematicObject();
      btTransform& interp = b->getInterpolationWorldTransform();
      const bool up = dynamic && upright(*b);
      if (up) {
        interp.setOrigin(b->getWorldTransform().getOrigin() + b->getLinearVelocity() * dt);
        interp.setBasis(identity());
      } else if (dynamic) {
        b->predictIntegratedTransform(dt, interp);
      }
      b->setHitFraction(1.f);
      if (!b->isActive() || !dynamic) continue;
      // For an upright body the predicted origin is the one just written.
      if (!up || (ccd && b->getCcdSquareMotionThreshold() != 0 &&
                  b->getCcdSquareMotionThreshold() < (interp.getOrigin() - b->getWorldTransform().getOrigin()).length2())) {
        createPredictiveContactsInternal(&b, 1, dt);
      }
    }
  }

  void calculateSimulationIslands() override {
    free_step_ = sealed_ && m_predictiveManifolds.size() == 0 && no_contact_points();
    if (!free_step_) btDiscreteDynamicsWorld::calculateSimulationIslands();
  }

 public:
  void solveConstraints(btContactSolverInfo& info) override {
    if (!free_step_) return btDiscreteDynamicsWorld::solveConstraints(info);
    const btScalar dt = info.m_timeStep;
    const btVector3 zero(0, 0, 0);
    // The dynamic bodies' velocities: in integrateTransforms' pass (write_back_free).
    // Kinematic bodies that share a manifold (without points) with a body are solver bodies
    // too, and get their velocity written back the same way.
    btDispatcher* d = getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
      const btCollisionObject* o0 = pm->getBody0();
      const btCollisionObject* o1 = pm->getBody1();
      if (!o0->isKinematicObject() && !o1->isKinematicObject()) continue;
      if (o0->getActivationState() == ISLAND_SLEEPING && o1->getActivationState() == ISLAND_SLEEPING) continue;
      if (!d->needsResponse(o0, o1)) continue;
      for (const btCollisionObject* o : {o0, o1}) {
        if (!o->isKinematicObject()) continue;
        btRigidBody* k = const_cast<btRigidBody*>(btRigidBody::upcast(o));
        if (k) write_back_free(*k, dt, zero);  // idempotent: (v + 0) + 0
      }
    }
  }

 protected:
  // In a step without contact points this pass also does the solver's work on each body
  // (write_back_free) just before moving it: the same operations in the same order per body, and
  // the CCD sweeps of integrateTransformsInternal read the other bodies' world transforms only
  // (which, as in Bullet, are moved for the bodies before this one and not after).
  void integrateTransforms(btScalar dt) override {
    if (!sealed_) return btDiscreteDynamicsWorld::integrateTransforms(dt);
    const btVector3 zero(0, 0, 0);
    const bool ccd = getDispatchInfo().m_useContinuous;
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* b = m_nonStaticRigidBodies[i];
      const bool dynamic = !b->isStaticOrKinematicObject();
      if (free_step_ && dynamic) write_back_free(*b, dt, zero);
      b->setHitFraction(1.f);
      if (!b->isActive() || !dynamic) continue;
      if (!upright(*b)) {
        integrateTransformsInternal(&b, 1, dt);
        continue;
      }
      const btTransform moved(identity(), b->getWorldTransform().getOrigin() + b->getLinearVelocity() * dt);
      if (ccd && b->getCcdSquareMotionThreshold() != 0 &&
          b->getCcdSquareMotionThreshold() < (moved.getOrigin() - b->getWorldTransform().getOrigin()).length2()) {
        integrateTransformsInternal(&b, 1, dt);
        continue;
      }
      // proceedToTransform without updateInertiaTensor (the basis did not change).
      b->setInterpolationWorldTransform(moved);
      b->setInterpolationLinearVelocity(b->getLinearVelocity());
      b->setInterpolationAngularVelocity(b->getAngularVelocity());
      b->setWorldTransform(moved);
    }
  }

  void clearForces() override {
    if (!sealed_) btDiscreteDynamicsWorld::clearForces();  // else World::step clears before applying
  }

  void updateActivationState(btScalar dt) override {
    if (!sealed_) btDiscreteDynamicsWorld::updateActivationState(dt);  // else every body is DISABLE_DEACTIVATION
  }

 public:
  void synchronizeMotionStates() override {
    if (!sealed_) btDiscreteDynamicsWorld::synchronizeMotionStates();  // else no body has a motion state
  }

 private:
  static const btMatrix3x3& identity() { return btMatrix3x3::getIdentity(); }
  static bool same(const btVector3& a, const btVector3& b) {
    return std::memcmp(&a[0], &b[0], 3 * sizeof(btScalar)) == 0;
  }
  static bool same_basis(const btMatrix3x3& a, const btMatrix3x3& b) {
    return same(a[0], b[0]) && same(a[1], b[1]) && same(a[2], b[2]);
  }
  // Exactly the identity basis and exactly +0 angular velocity.
  static bool upright(const btRigidBody& b) {
    static const btVector3 zero(0, 0, 0);
    return same(b.getAngularVelocity(), zero) && same_basis(b.getWorldTransform().getBasis(), identity());
  }
  bool no_contact_points() {
    btDispatcher* d = getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      if (d->getManifoldByIndexInternal(m)->getNumContacts() > 0) return false;
    }
    return true;
  }
  static void write_back_free(btRigidBody& b, btScalar dt, const btVector3& zero) {
    const btVector3 force_impulse = b.getTotalForce() * b.getInvMass() * dt;
    const btVector3 torque_impulse = b.getTotalTorque() * b.getInvInertiaTensorWorld() * dt;
    btVector3 v = b.getLinearVelocity(), w = b.getAngularVelocity();
    v += zero;  // writebackVelocityAndTransform: + the (zero) delta velocities
    w += zero;
    b.setLinearVelocity(v + force_impulse);
    b.setAngularVelocity(w + torque_impulse);
  }

  bool sealed_ = false, free_step_ = false;
  std::vector<btRigidBody*> kinematic_;
};

// Bullet's pools of contact manifolds and collision algorithms (4096 of each by default, ~3 MB
// written at construction) sized to the team: a small team's world is built per run, and in a
// sweep of paper-sized runs filling those pools was the largest single cost of a run (page
// faults that two threads take in turn). Beyond a pool, Bullet allocates from the heap (same
// results); teams of 1 024 robots and more keep the defaults.
btDefaultCollisionConstructionInfo pool_sizes(std::size_t robots) {
  btDefaultCollisionConstructionInfo info;
  const int n = static_cast<int>(std::min<std::size_t>(robots, 1 << 20));
  info.m_defaultMaxPersistentManifoldPoolSize = std::clamp(4 * n, 64, 4096);
  info.m_defaultMaxCollisionAlgorithmPoolSize = std::clamp(4 * n, 64, 4096);
  return info;
}

struct World::Impl {
  explicit Impl(std::size_t robots) : config(pool_sizes(robots)) {}
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  PlanarWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // robots with the same body share one
  // The bodies live in one contiguous block (Bullet walks them every step: scattered heap
  // blocks cost cache misses), constructed in place and destroyed by ~Impl.
  void* block = nullptr;
  std::vector<btRigidBody*> bodies;
  // Line of sight: per body, a radius around its centre that holds everything Bullet's ray test
  // can hit (the bounding radius plus the collision margin, with slack); the grid over them.
  std::vector<double> ray_reach;
  // The bodies' centres as of the last step (World::track_motion), and a bound on how far any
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

  ~Impl() {
    for (btRigidBody* b : bodies) {
      world.removeRigidBody(b);
      b->~btRigidBody();
    }
    btAlignedFree(block);
  }
};

World::World(const Scenario& sc) : World(sc, starts(sc), std::vector<Vec3>(sc.robots.size(), Vec3::Zero())) {}

World::World(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W)
    : impl_(std::make_unique<Impl>(sc.robots.size())) {
  Impl& w = *impl_;
  w.world.setGravity(btVector3(0, 0, 0));
  w.block = btAlignedAlloc(sizeof(btRigidBody) * std::max<std::size_t>(1, sc.robots.size()), 16);
  w.bodies.reserve(sc.robots.size());
  const bool planar = sc.dimension == 2;
  std::map<std::tuple<int, double, double, double>, btCollisionShape*> shared;
  std::map<std::string, btCollisionShape*> shared_mesh;  // by mesh file
  for (int i = 0; i < sc.n(); ++i) {
    const RobotSpec& spec = sc.robots[i];
    const Shape kind = sc.shape_of(i);
    const double r = sc.radius_of(i);
    const Vec3 box = sc.box_size_of(i);
    const auto key = kind == Shape::box ? std::make_tuple(2, box.x(), box.y(), box.z())
                     : kind == Shape::cylinder ? std::make_tuple(1, r, sc.cylinder_height_of(i), 0.0)
                                               : std::make_tuple(0, r, 0.0, 0.0);
    btCollisionShape*& shape = kind == Shape::mesh ? shared_mesh[*spec.mesh] : shared[key];
    if (!shape) {
      if (kind == Shape::mesh) {
        w.shapes.push_back(hull_shape(*sc.mesh_of(i), sc.bounding_radius(i)));
      } else if (kind == Shape::cylinder) {
        w.shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(r, r, sc.cylinder_height_of(i) / 2)));
      } else if (kind == Shape::box) {
        w.shapes.push_back(std::make_unique<btBoxShape>(bt(box / 2)));
      } else {
        w.shapes.push_back(std::make_unique<btSphereShape>(r));
      }
      shape = w.shapes.back().get();
    }
    const BodyKind body_kind = sc.body_of(i);
    const bool dynamic = body_kind == BodyKind::dynamic;
    const double mass = dynamic ? spec.mass : 0.0;  // static and kinematic: infinite mass
    btVector3 inertia(0, 0, 0);
    if (dynamic) shape->calculateLocalInertia(mass, inertia);
    btTransform start;
    start.setIdentity();
    start.setOrigin(bt(p_W[i]));
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform = start;
    info.m_friction = 0.0;      // robot-robot contacts push, they do not drag
    info.m_restitution = 0.0;
    info.m_linearDamping = 0.0;
    btRigidBody* body = new (static_cast<btRigidBody*>(w.block) + i) btRigidBody(info);
    body->setUserIndex(i);
    if (dynamic) {
      body->setActivationState(DISABLE_DEACTIVATION);  // a resting follower must still obey
      body->setLinearFactor(planar ? btVector3(1, 1, 0) : btVector3(1, 1, 1));
      body->setAngularFactor(btVector3(0, 0, 0));
      body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);  // no rotation
      const double rb = sc.bounding_radius(i);
      body->setCcdMotionThreshold(rb * 0.5);  // fast motion near T must not tunnel
      body->setCcdSweptSphereRadius(rb * 0.5);
      if (v_W[i] != Vec3::Zero()) body->setLinearVelocity(bt(v_W[i]));
    } else if (body_kind == BodyKind::kinematic) {
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
    }
    w.world.addRigidBody(body);
    w.bodies.push_back(body);
    w.ray_reach.push_back(sc.bounding_radius(i) * 1.01 + 2 * shape->getMargin() + 1e-6);
  }
  w.world.seal(true);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step(const std::vector<Vec3>& force_W, double dt) {
  // PlanarWorld (sealed): the forces are cleared here, before the command, instead of after the
  // previous step, and gravity is added right after it as stepSimulation's applyGravity would.
  const bool sealed = impl_->world.sealed();
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    btRigidBody& b = *impl_->bodies[i];
    if (b.getInvMass() > 0) {
      if (sealed) b.clearForces();
      b.applyCentralForce(bt(force_W[i]));
      if (sealed) b.applyCentralForce(b.getGravity());  // btRigidBody::applyGravity of a dynamic body
    }
  }
  // maxSubSteps = 0: one step of exactly dt (no interpolation, no accumulator drift).
  impl_->world.stepSimulation(dt, 0);
  impl_->tracked = false;
  impl_->ray_grid_fresh.store(false, std::memory_order_relaxed);
}

void World::use_reference_stepping(bool on) { impl_->world.seal(!on); }

void World::set_kinematic_position(int i, const Vec3& p_W) {
  btRigidBody& b = *impl_->bodies[i];
  if (!b.isKinematicObject()) return;
  btTransform tr = b.getWorldTransform();
  tr.setOrigin(bt(p_W));
  b.setWorldTransform(tr);
}

Vec3 World::position(int i) const { return eig(impl_->bodies[i]->getWorldTransform().getOrigin()); }
Vec3 World::velocity(int i) const { return eig(impl_->bodies[i]->getLinearVelocity()); }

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

// The bodies' centres after a step, and the motion bound (Impl::moved). One thread.
void World::track_motion(Impl& w) {
  if (w.tracked) return;
  const std::size_t n = w.bodies.size();
  const bool again = w.los_p.size() == n;  // los_p holds the last tracking's positions
  if (!again) w.los_p.resize(n);
  double moved2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = eig(w.bodies[i]->getWorldTransform().getOrigin());
    if (again) moved2 = std::max(moved2, (c - w.los_p[i]).squaredNorm());
    w.los_p[i] = c;
  }
  // The computed norm of a difference is within a few ulps of the true one; the sum is scaled up
  // so that each addition's rounding cannot leave it below the exact sum.
  if (again) w.moved = (w.moved + std::sqrt(moved2) * (1 + 1e-12)) * (1 + 1e-15);
  if (!std::isfinite(w.moved)) w.moved = INFINITY;  // a body lost to infinity: no memo holds again
  ++w.epoch;
  w.tracked = true;
  w.ray_grid_fresh.store(false, std::memory_order_relaxed);
}

// The line-of-sight grid of the tracked positions (either lane may be first to need it).
void World::fresh_ray_grid(Impl& w) {
  track_motion(w);
  if (w.ray_grid_fresh.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(w.grid_mutex);
  if (w.ray_grid_fresh.load(std::memory_order_relaxed)) return;
  w.ray_grid.build(w.bodies, w.ray_reach, w.los_p);
  w.ray_grid_fresh.store(true, std::memory_order_release);
}

std::optional<int> World::first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b) const {
  Impl& w = *impl_;
  fresh_ray_grid(w);
  // Bullet's exact ray test on each candidate body, keeping the closest hit.
  btCollisionWorld::ClosestRayResultCallback cb(bt(from_W), bt(to_W));
  w.ray_grid.candidates(from_W, to_W, w.ray_stamps[0], [&](int i, double) {
    if (i != ignore_a && i != ignore_b) ray_test(*w.bodies[i], from_W, to_W, cb);
    return false;
  });
  if (!cb.hasHit() || !cb.m_collisionObject) return std::nullopt;
  return cb.m_collisionObject->getUserIndex();
}

int World::lanes(int wanted) const {
  // The positions and the motion bound taken here, so that queries only read them; the grid is
  // built by the first query that needs it; each lane visits with its own stamps.
  track_motion(*impl_);
  return std::clamp(wanted, 1, 2);
}

void World::memo_keys(std::size_t keys) const {
  if (impl_->memos.size() != keys) impl_->memos.assign(keys, LosMemo{});
}

void World::use_line_of_sight_memo(bool on) {
  impl_->memo_on = on;
  impl_->memos.assign(impl_->memos.size(), LosMemo{});
}

World::LineOfSightStats World::line_of_sight_stats() const {
  LineOfSightStats s;
  for (const RayGrid::Stamps& st : impl_->ray_stamps) {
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

bool World::blocked(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric,
                    int lane, int memo) const {
  Impl& w = *impl_;
  track_motion(w);
  const RayGrid& grid = w.ray_grid;
  RayGrid::Stamps& stamps = w.ray_stamps[lane == 1 ? 1 : 0];
  const bool planar_line = from_W.z() == to_W.z();
  LosMemo* mm = nullptr;
  if (memo >= 0 && w.memo_on && static_cast<std::size_t>(memo) < w.memos.size() && from_W.allFinite() &&
      to_W.allFinite()) {
    mm = &w.memos[static_cast<std::size_t>(memo)];
    // The kept answer holds while every body and both ends moved less than its room: a body's
    // distance to the segment changes by at most its own motion plus the farther end's (the
    // segment's points are convex combinations of its ends), and so do the ends' distances to a
    // body's centre. The room was shrunk by a floating-point slack when it was kept.
    if (mm->room > 0 && mm->ignore_a == ignore_a && mm->ignore_b == ignore_b) {
      const double left = mm->room - (w.moved - mm->moved) - 1e-15 * w.moved;
      if (left > 0) {
        const double left2 = left * left;
        bool holds = ((from_W - mm->from).squaredNorm() < left2 && (to_W - mm->to).squaredNorm() < left2) ||
                     ((from_W - mm->to).squaredNorm() < left2 && (to_W - mm->from).squaredNorm() < left2);
        if (holds && mm->blocked) {
          const Vec3& c = w.los_p[static_cast<std::size_t>(mm->body)];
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
    fresh_ray_grid(w);
    // A survey of the bodies around the segment: when none is a candidate (its reach touching
    // the segment), the exact query below finds none either (it walks a subset of these cells)
    // and the segment is clear, with room: how far the nearest body's reach stays from it,
    // within the surveyed distance.
    if (w.epoch >= mm->retry) {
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
        *mm = LosMemo{from_W, to_W, w.moved, room - slack, ignore_a, ignore_b, -1, false, false, 0};
        ++stamps.kept;
        if (symmetric) *symmetric = true;
        return false;
      }
      if (!surveyed) mm->retry = w.epoch + kMemoRetryEpochs;
    }
  }
  fresh_ray_grid(w);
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
    ray_test(*w.bodies[i], from_W, to_W, cb);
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
      *mm = LosMemo{from_W, to_W, w.moved, room - slack, ignore_a, ignore_b, deep_body, true,
                    planar_line && c.z() == from_W.z(), 0};
      ++stamps.kept;
    }
  } else if (mm && asked_bullet) {
    mm->retry = w.epoch + kMemoRetryEpochs;
  }
  return hit;
}

}  // namespace bfsim
