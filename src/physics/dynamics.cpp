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
  return p;
}

MotorSpec make_motor(const Scenario& sc, int i) {
  return {sc.robots[i].mass, sc.motor_tau_of(i), sc.max_force_of(i)};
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
