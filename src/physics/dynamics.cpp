// The omnidirectional plant (DynamicsKind::omni) and the plant of each robot.
#include "bfsim/physics/dynamics.hpp"

#include <cmath>
#include <limits>

#include "bfsim/scenario/body_shape.hpp"

namespace bfsim {

Plant make_plant(const Scenario& sc, int i) {
  const RobotSpec& r = sc.robots[i];
  Plant p;
  p.kind = r.dynamics;
  p.S = r.S;
  p.max_speed = r.max_speed;
  return p;
}

MotorSpec make_motor(const Scenario& sc, int i) {
  return {sc.robots[i].mass, sc.motor_tau_of(i), sc.max_force_of(i)};
}

unicycle::Params make_unicycle(const Scenario& sc, int i) {
  const RobotSpec& r = sc.robots[i];
  const UnicycleSpec& u = r.unicycle;
  const BodyShape shape = body_shape(sc, i);
  const double m = r.mass;
  unicycle::Params p;
  p.offset = u.offset;
  p.max_speed = u.max_speed;
  p.max_turn_rate = u.max_turn_rate;
  p.friction = u.friction;
  double radius = shape.bounding_radius(2);
  switch (shape.kind) {
    case Shape::sphere: p.inertia = 0.4 * m * shape.radius * shape.radius; radius = shape.radius; break;
    case Shape::cylinder: p.inertia = 0.5 * m * shape.radius * shape.radius; radius = shape.radius; break;
    case Shape::box:
      p.inertia = m * (shape.size.x() * shape.size.x() + shape.size.y() * shape.size.y()) / 12;
      radius = 0.5 * shape.size.y();  // the wheels at the box's sides
      break;
    case Shape::mesh: p.inertia = 0.5 * m * radius * radius; break;
  }
  p.max_torque = u.max_torque.value_or(sc.max_force_of(i) * radius);
  return p;
}

namespace omni {

Vec3 command(const Plant& p, const Vec3& u) {
  Vec3 v = p.S.cwiseProduct(u);
  const double cap = p.max_speed;
  if (cap < std::numeric_limits<double>::infinity()) {
    const double speed = v.norm();
    if (speed > cap && std::isfinite(speed)) {
      v *= cap / speed;  // the motor cannot be commanded faster
    } else if (speed > cap) {
      // The squares overflowed (a command of 1e200 m/s): the direction from the vector scaled
      // by its largest component, whose norm is in [1, sqrt(3)], else cap / inf stops the robot.
      const double big = v.cwiseAbs().maxCoeff();
      if (std::isfinite(big)) {
        const Vec3 dir = v / big;
        v = dir * (cap / dir.norm());
      }
    }
  }
  return v;
}

}  // namespace omni

}  // namespace bfsim
