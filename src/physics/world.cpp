#include "bfsim/physics/world.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <new>
#include <tuple>

#include "bullet.hpp"
#include "line_of_sight.hpp"
#include "planar_world.hpp"
#include "shapes.hpp"

namespace bfsim {

using detail::bt;
using detail::eig;

namespace {
std::vector<Vec3> starts(const Scenario& sc) {
  std::vector<Vec3> p;
  for (const RobotSpec& r : sc.robots) p.push_back(r.start_W);
  return p;
}

// Bullet's broadphase keeps the bodies' fat boxes in a dynamic AABB tree (btDbvt) grown by
// inserting one leaf at a time, each where it costs the least against the leaves already in.
// Inserted in a team's order (rows of a lattice, say) it grows into long chains: a tree depth of
// 37 at 10 000 robots and 238 at 100 000. Every step each body that left its fat box is taken
// out, put back from the root and queried against the tree from the root, so at 100 000 robots
// those walks were half of a physics step (docs/scale.md). Rebuilding the tree top down (Bullet's
// own optimizeTopDown: split at the centre along the axis that halves the leaves best) whenever
// the count of bodies in it has doubled keeps it balanced (depth 18 at 10 000, 24 at 100 000)
// at O(n log n) in all; its small groups of leaves are paired bottom up, O(k^3) in the group
// size, hence the group of 8 instead of Bullet's 128. The leaves, and so the set of pairs the
// broadphase reports, are the same; the order in which a query meets several new pairs at once
// follows the tree, and where many bodies touch, the solver's order with it (such runs then
// differ from an unbalanced tree's by rounding, which contact chains amplify). Below 4 096
// bodies the tree stays as Bullet grows it: at 1 000 robots a step costs the same either way
// (bench_sim), and small teams keep their contact order.
constexpr int kBalanceFrom = 4096;
constexpr int kBottomUpGroup = 8;
void balance(btDbvtBroadphase& bp) {
  for (btDbvt& tree : bp.m_sets) {
    if (tree.m_root) tree.optimizeTopDown(kBottomUpGroup);
  }
}

// A leaf enters Bullet's tree as the body's box itself, and gets its fat margin only when the body
// first leaves that box: in the first step of a run in which every body moves, so at 100 000
// robots that step put back every leaf and queried the tree for each (with those re-insertions
// the run's first tick took 197-226 ms, with the leaves fat from the start 117-136 ms, on the
// idle machine; docs/scale.md). Big worlds do this as they are built, beside the eigen-checks: each
// moving body's box is given to the broadphase again, grown by a nanometre, and Bullet's own
// setAabb puts the leaf back with its margin and finds its pairs, as the first step would have.
// Then the first step's boxes are inside their leaves. (The margins start from the start
// positions instead of the first step's, which only shifts when each body is next put back.)
void fatten(btDbvtBroadphase& bp, const std::vector<btRigidBody*>& bodies, btDispatcher& dispatcher) {
  const btVector3 nm(1e-9, 1e-9, 1e-9);
  for (btRigidBody* b : bodies) {
    if (b->isStaticObject() && !b->isKinematicObject()) continue;  // never moves
    btBroadphaseProxy* proxy = b->getBroadphaseHandle();
    bp.setAabb(proxy, proxy->m_aabbMin - nm, proxy->m_aabbMax + nm, &dispatcher);
  }
}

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
}  // namespace

struct World::Impl {
  explicit Impl(std::size_t robots) : config(pool_sizes(robots)) {}
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  detail::PlanarWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // robots with the same body share one
  // The bodies live in one contiguous block (Bullet walks them every step: scattered heap
  // blocks cost cache misses), constructed in place and destroyed by ~Impl.
  void* block = nullptr;
  std::vector<btRigidBody*> bodies;
  std::vector<int> still;  // robots that are not dynamic (kinematic, static)
  std::vector<std::unique_ptr<btRigidBody>> statics;  // obstacles, after the robots
  // Line of sight over the bodies (line_of_sight.hpp).
  detail::LineOfSight los{bodies};

  ~Impl() {
    world.remove_all();  // O(bodies + pairs); one removeRigidBody at a time is O(bodies^2)
    for (btRigidBody* b : bodies) b->~btRigidBody();
    btAlignedFree(block);
  }
};

World::World(const Scenario& sc) : World(sc, starts(sc), std::vector<Vec3>(sc.robots.size(), Vec3::Zero())) {}

World::World(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W)
    : World(sc, p_W, v_W, {}) {}

World::World(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W,
             const std::vector<StaticBody>& obstacles)
    : impl_(std::make_unique<Impl>(sc.robots.size())) {
  Impl& w = *impl_;
  w.world.setGravity(btVector3(0, 0, 0));
  w.block = btAlignedAlloc(sizeof(btRigidBody) * std::max<std::size_t>(1, sc.robots.size()), 16);
  w.bodies.reserve(sc.robots.size());
  const bool planar = sc.dimension == 2;
  // Bodies with the same shape share one (a mesh: by file): kind, radius, height, size, file.
  using ShapeKey = std::tuple<int, double, double, double, double, double, std::string>;
  std::map<ShapeKey, btCollisionShape*> shared;
  for (int i = 0; i < sc.n(); ++i) {
    const RobotSpec& spec = sc.robots[i];
    const BodyShape described = bfsim::body_shape(sc, i);
    const double bound = described.bounding_radius(sc.dimension);
    btCollisionShape*& shape =
        shared[{static_cast<int>(described.kind), described.radius, described.height, described.size.x(),
                described.size.y(), described.size.z(), described.mesh_file}];
    if (!shape) {
      w.shapes.push_back(detail::bullet_shape(described, sc.dimension));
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
      // Omni robots never turn; a unicycle turns about z alone (its drive sets the yaw rate).
      const bool turns = sc.turns(i);
      body->setAngularFactor(turns ? btVector3(0, 0, 1) : btVector3(0, 0, 0));
      body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);  // no gyroscopic terms
      if (turns && spec.heading) {
        start.setRotation(btQuaternion(btVector3(0, 0, 1), std::atan2(spec.heading->y(), spec.heading->x())));
        body->setWorldTransform(start);
        body->setInterpolationWorldTransform(start);
        body->updateInertiaTensor();
      }
      body->setCcdMotionThreshold(bound * 0.5);  // fast motion near T must not tunnel
      body->setCcdSweptSphereRadius(bound * 0.5);
      if (v_W[i] != Vec3::Zero()) body->setLinearVelocity(bt(v_W[i]));
    } else if (body_kind == BodyKind::kinematic) {
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
    }
    w.world.addRigidBody(body);
    w.bodies.push_back(body);
    if (!dynamic) w.still.push_back(i);
    if (const int in = i + 1; in >= kBalanceFrom && (in & (in - 1)) == 0) balance(w.broadphase);
    // Line of sight: a radius around the centre that holds everything Bullet's ray test can hit
    // (the bounding radius plus the collision margin, with slack).
    w.los.add_reach(bound * 1.01 + 2 * shape->getMargin() + 1e-6);
  }
  // Obstacles after the robots (so that a world without any is the same world): static bodies,
  // each its own shape, numbered robots + k.
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const StaticBody& o = obstacles[k];
    w.shapes.push_back(detail::bullet_shape(o.shape, sc.dimension));
    btTransform pose(btQuaternion(btVector3(0, 0, 1), o.yaw), bt(o.position_W));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, w.shapes.back().get(), btVector3(0, 0, 0));
    info.m_startWorldTransform = pose;
    info.m_friction = 0.0;  // as between robots: a robot slides along a wall
    info.m_restitution = 0.0;
    w.statics.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody* body = w.statics.back().get();
    body->setUserIndex(sc.n() + static_cast<int>(k));
    w.world.addRigidBody(body);
    w.los.add_static(body);
  }
  if (sc.n() + static_cast<int>(obstacles.size()) >= kBalanceFrom) {
    fatten(w.broadphase, w.bodies, w.dispatcher);
    balance(w.broadphase);
  }
  w.world.seal(true);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step(const std::vector<Vec3>& force_W, double dt) { step_io(force_W, dt, nullptr, nullptr); }

void World::step(const std::vector<Vec3>& force_W, double dt, std::vector<Vec3>& p_W, std::vector<Vec3>& v_W) {
  p_W.resize(impl_->bodies.size());
  v_W.resize(impl_->bodies.size());
  step_io(force_W, dt, &p_W, &v_W);
}

void World::step_io(const std::vector<Vec3>& force_W, double dt, std::vector<Vec3>* p_W, std::vector<Vec3>* v_W) {
  Impl& w = *impl_;
  const std::size_t n = w.bodies.size();
  if (w.world.sealed()) {
    // PlanarWorld applies the forces and reads the motion back inside the step's own passes
    // (planar_world.hpp): the same operations per body as the loop below and motion(). The
    // forces are cleared before the command rather than after the previous step, and gravity
    // is added right after it as stepSimulation's applyGravity would.
    w.world.begin_step({force_W.data(), p_W ? p_W->data() : nullptr, v_W ? v_W->data() : nullptr});
    // maxSubSteps = 0: one step of exactly dt (no interpolation, no accumulator drift).
    w.world.stepSimulation(dt, 0);
    const bool read = w.world.end_step();
    w.los.stepped();
    if (!p_W) return;
    if (!read) return motion(*p_W, *v_W);
    for (int i : w.still) {  // kinematic and static robots: not in the integration's pass
      (*p_W)[i] = eig(w.bodies[i]->getWorldTransform().getOrigin());
      (*v_W)[i] = eig(w.bodies[i]->getLinearVelocity());
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    btRigidBody& b = *w.bodies[i];
    if (b.getInvMass() > 0) b.applyCentralForce(bt(force_W[i]));
  }
  w.world.stepSimulation(dt, 0);
  w.los.stepped();
  if (p_W) motion(*p_W, *v_W);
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

void World::motion(std::vector<Vec3>& p_W, std::vector<Vec3>& v_W) const {
  const std::vector<btRigidBody*>& bodies = impl_->bodies;
  const std::size_t n = bodies.size();
  p_W.resize(n);
  v_W.resize(n);
  const bool prefetch = impl_->world.prefetching();
  for (std::size_t i = 0; i < n; ++i) {
    if (prefetch && i + detail::PlanarWorld::kAhead < n) {
      const btRigidBody* ahead = bodies[i + detail::PlanarWorld::kAhead];
      __builtin_prefetch(&ahead->getWorldTransform().getOrigin());
      __builtin_prefetch(&ahead->getLinearVelocity());
    }
    p_W[i] = eig(bodies[i]->getWorldTransform().getOrigin());
    v_W[i] = eig(bodies[i]->getLinearVelocity());
  }
}

double World::yaw(int i) const {
  const btMatrix3x3& m = impl_->bodies[i]->getWorldTransform().getBasis();
  return std::atan2(m[1][0], m[0][0]);
}
double World::yaw_rate(int i) const { return impl_->bodies[i]->getAngularVelocity().z(); }

void World::set_yaw(int i, double yaw) {
  btRigidBody& b = *impl_->bodies[i];
  btTransform tr = b.getWorldTransform();
  tr.setBasis(btMatrix3x3(btQuaternion(btVector3(0, 0, 1), yaw)));
  b.setWorldTransform(tr);
  b.setInterpolationWorldTransform(tr);
  b.updateInertiaTensor();  // the world-frame inertia follows the basis
  impl_->world.forget_motion();
}

void World::set_yaw_rate(int i, double rate) {
  btRigidBody& b = *impl_->bodies[i];
  const btVector3 w = b.getAngularVelocity();
  b.setAngularVelocity(btVector3(w.x(), w.y(), rate));  // the CCD test reads v and the origin only
  impl_->world.forget_body(b);  // its next prediction: no longer upright
}

int World::robots() const { return static_cast<int>(impl_->bodies.size()); }
int World::obstacles() const { return static_cast<int>(impl_->statics.size()); }

std::optional<int> World::first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b) const {
  return impl_->los.first_hit(from_W, to_W, ignore_a, ignore_b);
}

bool World::blocked(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric, int lane,
                    int memo) const {
  return impl_->los.blocked(from_W, to_W, ignore_a, ignore_b, symmetric, lane, memo);
}

int World::lanes(int wanted) const { return impl_->los.lanes(wanted); }
void World::memo_keys(std::size_t keys) const { impl_->los.memo_keys(keys); }
void World::use_line_of_sight_memo(bool on) { impl_->los.use_memo(on); }
World::LineOfSightStats World::line_of_sight_stats() const { return impl_->los.stats(); }

std::pair<Vec3, Vec3> World::broadphase_box(int i) const {
  const btBroadphaseProxy* proxy = impl_->bodies[i]->getBroadphaseHandle();
  return {eig(proxy->m_aabbMin), eig(proxy->m_aabbMax)};
}

std::pair<Vec3, Vec3> World::broadphase_leaf(int i) const {
  const auto* proxy = static_cast<const btDbvtProxy*>(impl_->bodies[i]->getBroadphaseHandle());
  return {eig(proxy->leaf->volume.Mins()), eig(proxy->leaf->volume.Maxs())};
}

World::BroadphaseStats World::broadphase_stats() const {
  BroadphaseStats st;
  for (const btDbvt& tree : impl_->broadphase.m_sets) {
    st.leaves += tree.m_leaves;
    st.depth = std::max(st.depth, btDbvt::maxdepth(tree.m_root));
  }
  st.one_pass_steps = impl_->world.one_pass_steps();
  st.predicted_ahead = impl_->world.ready_bodies();
  return st;
}

}  // namespace bfsim
