// A robot's dynamics sub-block (robots.NAME.dynamics): the follower plant's kind.
#include "read_sections.hpp"

namespace bfsim::scenario_read {

void read_dynamics(const Context& ctx, const YNode& n, const std::string& path, RobotSpec& r) {
  const MapReader dm(ctx, n, path, {"kind"});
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
}

}  // namespace bfsim::scenario_read
