#include "bfsim/physics/world.hpp"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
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
// the run (tools/bench_sim.cpp, occl-* cases). Rebuilt lazily after each step; cells are sized so
// that there are about as many cells as bodies (and never fewer than one body diameter).
class RayGrid {
 public:
  // Which bodies one query has visited: one per thread that queries at once.
  struct Stamps {
    std::vector<unsigned> stamp;
    unsigned visit = 0;
  };

  void build(const std::vector<btRigidBody*>& bodies, const std::vector<double>& reach) {
    const std::size_t n = bodies.size();
    centre_.resize(n);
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
      centre_[i] = eig(bodies[i]->getWorldTransform().getOrigin());
      lo = lo.cwiseMin(centre_[i] - Vec3::Constant(reach_[i]));
      hi = hi.cwiseMax(centre_[i] + Vec3::Constant(reach_[i]));
      r_max = std::max(r_max, reach_[i]);
    }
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
    if (stamp.size() != centre_.size()) {  // stamps of earlier builds stay below visit
      stamp.assign(centre_.size(), 0);
      st.visit = 0;
    }
    if (++st.visit == 0) {  // wrapped: clear the stamps
      std::fill(stamp.begin(), stamp.end(), 0u);
      st.visit = 1;
    }
    const unsigned visit = st.visit;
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
        // Squared distance from the centre to the segment (the segment's terms computed once).
        const Vec3 ap = centre_[i] - from;
        const double t = std::clamp(ap.dot(ab) * inv_len2, 0.0, 1.0);
        const double dist2 = (ap - t * ab).squaredNorm();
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

 private:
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
  RayGrid ray_grid;
  bool ray_grid_fresh = false;  // built from the current positions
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
  impl_->ray_grid_fresh = false;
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

// The line-of-sight grid, rebuilt from the positions after a step.
void World::fresh_ray_grid(Impl& w) {
  if (!w.ray_grid_fresh) {
    w.ray_grid.build(w.bodies, w.ray_reach);
    w.ray_grid_fresh = true;
  }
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
  // The grid built here, so that queries only read it; each lane visits with its own stamps.
  fresh_ray_grid(*impl_);
  return std::clamp(wanted, 1, 2);
}

bool World::blocked(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric,
                    int lane) const {
  Impl& w = *impl_;
  fresh_ray_grid(w);
  // Any hit, not the closest: stop at the first body on the segment. Whether Bullet's ray test
  // hits one body does not depend on the others (its callback only orders the hits), so this is
  // first_hit(...).has_value(). Bodies the segment passes deep inside (inner()) are hits without
  // asking Bullet; bodies it passes outside of their reach were never candidates. Both answers
  // hold for the reversed segment too; an answer Bullet gave need not (`symmetric` false).
  bool asked_bullet = false, hit = false, deep = false;
  const RayGrid& grid = w.ray_grid;
  const bool planar_line = from_W.z() == to_W.z();
  w.ray_grid.candidates(from_W, to_W, w.ray_stamps[lane == 1 ? 1 : 0], [&](int i, double dist2) {
    if (i == ignore_a || i == ignore_b) return false;
    const Vec3& c = grid.centre(i);
    const double reach = grid.reach(i);
    const double inner = grid.inner(i, planar_line && c.z() == from_W.z());
    if (dist2 < inner * inner && (from_W - c).squaredNorm() > reach * reach &&
        (to_W - c).squaredNorm() > reach * reach) {
      hit = deep = true;
      return true;
    }
    btCollisionWorld::ClosestRayResultCallback cb(bt(from_W), bt(to_W));
    ray_test(*w.bodies[i], from_W, to_W, cb);
    asked_bullet = true;
    hit = cb.hasHit();
    return hit;
  });
  if (symmetric) *symmetric = deep || !asked_bullet;
  return hit;
}

}  // namespace bfsim
