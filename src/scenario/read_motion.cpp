// A leader's motion sub-block (robots.NAME.motion).
#include "read_sections.hpp"

#include "bfsim/scenario/limits.hpp"

namespace bfsim::scenario_read {

// motion: {velocity: [..]} | {waypoints: [[t, [..]], ...], smooth: bool} | {circle: {centre, radius, period}}
LeaderMotion read_motion(const Context& ctx, const YNode& n, const std::string& path, int d) {
  const MapReader m(ctx, n, path, {"velocity", "waypoints", "smooth", "circle"});
  LeaderMotion mo;
  const int kinds = m.has("velocity") + m.has("waypoints") + m.has("circle");
  if (kinds != 1) ctx.fail(n, path, "give exactly one of velocity, waypoints or circle");
  if (m.has("smooth") && !m.has("waypoints")) ctx.fail(m.optional("smooth"), m.path("smooth"), "smooth is for waypoints");
  if (const YNode v = m.optional("velocity")) {
    mo.kind = MotionKind::velocity;
    mo.velocity_W = as_vector(ctx, v, m.path("velocity"), d, 0.0);
  } else if (const YNode w = m.optional("waypoints")) {
    mo.kind = MotionKind::waypoints;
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
  } else {
    mo.kind = MotionKind::circle;
    const MapReader c(ctx, m.optional("circle"), m.path("circle"), {"centre", "radius", "period"});
    mo.centre_W = as_vector(ctx, c.required("centre"), c.path("centre"), d, 0.0);
    mo.radius = as_number(ctx, c.required("radius"), c.path("radius"));
    mo.period = as_number(ctx, c.required("period"), c.path("period"));
  }
  return mo;
}

}  // namespace bfsim::scenario_read
