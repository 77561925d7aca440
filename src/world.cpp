#include "bfsim/world.hpp"

#include <btBulletDynamicsCommon.h>

namespace bfsim {

namespace {
btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

struct World::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btCollisionShape> shape;  // all robots share one shape
  std::vector<std::unique_ptr<btRigidBody>> bodies;

  ~Impl() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
};

World::World(const Scenario& sc) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.world.setGravity(btVector3(0, 0, 0));
  const double r = sc.collision.radius;
  const bool planar = sc.dimension == 2;
  if (planar) {
    const double height = sc.physics.height > 0 ? sc.physics.height : 2 * r;
    w.shape = std::make_unique<btCylinderShapeZ>(btVector3(r, r, height / 2));
  } else {
    w.shape = std::make_unique<btSphereShape>(r);
  }
  for (const RobotSpec& spec : sc.robots) {
    const bool dynamic = spec.role == Role::follower;
    const double mass = dynamic ? spec.mass : 0.0;  // leaders: static bodies
    btVector3 inertia(0, 0, 0);
    if (dynamic) w.shape->calculateLocalInertia(mass, inertia);
    btTransform start;
    start.setIdentity();
    start.setOrigin(bt(spec.start_W));
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, w.shape.get(), inertia);
    info.m_startWorldTransform = start;
    info.m_friction = 0.0;      // robot-robot contacts push, they do not drag
    info.m_restitution = 0.0;
    info.m_linearDamping = 0.0;
    auto body = std::make_unique<btRigidBody>(info);
    if (dynamic) {
      body->setActivationState(DISABLE_DEACTIVATION);  // a resting follower must still obey
      body->setLinearFactor(planar ? btVector3(1, 1, 0) : btVector3(1, 1, 1));
      body->setAngularFactor(btVector3(0, 0, 0));
      body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);  // no rotation
      body->setCcdMotionThreshold(r * 0.5);  // fast motion near T must not tunnel
      body->setCcdSweptSphereRadius(r * 0.5);
    }
    w.world.addRigidBody(body.get());
    w.bodies.push_back(std::move(body));
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step(const std::vector<Vec3>& force_W, double dt) {
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    btRigidBody& b = *impl_->bodies[i];
    if (b.getInvMass() > 0) b.applyCentralForce(bt(force_W[i]));
  }
  // maxSubSteps = 0: one step of exactly dt (no interpolation, no accumulator drift).
  impl_->world.stepSimulation(dt, 0);
}

Vec3 World::position(int i) const { return eig(impl_->bodies[i]->getWorldTransform().getOrigin()); }
Vec3 World::velocity(int i) const { return eig(impl_->bodies[i]->getLinearVelocity()); }

}  // namespace bfsim
