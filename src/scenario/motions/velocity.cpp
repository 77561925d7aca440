// motion: {velocity: [vx, vy(, vz)]}: p(t) = start + v t.
#include "../motion_kinds.hpp"

#include "bfsim/scenario/limits.hpp"
#include "../text.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

namespace bfsim::motion_kinds {

namespace {

using namespace scenario_read;

void read(const Context& ctx, const MapReader& m, LeaderMotion& mo, int d) {
  mo.velocity_W = as_vector(ctx, m.optional("velocity"), m.path("velocity"), d, 0.0);
}

void write(YAML::Emitter& y, const LeaderMotion& mo, int d) {
  y << YAML::Key << "velocity" << YAML::Value;
  write_vector(y, mo.velocity_W, d);
}

void validate(const spec_checks::Checker& ck, const Scenario& sc, const RobotSpec& r, const std::string& mp) {
  for (int a = 0; a < sc.dimension; ++a) {
    const double v = r.motion.velocity_W[a];
    if (!(std::abs(v) <= limits::kMaxMagnitude)) {
      ck.fail(mp + ".velocity[" + std::to_string(a) + "]",
              "must be within +-1e9 m/s (simulator limit), got " + spec_text::fmt_num(v));
    }
  }
}

Vec3 position(const LeaderMotion& mo, const Vec3& start_W, double t) { return start_W + mo.velocity_W * t; }

}  // namespace

extern const MotionSchema kVelocity = {MotionKind::velocity, "velocity", nullptr, read, write, validate, position};

}  // namespace bfsim::motion_kinds
