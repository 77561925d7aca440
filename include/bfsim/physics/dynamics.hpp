// Follower dynamics (a robot's plant): how its drive turns the law's single-integrator input u_i
// into motion. One kind per entry of DynamicsKind (scenario.hpp, `robots[].dynamics.kind`):
//   omni  the paper's p_i' = S_i u_i (eq. (7)) on a force-limited omnidirectional velocity motor:
//         v_cmd = S_i u_i capped at max_speed, F = m (v_cmd - v) / tau per axis, clipped.
//   unicycle  a differential-drive robot (d = 2, physics/unicycle.hpp): the held command S_i u_i
//         is mapped every physics step to the wheels' forward speed and yaw rate, which the
//         drive tracks; its body turns about z and skids when friction cannot hold it.
// A new kind is an enum entry, a case in each of plant_command() and plant_drive() below, and
// its own file (src/physics/<kind>.cpp); the compiler (-Wswitch, no default) names a switch
// that misses it. The plant sees the robot's own motion (velocity, yaw), never its neighbours.
#pragma once

#include "bfsim/core/vec.hpp"
#include "bfsim/physics/motor.hpp"
#include "bfsim/physics/unicycle.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// What a follower's plant gives its control tick, resolved from its RobotSpec once
// (Model::plants). Its drive's mass, time constant and force limit, which every physics step
// reads, are kept apart and packed (Model::motors, make_motor()).
struct Plant {
  DynamicsKind kind = DynamicsKind::omni;
  Vec3 S = Vec3::Ones();   // diagonal of S_i, eq. (7)
  double max_speed = 0;    // [m/s] cap on the commanded speed (infinity: none)
};

// The robot's own motion, as its drive senses it.
struct PlantState {
  Vec3 v_W = Vec3::Zero();  // [m/s]
  double yaw = 0;           // [rad] about z (d = 2; 0 in d = 3)
};

Plant make_plant(const Scenario& sc, int i);
MotorSpec make_motor(const Scenario& sc, int i);  // the robot's own, else physics.*
// A unicycle robot's drive parameters (its torque limit and moment of inertia resolved from its
// body: sphere 2/5 m r^2, upright cylinder 1/2 m r^2, box m (x^2 + y^2) / 12, mesh as the disc of
// its bounding radius).
unicycle::Params make_unicycle(const Scenario& sc, int i);

namespace omni {
Vec3 command(const Plant& p, const Vec3& u);
}  // namespace omni

// At each control tick: the velocity the drive tracks until the next tick.
inline Vec3 plant_command(const Plant& p, const Vec3& u, const PlantState& st) {
  (void)st;
  switch (p.kind) {
    case DynamicsKind::omni: return omni::command(p, u);
    case DynamicsKind::unicycle: return omni::command(p, u);  // S u capped at max_speed, held; mapped every step
  }
  return omni::command(p, u);  // not reached
}

// Each physics step, an omni robot: the drive's force toward the held command. (A unicycle's
// step, which also turns the body, is unicycle::drive(); sim/step.cpp calls each by kind.)
inline MotorOutput plant_drive(const MotorSpec& motor, const Vec3& v_cmd_W, const PlantState& st) {
  return motor_force(motor, v_cmd_W, st.v_W);
}

}  // namespace bfsim
