// A leader's motion sub-block (robots.NAME.motion): exactly one kind's key, read by its entry in
// the motion table (motion_kinds.hpp; each kind in src/scenario/motions/<kind>.cpp).
#include "read_sections.hpp"

#include "motion_kinds.hpp"

namespace bfsim::scenario_read {

// motion: {velocity: [..]} | {waypoints: [[t, [..]], ...], smooth: bool} | {circle: {..}} | ...
LeaderMotion read_motion(const Context& ctx, const YNode& n, const std::string& path, int d) {
  std::vector<std::string_view> keys;
  for (const motion_kinds::MotionSchema* k : motion_kinds::all()) {
    keys.emplace_back(k->name);
    if (k->extra) keys.emplace_back(k->extra);
  }
  const MapReader m(ctx, n, path, keys);
  int kinds = 0;
  for (const motion_kinds::MotionSchema* k : motion_kinds::all()) kinds += m.has(k->name);
  if (kinds != 1) ctx.fail(n, path, "give exactly one of " + motion_kinds::names());
  LeaderMotion mo;
  for (const motion_kinds::MotionSchema* k : motion_kinds::all()) {
    if (k->extra && m.has(k->extra) && !m.has(k->name)) {
      ctx.fail(m.optional(k->extra), m.path(k->extra), std::string(k->extra) + " is for " + k->name);
    }
  }
  for (const motion_kinds::MotionSchema* k : motion_kinds::all()) {
    if (!m.has(k->name)) continue;
    mo.kind = k->kind;
    k->read(ctx, m, mo, d);
  }
  return mo;
}

}  // namespace bfsim::scenario_read
