// motion: {waypoints: [[t, [x, y(, z)]], ...], smooth: bool}: through the points at their times,
// held before the first and after the last; piecewise linear, or C1 cubic Hermite when smooth.
#include "../motion_kinds.hpp"

#include "bfsim/scenario/limits.hpp"
#include "../text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace bfsim::motion_kinds {

namespace {

using namespace scenario_read;

void read(const Context& ctx, const MapReader& m, LeaderMotion& mo, int d) {
  const YNode w = m.optional("waypoints");
  const std::string wp = m.path("waypoints");
  ctx.note(w, wp);
  if (!w.is_sequence() || w.size() == 0) ctx.fail(w, wp, "expected a list of [t, [x, y...]] pairs");
  check_length(ctx, w, wp, 100000, "waypoints");
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::string at = wp + "[" + std::to_string(k) + "]";
    ctx.note(w[k], at);
    if (!w[k].is_sequence() || w[k].size() != 2) ctx.fail(w[k], at, "a waypoint is [t, [x, y...]] (seconds, metres)");
    Waypoint p;
    p.t = as_number(ctx, w[k][0], at + "[0]");
    p.p_W = as_vector(ctx, w[k][1], at + "[1]", d, 0.0);
    mo.waypoints.push_back(p);
  }
  if (const YNode sm = m.optional("smooth")) mo.smooth = as_bool(ctx, sm, m.path("smooth"));
}

void write(YAML::Emitter& y, const LeaderMotion& mo, int d) {
  y << YAML::Key << "waypoints" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const Waypoint& w : mo.waypoints) {
    y << YAML::Flow << YAML::BeginSeq << w.t;
    write_vector(y, w.p_W, d);
    y << YAML::EndSeq;
  }
  y << YAML::EndSeq << YAML::Key << "smooth" << YAML::Value << mo.smooth;
}

void validate(const spec_checks::Checker& ck, const Scenario&, const RobotSpec& r, const std::string& mp) {
  using spec_text::fmt_num;
  const LeaderMotion& mo = r.motion;
  const std::string wp = mp + ".waypoints";
  for (std::size_t w = 0; w < mo.waypoints.size(); ++w) {
    const std::string at = wp + "[" + std::to_string(w) + "]";
    const double t = mo.waypoints[w].t;
    if (!(t >= 0 && t <= limits::kMaxMagnitude)) ck.fail(at + "[0]", "a waypoint time must be within [0, 1e9] s, got " + fmt_num(t), at);
    if (w > 0 && !(t > mo.waypoints[w - 1].t)) {
      ck.fail(at + "[0]", "waypoint times must increase: " + fmt_num(t) + " s follows " + fmt_num(mo.waypoints[w - 1].t) + " s", at);
    }
    ck.coordinates(at + "[1]", mo.waypoints[w].p_W);
  }
  if (!((mo.waypoints.front().p_W - r.start_W).norm() <= start_tolerance(r.start_W))) {
    ck.fail(wp + "[0][1]", "the path starts at its first waypoint, which must equal the leader's start", wp + "[0]");
  }
}

// Smooth tangents: zero at the ends, central differences (non-uniform Catmull-Rom) inside, so
// the velocity is continuous everywhere, also where the path starts and stops.
Vec3 position(const LeaderMotion& mo, const Vec3&, double t) {
  const auto& w = mo.waypoints;
  if (t <= w.front().t) return w.front().p_W;
  if (t >= w.back().t) return w.back().p_W;
  const auto it = std::upper_bound(w.begin(), w.end(), t, [](double x, const Waypoint& p) { return x < p.t; });
  const std::size_t k = static_cast<std::size_t>(it - w.begin()) - 1;  // w[k].t <= t < w[k+1].t
  const double t0 = w[k].t, t1 = w[k + 1].t, h = t1 - t0;
  const double s = (t - t0) / h;
  if (!mo.smooth) return w[k].p_W + s * (w[k + 1].p_W - w[k].p_W);
  auto tangent = [&](std::size_t j) -> Vec3 {  // [m/s]
    if (j == 0 || j + 1 == w.size()) return Vec3::Zero();
    return (w[j + 1].p_W - w[j - 1].p_W) / (w[j + 1].t - w[j - 1].t);
  };
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * w[k].p_W + h10 * h * tangent(k) + h01 * w[k + 1].p_W + h11 * h * tangent(k + 1);
}

}  // namespace

extern const MotionSchema kWaypoints = {MotionKind::waypoints, "waypoints", "smooth", read, write, validate, position};

}  // namespace bfsim::motion_kinds
