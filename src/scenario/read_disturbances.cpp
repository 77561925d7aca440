// disturbances: forces on followers (constant, step, impulse, sine, white).
#include "read_sections.hpp"

#include "bfsim/scenario/limits.hpp"
#include <unordered_map>

namespace bfsim::scenario_read {

namespace {

// robots: all | [names]; names are resolved to indices (an unknown name is a form error).
std::vector<int> read_robot_set(const Context& ctx, const YNode& n, const std::string& path,
                                const Scenario& sc) {
  ctx.note(n, path);
  if (n.is_scalar() && n.str() == "all") return {};
  if (!n.is_sequence()) ctx.fail(n, path, "expected all or a list of robot names");
  check_length(ctx, n, path, limits::kMaxRobots, "robots");
  std::unordered_map<std::string, int> by_name;
  for (int k = 0; k < sc.n(); ++k) by_name.emplace(sc.robots[k].name, k);
  std::vector<int> out;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    const std::string nm = as_string(ctx, n[k], at);
    const auto it = by_name.find(nm);
    if (it == by_name.end()) ctx.fail(n[k], at, "unknown robot " + quoted(nm));
    out.push_back(it->second);
  }
  if (out.empty()) ctx.fail(n, path, "an empty list of robots (write all for every follower)");
  return out;
}

}  // namespace

void read_disturbances(const Context& ctx, const YNode& n, Scenario& sc) {
  ctx.note(n, "disturbances");
  if (!n.is_sequence()) ctx.fail(n, "disturbances", std::string("expected a list of disturbances, got ") + kind_name(n));
  check_length(ctx, n, "disturbances", 10000, "disturbances");
  const int d = sc.dimension;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string path = "disturbances[" + std::to_string(k) + "]";
    const MapReader m(ctx, n[k], path,
                      {"kind", "robots", "force", "from", "until", "t", "impulse", "amplitude", "period", "sigma"});
    DisturbanceSpec ds;
    const YNode kind = m.required("kind");
    ctx.note(kind, m.path("kind"));
    const std::string kn = as_string(ctx, kind, m.path("kind"));
    if (kn == "constant") {
      ds.kind = DisturbanceKind::constant;
      ds.force = as_vector(ctx, m.required("force"), m.path("force"), d, 0.0);
    } else if (kn == "step") {
      ds.kind = DisturbanceKind::step;
      ds.force = as_vector(ctx, m.required("force"), m.path("force"), d, 0.0);
      ds.from = as_number(ctx, m.required("from"), m.path("from"));
      ds.until = as_number_or_inf(ctx, m.required("until"), m.path("until"));
    } else if (kn == "impulse") {
      ds.kind = DisturbanceKind::impulse;
      ds.t = as_number(ctx, m.required("t"), m.path("t"));
      ds.impulse = as_vector(ctx, m.required("impulse"), m.path("impulse"), d, 0.0);
    } else if (kn == "sine") {
      ds.kind = DisturbanceKind::sine;
      ds.amplitude = as_vector(ctx, m.required("amplitude"), m.path("amplitude"), d, 0.0);
      ds.period = as_number(ctx, m.required("period"), m.path("period"));
    } else if (kn == "white") {
      ds.kind = DisturbanceKind::white;
      ds.sigma = as_number(ctx, m.required("sigma"), m.path("sigma"));
    } else {
      ctx.fail(kind, m.path("kind"), "expected constant, step, impulse, sine or white, got " + quoted(kn));
    }
    if (kn != "step") {
      if (const YNode f = m.optional("from")) ds.from = as_number(ctx, f, m.path("from"));
      if (const YNode u = m.optional("until")) ds.until = as_number_or_inf(ctx, u, m.path("until"));
    }
    const YNode rs = m.required("robots");
    ds.robots = read_robot_set(ctx, rs, m.path("robots"), sc);
    sc.disturbances.push_back(std::move(ds));
  }
}

}  // namespace bfsim::scenario_read
