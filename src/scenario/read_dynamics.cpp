// A robot's dynamics sub-block (robots.NAME.dynamics): the follower plant's kind and, for
// kind: unicycle, its drive's fields (refused, located, on other kinds).
#include "read_sections.hpp"

namespace bfsim::scenario_read {

namespace {

void read_unicycle(const Context& ctx, const MapReader& dm, RobotSpec& r) {
  UnicycleSpec& u = r.unicycle;
  for (const char* key : {"offset", "max_speed", "max_turn_rate", "friction", "max_torque"}) {
    const YNode v = dm.optional(key);
    if (!v) continue;
    const std::string path = dm.path(key);
    if (r.dynamics != DynamicsKind::unicycle) {
      ctx.fail(v, path, std::string(key) + " is a field of kind: unicycle, not of kind: " + to_string(r.dynamics));
    }
    const std::string_view k = key;
    if (k == "offset") u.offset = as_number(ctx, v, path);
    if (k == "max_speed") u.max_speed = as_number_or_inf(ctx, v, path);
    if (k == "max_turn_rate") u.max_turn_rate = as_number_or_inf(ctx, v, path);
    if (k == "friction") u.friction = as_number_or_inf(ctx, v, path);
    if (k == "max_torque") u.max_torque = as_number_or_inf(ctx, v, path);
  }
}

}  // namespace

void read_dynamics(const Context& ctx, const YNode& n, const std::string& path, RobotSpec& r) {
  const MapReader dm(ctx, n, path, {"kind", "offset", "max_speed", "max_turn_rate", "friction", "max_torque"});
  const YNode k = dm.required("kind");
  const std::string kind = as_string(ctx, k, dm.path("kind"));
  bool known = false;
  std::string names;
  for (const DynamicsKind dk : kDynamicsKinds) {
    names += (names.empty() ? "" : ", ") + std::string(to_string(dk));
    if (kind == to_string(dk)) {
      r.dynamics = dk;
      known = true;
    }
  }
  if (!known) ctx.fail(k, dm.path("kind"), "unknown dynamics kind " + quoted(kind) + "; expected one of: " + names);
  read_unicycle(ctx, dm, r);
}

}  // namespace bfsim::scenario_read
