// The differential-drive plant (DynamicsKind::unicycle): include/bfsim/physics/unicycle.hpp.
#include "bfsim/physics/unicycle.hpp"

#include <algorithm>
#include <cmath>

namespace bfsim::unicycle {

namespace {
Vec3 heading(double theta) { return {std::cos(theta), std::sin(theta), 0}; }
Vec3 normal(double theta) { return {-std::sin(theta), std::cos(theta), 0}; }
}  // namespace

double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1 - x * x / 6;  // the series' error is below 1e-17 here
  return std::sin(x) / x;
}

Wheels map_si_continuous(double offset, const Vec3& u_W, double theta) {
  return {heading(theta).dot(u_W), normal(theta).dot(u_W) / offset};
}

Wheels map_si(const Params& p, const Vec3& u_W, double theta, double dt) {
  if (!u_W.allFinite()) return {};  // the motor refuses a non-finite command: it stops
  const double uh = heading(theta).dot(u_W), un = normal(theta).dot(u_W);
  // The turn phi over the step: the axle's chord must be along the mean heading theta + phi/2,
  // and the controlled point's sideways part of u dt is what turning the lever l gives,
  // 2 l sin(phi/2): tan(phi/2) = un dt / (2 l + uh dt). atan2 keeps |phi| < 2 pi for any u.
  double phi = 2 * std::atan2(un * dt, 2 * p.offset + uh * dt);
  const double phi_max = p.max_turn_rate * dt;
  phi = std::clamp(phi, -phi_max, phi_max);
  Wheels out;
  out.w = phi / dt;
  // The axle's forward speed along the arc whose chord carries u's part along the mean heading.
  out.v = heading(theta + phi / 2).dot(u_W) / sinc(phi / 2);
  out.v = std::clamp(out.v, -p.max_speed, p.max_speed);
  return out;
}

DriveOutput drive(const Params& p, const MotorSpec& motor, const Wheels& target, const DriveState& st, double dt) {
  DriveOutput out;
  const double m = motor.mass;
  // Yaw rate: first order towards the target with tau, the torque limit on the change.
  const double dw_max = p.max_torque / p.inertia * dt;
  double dw = (target.w - st.w) * dt / motor.tau;
  if (std::abs(dw) > dw_max) {
    out.saturated = true;
    dw = std::clamp(dw, -dw_max, dw_max);
  }
  out.w = st.w + dw;
  const double phi = out.w * dt;
  const Vec3 h_m = heading(st.theta + phi / 2), n_m = normal(st.theta + phi / 2);
  // The axle's velocity now (the centre's less the lever's), its forward speed along h_m.
  const Vec3 v_axle = st.v_W - p.offset * st.w * normal(st.theta);
  const double f = v_axle.dot(h_m);
  double F_f = m * (target.v - f) / motor.tau;
  if (std::abs(F_f) > motor.max_force) {
    out.saturated = true;
    F_f = std::clamp(F_f, -motor.max_force, motor.max_force);
  }
  const double f_next = f + F_f / m * dt;
  // The centre's velocity over the step if the wheels roll without slipping: the axle on its arc
  // plus the lever turning (see the header).
  const Vec3 v_next = f_next * sinc(phi / 2) * h_m + (2 * p.offset * std::sin(phi / 2) / dt) * n_m;
  const Vec3 dv = v_next - st.v_W;
  const double F_h = m * dv.dot(h_m) / dt;
  double F_n = m * dv.dot(n_m) / dt;  // what the wheels' friction must give sideways
  const double F_grip = p.friction * m * kGravity;
  if (std::abs(F_n) > F_grip) {
    out.skidding = true;
    F_n = std::copysign(F_grip, F_n);
  }
  out.force_W = F_h * h_m + F_n * n_m;
  // The axle's sideways speed after the step (0 unless skidding).
  const Vec3 v_after = st.v_W + out.force_W / m * dt;
  out.slip = (v_after - v_next).dot(n_m);
  return out;
}

}  // namespace bfsim::unicycle
