// motion: {ellipse: {centre, semi_axes: [a, b], period}}: an axis-aligned ellipse about the
// centre, semi-axis a along x and b along y, in the plane z = start z (3-D: the centre's z must
// be the start's). The leader starts on it; its phase comes from the start,
//   p(t) = centre + (a cos(phi0 + 2 pi t / P), b sin(phi0 + 2 pi t / P)),
//   phi0 = atan2((y0 - cy) / b, (x0 - cx) / a),
// one turn per |P|, P > 0 counter-clockwise, P < 0 clockwise (as circle; a = b is the circle).
#include "../motion_kinds.hpp"

#include "bfsim/scenario/limits.hpp"
#include "../text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bfsim::motion_kinds {

namespace {

using namespace scenario_read;

void read(const Context& ctx, const MapReader& m, LeaderMotion& mo, int d) {
  const MapReader e(ctx, m.optional("ellipse"), m.path("ellipse"), {"centre", "semi_axes", "period"});
  mo.centre_W = as_vector(ctx, e.required("centre"), e.path("centre"), d, 0.0);
  // Two entries in either dimension (the ellipse lies in a plane z = const).
  const YNode ax = e.required("semi_axes");
  const std::string at = e.path("semi_axes");
  ctx.note(ax, at);
  if (!ax.is_sequence() || ax.size() != 2) ctx.fail(ax, at, "expected [a, b]: the semi-axes along x and y in metres");
  mo.semi_axes = {as_number(ctx, ax[0], at + "[0]"), as_number(ctx, ax[1], at + "[1]")};
  mo.period = as_number(ctx, e.required("period"), e.path("period"));
}

void write(YAML::Emitter& y, const LeaderMotion& mo, int d) {
  y << YAML::Key << "ellipse" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "centre" << YAML::Value;
  write_vector(y, mo.centre_W, d);
  y << YAML::Key << "semi_axes" << YAML::Value << YAML::Flow << YAML::BeginSeq << mo.semi_axes[0] << mo.semi_axes[1]
    << YAML::EndSeq << YAML::Key << "period" << YAML::Value << mo.period << YAML::EndMap;
}

// The start's normalised radius |((x0 - cx) / a, (y0 - cy) / b)|: 1 on the ellipse.
double normalised_radius(const LeaderMotion& mo, const Vec3& start_W) {
  return std::hypot((start_W.x() - mo.centre_W.x()) / mo.semi_axes[0], (start_W.y() - mo.centre_W.y()) / mo.semi_axes[1]);
}

void validate(const spec_checks::Checker& ck, const Scenario& sc, const RobotSpec& r, const std::string& mp) {
  using spec_text::fmt_num;
  const LeaderMotion& mo = r.motion;
  const std::string ep = mp + ".ellipse";
  ck.coordinates(ep + ".centre", mo.centre_W);
  ck.positive(ep + ".semi_axes[0]", mo.semi_axes[0], limits::kMaxCoordinate);
  ck.positive(ep + ".semi_axes[1]", mo.semi_axes[1], limits::kMaxCoordinate);
  ck.period(ep + ".period", mo.period);
  if (sc.dimension == 3 && std::abs(r.start_W.z() - mo.centre_W.z()) > start_tolerance(r.start_W)) {
    ck.fail(ep + ".centre", "the ellipse lies in the plane z = start z: the centre's z must equal the start's", mp);
  }
  // On the ellipse to 1e-9 (1 + max(a, b) + |start|) / min(a, b) in normalised radius: the
  // circle's tolerance in metres when a = b.
  const double a = mo.semi_axes[0], b = mo.semi_axes[1];
  const double rho = normalised_radius(mo, r.start_W);
  if (!(std::abs(rho - 1) <= 1e-9 * (1.0 + std::max(a, b) + r.start_W.norm()) / std::min(a, b))) {
    ck.fail(ep + ".semi_axes", "the leader starts on its ellipse: ((x - cx)/a)^2 + ((y - cy)/b)^2 is " +
                                   fmt_num(rho * rho) + " at the start, not 1", mp);
  }
}

Vec3 position(const LeaderMotion& mo, const Vec3& start_W, double t) {
  const double a = mo.semi_axes[0], b = mo.semi_axes[1];
  const double phi0 = std::atan2((start_W.y() - mo.centre_W.y()) / b, (start_W.x() - mo.centre_W.x()) / a);
  const double phase = phi0 + 2 * std::numbers::pi * t / mo.period;
  return Vec3(mo.centre_W.x() + a * std::cos(phase), mo.centre_W.y() + b * std::sin(phase), start_W.z());
}

}  // namespace

extern const MotionSchema kEllipse = {MotionKind::ellipse, "ellipse", nullptr, read, write, validate, position};

}  // namespace bfsim::motion_kinds
