#include "bfsim/physics/motor.hpp"

#include <algorithm>
#include <cmath>

namespace bfsim {

MotorOutput motor_force(const MotorSpec& m, const Vec3& v_cmd_W, const Vec3& v_W) {
  MotorOutput out;
  for (int k = 0; k < 3; ++k) {
    const double f = m.mass * (v_cmd_W[k] - v_W[k]) / m.tau;
    if (std::abs(f) > m.max_force) out.saturated = true;
    out.force_W[k] = std::clamp(f, -m.max_force, m.max_force);
  }
  return out;
}

}  // namespace bfsim
