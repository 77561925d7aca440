// motion: {circle: {centre, radius, period}}: a circle about the centre in the plane z = start z,
// starting where the leader starts; one turn per |period|, > 0 counter-clockwise, < 0 clockwise.
#include "../motion_kinds.hpp"

#include "bfsim/scenario/limits.hpp"
#include "../text.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>

namespace bfsim::motion_kinds {

namespace {

using namespace scenario_read;

void read(const Context& ctx, const MapReader& m, LeaderMotion& mo, int d) {
  const MapReader c(ctx, m.optional("circle"), m.path("circle"), {"centre", "radius", "period"});
  mo.centre_W = as_vector(ctx, c.required("centre"), c.path("centre"), d, 0.0);
  mo.radius = as_number(ctx, c.required("radius"), c.path("radius"));
  mo.period = as_number(ctx, c.required("period"), c.path("period"));
}

void write(YAML::Emitter& y, const LeaderMotion& mo, int d) {
  y << YAML::Key << "circle" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "centre" << YAML::Value;
  write_vector(y, mo.centre_W, d);
  y << YAML::Key << "radius" << YAML::Value << mo.radius << YAML::Key << "period" << YAML::Value << mo.period
    << YAML::EndMap;
}

void validate(const spec_checks::Checker& ck, const Scenario& sc, const RobotSpec& r, const std::string& mp) {
  using spec_text::fmt_num;
  const LeaderMotion& mo = r.motion;
  const double tol = start_tolerance(r.start_W);
  ck.coordinates(mp + ".circle.centre", mo.centre_W);
  ck.positive(mp + ".circle.radius", mo.radius, limits::kMaxCoordinate);
  ck.period(mp + ".circle.period", mo.period);
  Vec3 off = r.start_W - mo.centre_W;
  if (sc.dimension == 3 && std::abs(off.z()) > tol) {
    ck.fail(mp + ".circle.centre", "the circle lies in the plane z = start z: the centre's z must equal the start's", mp);
  }
  off.z() = 0;
  if (!(std::abs(off.norm() - mo.radius) <= 1e-9 * (1.0 + mo.radius + r.start_W.norm()))) {
    ck.fail(mp + ".circle.radius", "the leader starts on its circle: the start is " + fmt_num(off.norm()) +
                                       " m from the centre, radius " + fmt_num(mo.radius) + " m", mp);
  }
}

Vec3 position(const LeaderMotion& mo, const Vec3& start_W, double t) {
  const Vec3 off = start_W - mo.centre_W;
  const double phase = std::atan2(off.y(), off.x()) + 2 * std::numbers::pi * t / mo.period;
  return Vec3(mo.centre_W.x() + mo.radius * std::cos(phase), mo.centre_W.y() + mo.radius * std::sin(phase), start_W.z());
}

}  // namespace

extern const MotionSchema kCircle = {MotionKind::circle, "circle", nullptr, read, write, validate, position};

}  // namespace bfsim::motion_kinds
