// Velocity motor: first-order tracking, saturated per axis.
#include <catch2/catch.hpp>

#include "bfsim/physics/motor.hpp"

using namespace bfsim;

TEST_CASE("the motor force is m (v_cmd - v) / tau until it saturates per axis", "[motor]") {
  const MotorSpec m{2.0, 0.02, 50.0};
  MotorOutput out = motor_force(m, Vec3(0.3, -0.2, 0), Vec3(0.1, 0, 0));
  CHECK((out.force_W - Vec3(2 * 0.2 / 0.02, 2 * -0.2 / 0.02, 0)).norm() < 1e-12);
  CHECK_FALSE(out.saturated);
  out = motor_force(m, Vec3(10, -0.1, 0), Vec3(0, 0, 0));
  CHECK(out.force_W.x() == 50.0);                    // clipped
  CHECK(out.force_W.y() == Approx(2 * -0.1 / 0.02));  // other axis untouched
  CHECK(out.saturated);
  out = motor_force(m, Vec3(0, 0, -10), Vec3(0, 0, 0));
  CHECK(out.force_W.z() == -50.0);
}
