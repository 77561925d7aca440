// The omnidirectional plant (DynamicsKind::omni) and the plant of each robot.
#include "bfsim/physics/dynamics.hpp"

#include <cmath>
#include <limits>

namespace bfsim {

Plant make_plant(const Scenario& sc, int i) {
  const RobotSpec& r = sc.robots[i];
  Plant p;
  p.kind = r.dynamics;
  p.S = r.S;
  p.max_speed = r.max_speed;
  p.motor = {r.mass, sc.motor_tau_of(i), sc.max_force_of(i)};  // the robot's own, else physics.*
  return p;
}

namespace omni {

Vec3 command(const Plant& p, const Vec3& u) {
  Vec3 v = p.S.cwiseProduct(u);
  const double cap = p.max_speed;
  if (cap < std::numeric_limits<double>::infinity() && v.norm() > cap) {
    v *= cap / v.norm();  // the motor cannot be commanded faster
  }
  return v;
}

}  // namespace omni

}  // namespace bfsim
