// PlanarWorld: Bullet's dynamics world with exact shortcuts for bodies that never rotate.
// Private to src/physics/ (the World's Impl holds one); header-only, as it was inside world.cpp.
#pragma once

#include <btBulletDynamicsCommon.h>

#include "bullet.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

namespace bfsim::detail {

// Bullet's dynamics world with shortcuts for bfsim's bodies, which never rotate (angular factor 0,
// no gyroscopic terms), feel no damping, have no motion states and never sleep: every shortcut
// does, for such a body, exactly the floating-point operations Bullet would do (or skips work
// whose result Bullet would throw away), so trajectories are bit for bit those of the plain
// btDiscreteDynamicsWorld (tests/physics/test_world.cpp steps both side by side). Where a
// body or a step is outside those conditions, Bullet's own code runs. At 10 000 robots Bullet's
// own step spent ~20 % of its time integrating rotations (three times per body per step, for
// CCD, the AABB sweep and the move) and ~25 % converting every body into a solver body and back
// although no body touched another (tools/bench_sim.cpp, docs/benchmarks.md "Simulation at scale").
//  * A body whose basis is exactly the identity and whose angular velocity is exactly +0:
//    Bullet's exponential-map integration returns the identity again (checked on the first body
//    by seal()), so the predicted transform is the origin moved by v dt and the same basis, and
//    the inverse world inertia (a function of the basis) need not be recomputed. Bodies over
//    the CCD motion threshold go through Bullet's own sweep code.
//  * A step in which no contact manifold holds a point (and there are no joints and no
//    predictive contacts): the solver has no constraint rows, and what it does to each body is
//    v += F / m dt (and the same for w). Islands (union-find and sort of all bodies) are then
//    not built either: they only group the solver's work.
//  * AABBs (updateAabbs): for a sphere, an upright box or an upright cylinder, Bullet's getAabb
//    is the centre minus and plus one half extent per shape (btTransformAabb with the identity
//    basis), taken once at seal() and checked there against getAabb itself; other shapes and
//    turned bodies go through Bullet's updateSingleAabb.
//  * A step in which no body can be swept for CCD (known from the previous step's integration:
//    each body's motion v dt against its CCD threshold, see integrateTransforms) does the
//    prediction and the AABB update of each object in one pass over the objects instead of two:
//    without a sweep, a body's prediction reads nothing but itself, and the broadphase gets the
//    same AABBs in the same order. At 100 000 robots a pass over the bodies (1 304 bytes each) is
//    a pass over memory. Better still, the integration, which has each body in the cache, makes
//    the next step's prediction and box of each body it moves without a sweep (ready_next): that
//    step's pass then hands the kept box to the broadphase without touching the body, so a step
//    goes over the bodies' memory once.
//  * In worlds of 4 096 bodies and more, the passes over the bodies ask for the cache lines of
//    the body a few places ahead (prefetch): a body is 21 lines, of which a pass reads up to 16
//    at scattered offsets, too many streams for the hardware's own prefetcher. No result depends
//    on it.
//  * The command's forces and the motion read back (World::step with p_W, v_W) ride on the
//    integration's pass: each dynamic body gets its force (clearForces, the force, gravity, as
//    World::step's own loop would) just before the solver's work on it reads the force, and its
//    position and velocity are copied out once they are final. In a step with contact points
//    Bullet's solver reads every force before the integration: they are applied in a pass of
//    their own just before it. Nothing else in a step reads a force. Two passes over the bodies
//    fewer per step.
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
    motion_known_ = false;
    if (ok) take_extents();
    fusable_ = ok && m_collisionObjects.size() >= kFuseFrom && same_order();
    prefetch_ = m_collisionObjects.size() >= kFuseFrom;
    ready_at_.assign(fusable_ ? m_collisionObjects.size() : 0, -1);
    next_lo_.resize(ready_at_.size());
    next_hi_.resize(ready_at_.size());
    handles_.resize(ready_at_.size());
    dbvt_ = dynamic_cast<btDbvtBroadphase*>(getBroadphase());
    for (std::size_t i = 0; i < handles_.size(); ++i) handles_[i] = m_collisionObjects[static_cast<int>(i)]->getBroadphaseHandle();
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
    const bool fused = fusable_ && motion_known_ && !sweep_next_ && known_ccd_ == ccd &&
                       std::memcmp(&known_dt_, &dt, sizeof dt) == 0;
    motion_known_ = false;
    aabbs_done_ = fused;
    ++step_id_;
    if (fused) {
      ++one_pass_steps_;
      const btVector3 margin = aabb_margin();
      // Bodies the last integration already predicted for this step (ready_next): their box
      // only goes to the broadphase, in the same order.
      const bool ready = same(margin, ready_margin_) && m_forceUpdateAllAabbs;
      const int n = m_collisionObjects.size();
      for (int i = 0; i < n; ++i) {
        // Ahead: a kept box's proxy two strides on, and one stride on its tree leaf (the proxy
        // is in the cache by then), or the lines of a body to predict.
        if (prefetch_ && i + 2 * kAhead < n && ready && ready_at_[i + 2 * kAhead] == step_id_) {
          __builtin_prefetch(handles_[i + 2 * kAhead]);
        }
        if (prefetch_ && i + kAhead < n) {
          if (ready && ready_at_[i + kAhead] == step_id_) {
            if (dbvt_) __builtin_prefetch(static_cast<const btDbvtProxy*>(handles_[i + kAhead])->leaf);
          } else {
            prefetch(m_collisionObjects[i + kAhead], 0, kPredictLines);
          }
        }
        if (ready && ready_at_[i] == step_id_) {
          getBroadphase()->setAabb(handles_[i], next_lo_[i], next_hi_[i], m_dispatcher1);
          ++ready_bodies_;
          continue;
        }
        btCollisionObject* o = m_collisionObjects[i];
        if (!o->isStaticObject()) predict(*static_cast<btRigidBody*>(o), dt, ccd);
        update_aabb(i, o, margin, ccd);
      }
      return;
    }
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) predict(*m_nonStaticRigidBodies[i], dt, ccd);
  }

  // createPredictiveContacts' work on one body (dynamic or kinematic): its interpolation transform
  // and, if it moves more than its CCD threshold, Bullet's sweep.
  void predict(btRigidBody& body, btScalar dt, bool ccd) {
    btRigidBody* b = &body;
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
    if (!b->isActive() || !dynamic) return;
    // For an upright body the predicted origin is the one just written.
    if (!up || sweeps(*b, interp.getOrigin(), ccd)) createPredictiveContactsInternal(&b, 1, dt);
  }

  // Bullet's test for a CCD sweep of a body whose predicted origin is `predicted`
  // (createPredictiveContactsInternal, integrateTransformsInternal).
  static bool sweeps(const btRigidBody& b, const btVector3& predicted, bool ccd) {
    return ccd && b.getCcdSquareMotionThreshold() != 0 &&
           b.getCcdSquareMotionThreshold() < (predicted - b.getWorldTransform().getOrigin()).length2();
  }

  void calculateSimulationIslands() override {
    free_step_ = sealed_ && m_predictiveManifolds.size() == 0 && no_contact_points();
    if (!free_step_ && io_.force) apply_all_forces();  // the solver reads them next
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
  // Also finds whether the next step's prediction can sweep a body: its origin and velocity are
  // final here, and nothing between the steps changes them (World::step adds forces, set_yaw_rate
  // sets the angular velocity, which the test does not read; set_yaw calls forget_motion()).
  void integrateTransforms(btScalar dt) override {
    if (!sealed_) return btDiscreteDynamicsWorld::integrateTransforms(dt);
    const btVector3 zero(0, 0, 0);
    const bool ccd = getDispatchInfo().m_useContinuous;
    bool sweep_next = false;
    const int n = m_nonStaticRigidBodies.size();
    const btVector3 margin = aabb_margin();
    ready_margin_ = margin;
    for (int i = 0; i < n; ++i) {
      btRigidBody* b = m_nonStaticRigidBodies[i];
      if (prefetch_ && i + kAhead < n) prefetch(m_nonStaticRigidBodies[i + kAhead], 0, kIntegrateLines);
      const bool dynamic = !b->isStaticOrKinematicObject();
      if (!dynamic) {
        b->setHitFraction(1.f);
        continue;
      }
      if (io_.force && !forces_applied_) apply_force(*b);
      if (free_step_) write_back_free(*b, dt, zero);
      b->setHitFraction(1.f);
      if (b->isActive()) {
        const btTransform moved(identity(), b->getWorldTransform().getOrigin() + b->getLinearVelocity() * dt);
        const bool shortcut = upright(*b) && !sweeps(*b, moved.getOrigin(), ccd);
        if (!shortcut) {
          integrateTransformsInternal(&b, 1, dt);
        } else {
          // proceedToTransform without updateInertiaTensor (the basis did not change).
          b->setInterpolationWorldTransform(moved);
          b->setInterpolationLinearVelocity(b->getLinearVelocity());
          b->setInterpolationAngularVelocity(b->getAngularVelocity());
          b->setWorldTransform(moved);
        }
        if (fusable_) {
          const btVector3 next = b->getWorldTransform().getOrigin() + b->getLinearVelocity() * dt;
          const bool sweeps_next = sweeps(*b, next, ccd);
          sweep_next = sweep_next || sweeps_next;
          if (shortcut && !sweeps_next) ready_next(*b, next, margin, ccd);
        }
      }
      if (io_.p) {  // final for this step: nothing after the integration moves a body
        const int r = b->getUserIndex();
        io_.p[r] = eig(b->getWorldTransform().getOrigin());
        io_.v[r] = eig(b->getLinearVelocity());
      }
    }
    forces_applied_ = io_.force != nullptr;
    io_read_ = io_.p != nullptr;
    motion_known_ = true;
    sweep_next_ = sweep_next;
    known_ccd_ = ccd;
    known_dt_ = dt;
  }

 public:
  // Velocities or poses were set from outside: the next step predicts in two passes.
  void forget_motion() { motion_known_ = false; }
  // Body `o`'s velocity was set from outside: the next step predicts it afresh.
  void forget_body(const btCollisionObject& o) {
    const int i = o.getWorldArrayIndex();
    if (i >= 0 && static_cast<std::size_t>(i) < ready_at_.size()) ready_at_[i] = -1;
  }
  long ready_bodies() const { return ready_bodies_; }

  // The next stepSimulation applies `force[r]` to dynamic robot body r (user index r) and, if
  // `p` is given, writes each dynamic body's position and velocity to p[r], v[r] (sealed worlds
  // only; see the class comment). end_step() after it: whether the step wrote them (a step of a
  // fuzzy-zero dt runs no integration; its forces are then applied there, as before).
  struct StepIo {
    const Vec3* force = nullptr;
    Vec3* p = nullptr;
    Vec3* v = nullptr;
  };
  void begin_step(const StepIo& io) {
    io_ = io;
    forces_applied_ = false;
    io_read_ = false;
  }
  bool end_step() {
    if (io_.force && !forces_applied_) apply_all_forces();
    const bool read = io_read_;
    io_ = {};
    return read;
  }
  bool prefetching() const { return prefetch_; }
  // Asks for `lines` cache lines of object `o` from line `first` on (64 bytes each).
  static void prefetch(const btCollisionObject* o, int first, int lines) {
    const char* p = reinterpret_cast<const char*>(o) + 64 * first;
    for (int l = 0; l < lines; ++l) __builtin_prefetch(p + 64 * l);
  }
  // How far ahead, and which lines of a btRigidBody (double precision, 1 304 bytes): the
  // prediction and AABB pass reads the transforms, the collision object's flags and the
  // velocities (lines 0-11), the integration also the inertia and the forces (to line 15; it
  // applies the forces too). Measured at 100 000 robots (bench_sim world loop): 4 to 8 bodies
  // ahead gave the same, 1 or 2 less.
  static constexpr int kAhead = 6, kPredictLines = 12, kIntegrateLines = 16;
  long one_pass_steps() const { return one_pass_steps_; }

 protected:
  // btCollisionWorld::updateAabbs and updateSingleAabb, with the shape's getAabb replaced by the
  // extent taken at seal() where it is the same (take_extents, box_of); the object's AABB grown by the
  // contact breaking threshold, joined with the one at its interpolation transform for CCD, and
  // given to the broadphase in the same order.
  void updateAabbs() override {
    if (!sealed_) return btDiscreteDynamicsWorld::updateAabbs();
    if (aabbs_done_) {  // in createPredictiveContacts' pass
      aabbs_done_ = false;
      return;
    }
    const btVector3 margin = aabb_margin();
    const bool ccd = getDispatchInfo().m_useContinuous;
    for (int i = 0; i < m_collisionObjects.size(); ++i) update_aabb(i, m_collisionObjects[i], margin, ccd);
  }

  // The next step's prediction of a body the integration just moved by the shortcut, while it
  // is in the cache: what predict() will compute for it (its interpolation transform: the origin
  // moved by v dt, the identity basis; no sweep) and the box update_aabb() will give the
  // broadphase, kept for the next step's pass (createPredictiveContacts). Between the steps
  // nothing changes a body's origin, velocity or basis (set_yaw forgets all, set_yaw_rate the
  // body); that step's dt, CCD setting and margin are checked there. Until then the body's
  // interpolation transform holds the next step's prediction instead of this step's end pose,
  // which nothing reads before the next step writes it.
  void ready_next(btRigidBody& b, const btVector3& next, const btVector3& margin, bool ccd) {
    const int i = b.getWorldArrayIndex();
    btVector3 lo, hi, lo2, hi2;
    if (!box_of(i, b.getWorldTransform(), margin, lo, hi)) return;
    btTransform& interp = b.getInterpolationWorldTransform();
    interp.setOrigin(next);
    interp.setBasis(identity());
    if (ccd) {
      if (!box_of(i, interp, margin, lo2, hi2)) return;
      lo.setMin(lo2);
      hi.setMax(hi2);
    }
    if (!((hi - lo).length2() < btScalar(1e12))) return;  // a runaway body: Bullet's own path
    next_lo_[i] = lo;
    next_hi_[i] = hi;
    ready_at_[i] = step_id_ + 1;
  }

  static btVector3 aabb_margin() {
    return btVector3(gContactBreakingThreshold, gContactBreakingThreshold, gContactBreakingThreshold);
  }

  // updateAabbs' work on object i.
  void update_aabb(int i, btCollisionObject* o, const btVector3& margin, bool ccd) {
    if (!m_forceUpdateAllAabbs && !o->isActive()) return;
    btVector3 lo, hi, lo2, hi2;
    if (!box_of(i, o->getWorldTransform(), margin, lo, hi)) return updateSingleAabb(o);
    if (ccd && o->getInternalType() == btCollisionObject::CO_RIGID_BODY && !o->isStaticOrKinematicObject()) {
      if (!box_of(i, o->getInterpolationWorldTransform(), margin, lo2, hi2)) return updateSingleAabb(o);
      lo.setMin(lo2);
      hi.setMax(hi2);
    }
    if (o->isStaticObject() || (hi - lo).length2() < btScalar(1e12)) {
      getBroadphase()->setAabb(o->getBroadphaseHandle(), lo, hi, m_dispatcher1);
    } else {
      updateSingleAabb(o);  // Bullet's own: it takes the runaway object out and says so once
    }
  }

  void clearForces() override {
    if (!sealed_) btDiscreteDynamicsWorld::clearForces();  // else World::step clears before applying
  }

  void updateActivationState(btScalar dt) override {
    if (!sealed_) btDiscreteDynamicsWorld::updateActivationState(dt);  // else every body is DISABLE_DEACTIVATION
  }

 public:
  // Takes every body out of the world in O(bodies + pairs), for the world's teardown. Bullet's
  // removeRigidBody finds the body by a linear search of m_nonStaticRigidBodies, and each proxy's
  // removal walks every overlapping pair (btHashedOverlappingPairCache::cleanProxyFromPairs): one
  // by one, a 100 000-robot world took ~1 s to take apart. Here the pairs go first, each by its
  // own hash entry from the end of the array, and the bodies leave from the front of
  // m_nonStaticRigidBodies, where the linear search stops at once (removal swaps the last in).
  void remove_all() {
    btOverlappingPairCache* cache = getBroadphase()->getOverlappingPairCache();
    btBroadphasePairArray& pairs = cache->getOverlappingPairArray();
    while (pairs.size() > 0) {
      const btBroadphasePair& last = pairs[pairs.size() - 1];
      const int before = pairs.size();
      cache->removeOverlappingPair(last.m_pProxy0, last.m_pProxy1, getDispatcher());
      if (pairs.size() == before) break;  // a cache that does not remove at once: leave it to Bullet
    }
    while (m_nonStaticRigidBodies.size() > 0) removeRigidBody(m_nonStaticRigidBodies[0]);
    while (m_collisionObjects.size() > 0) removeCollisionObject(m_collisionObjects[m_collisionObjects.size() - 1]);
    kinematic_.clear();
  }

  void synchronizeMotionStates() override {
    if (!sealed_) btDiscreteDynamicsWorld::synchronizeMotionStates();  // else no body has a motion state
  }

 private:
  static const btMatrix3x3& identity() { return btMatrix3x3::getIdentity(); }
  // Bit for bit (-0 is not +0), as three integer compares: GCC calls memcmp for 24 bytes, 2 %
  // of a 100 000-robot step.
  static bool same(const btVector3& a, const btVector3& b) {
    static_assert(sizeof(btScalar) == sizeof(std::uint64_t));
    std::uint64_t x[3], y[3];
    std::memcpy(x, &a[0], sizeof x);
    std::memcpy(y, &b[0], sizeof y);
    return ((x[0] ^ y[0]) | (x[1] ^ y[1]) | (x[2] ^ y[2])) == 0;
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
  // World::step's loop on a dynamic body (gravity is zero but still added: +0 for a -0 force).
  void apply_force(btRigidBody& b) const {
    b.clearForces();
    b.applyCentralForce(bt(io_.force[b.getUserIndex()]));
    b.applyCentralForce(b.getGravity());
  }
  void apply_all_forces() {
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* b = m_nonStaticRigidBodies[i];
      if (!b->isStaticOrKinematicObject()) apply_force(*b);
    }
    forces_applied_ = true;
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

  // How an object's AABB is found: by Bullet's getAabb, or as centre -/+ extent_ (a sphere at any
  // basis, a box or a cylinder at the identity basis).
  enum class Aabb : unsigned char { bullet, any_basis, identity_basis };
  void take_extents() {
    kinds_.assign(m_collisionObjects.size(), Aabb::bullet);
    extents_.assign(m_collisionObjects.size(), btVector3(0, 0, 0));
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      const btCollisionObject* o = m_collisionObjects[i];
      const btCollisionShape* shape = o->getCollisionShape();
      const int type = shape->getShapeType();
      const Aabb kind = type == SPHERE_SHAPE_PROXYTYPE ? Aabb::any_basis
                        : type == BOX_SHAPE_PROXYTYPE || type == CYLINDER_SHAPE_PROXYTYPE ? Aabb::identity_basis
                                                                                           : Aabb::bullet;
      if (kind == Aabb::bullet) continue;
      btVector3 lo, hi;
      shape->getAabb(btTransform::getIdentity(), lo, hi);
      // The shortcut holds only if getAabb is centre -/+ that extent, bit for bit: checked at the
      // origin and at the object's own position (which then must have the identity basis).
      bool exact = same(lo, -hi);
      if (same_basis(o->getWorldTransform().getBasis(), identity())) {
        btVector3 lo1, hi1;
        shape->getAabb(o->getWorldTransform(), lo1, hi1);
        const btVector3& c = o->getWorldTransform().getOrigin();
        exact = exact && same(lo1, c - hi) && same(hi1, c + hi);
      }
      if (!exact) continue;
      kinds_[i] = kind;
      extents_[i] = hi;
    }
  }
  // The AABB of object i at transform t, grown by `margin`, as updateSingleAabb computes it;
  // false where getAabb must be called.
  bool box_of(int i, const btTransform& t, const btVector3& margin, btVector3& lo, btVector3& hi) const {
    const Aabb kind = static_cast<std::size_t>(i) < kinds_.size() ? kinds_[i] : Aabb::bullet;
    if (kind == Aabb::bullet || (kind == Aabb::identity_basis && !same_basis(t.getBasis(), identity()))) return false;
    lo = t.getOrigin() - extents_[i];
    hi = t.getOrigin() + extents_[i];
    lo -= margin;
    hi += margin;
    return true;
  }

  // One pass instead of two pays where the bodies do not fit in the caches (4 096 bodies are
  // 5 MB); below, the test in integrateTransforms would only add work.
  static constexpr int kFuseFrom = 4096;
  // The non-static bodies appear in m_collisionObjects in the order of m_nonStaticRigidBodies
  // (as addRigidBody puts them), so one pass over the objects predicts them in Bullet's order.
  bool same_order() const {
    int k = 0;
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      const btCollisionObject* o = m_collisionObjects[i];
      if (o->isStaticObject()) continue;
      if (k >= m_nonStaticRigidBodies.size() || m_nonStaticRigidBodies[k] != o) return false;
      ++k;
    }
    return k == m_nonStaticRigidBodies.size();
  }

  std::vector<Aabb> kinds_;          // per collision object (its world array index)
  std::vector<btVector3> extents_;   // and its half extent, where kinds_ is not `bullet`
  // The one-pass step: allowed (fusable_), and what the last integration found for the next step.
  bool fusable_ = false, motion_known_ = false, sweep_next_ = true, known_ccd_ = false, aabbs_done_ = false;
  btScalar known_dt_ = 0;
  long one_pass_steps_ = 0;
  bool prefetch_ = false;
  bool sealed_ = false, free_step_ = false;
  std::vector<btRigidBody*> kinematic_;
  StepIo io_;  // this step's forces and motion read-back, if World::step gave them
  // The next step's predictions made by the integration (ready_next), per collision object: the
  // step they are for (step_id_ counts the sealed steps), the box, the broadphase handle.
  std::vector<long> ready_at_;
  std::vector<btVector3> next_lo_, next_hi_;
  std::vector<btBroadphaseProxy*> handles_;
  const btDbvtBroadphase* dbvt_ = nullptr;  // the broadphase, if Bullet's tree (for prefetching its leaves)
  btVector3 ready_margin_{-1, -1, -1};
  long step_id_ = 0, ready_bodies_ = 0;
  bool forces_applied_ = false, io_read_ = false;
};

}  // namespace bfsim::detail
