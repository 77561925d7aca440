// expect: the checks `bfsim test` applies to a run (bounds, some relative to T).
#include "read_sections.hpp"

#include "bfsim/scenario/bound.hpp"

namespace bfsim::scenario_read {

void read_expect(const Context& ctx, const YNode& n, Scenario& sc) {
  std::vector<std::string_view> keys;
  for (const auto& f : Expectation::kNumbers) keys.emplace_back(f.key);
  for (const auto& f : Expectation::kCounts) keys.emplace_back(f.key);
  const MapReader m(ctx, n, "expect", keys);
  Expectation& e = sc.expect;
  for (const auto& f : Expectation::kNumbers) {
    const YNode v = m.optional(f.key);
    if (!v) continue;
    double x = 0;
    if (f.field == &Expectation::convergence_time_max && v.is_scalar() && !yaml_doc::decode(v.scalar(), x)) {
      // A bound in terms of T (bound.hpp), e.g. "1.02*T".
      ctx.note(v, m.path(f.key));
      std::string problem;
      const auto b = parse_relative_bound(v.str(), problem);
      if (!b) ctx.fail(v, m.path(f.key), "'" + v.str() + "' " + problem);
      if (b->at(sc.controller.T) < 0) {
        ctx.fail(v, m.path(f.key), "'" + v.str() + "' is " + spec_text::fmt_num(b->at(sc.controller.T)) +
                                       " s at T = " + spec_text::fmt_num(sc.controller.T) + " s; a time bound must be >= 0");
      }
      e.convergence_time_relative = *b;
      e.convergence_time_max = b->at(sc.controller.T);
      continue;
    }
    e.*f.field = as_number(ctx, v, m.path(f.key));
  }
  for (const auto& f : Expectation::kCounts) {
    if (const YNode v = m.optional(f.key)) e.*f.field = as_integer(ctx, v, m.path(f.key));
  }
  if (e.empty()) ctx.fail(n, "expect", "an expect block needs at least one check");
}

}  // namespace bfsim::scenario_read
