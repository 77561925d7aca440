// Per-axis velocity motor: the force a follower's drive applies each physics step to track the
// commanded velocity v_cmd = S_i u_i. First-order tracking with time constant tau, saturated.
#pragma once

#include "bfsim/core/vec.hpp"

namespace bfsim {

struct MotorSpec {
  double mass = 1.0;       // [kg]
  double tau = 0.02;       // [s] time constant of the velocity loop
  double max_force = 50;   // [N] per axis
};

struct MotorOutput {
  Vec3 force_W = Vec3::Zero();  // [N]
  bool saturated = false;       // some axis hit max_force
};

// F = m (v_cmd - v) / tau per axis, clipped to +-max_force. With the physics step dt <= tau the
// discrete loop is stable and does not overshoot (dt / tau <= 1).
MotorOutput motor_force(const MotorSpec& m, const Vec3& v_cmd_W, const Vec3& v_W);

}  // namespace bfsim
