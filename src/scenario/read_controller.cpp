// controller: the control law and its gains.
#include "read_sections.hpp"

#include "bfsim/scenario/law_names.hpp"

namespace bfsim::scenario_read {

void read_controller(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "controller", {"law", "a", "b", "h", "T", "tick", "max_gain",
                                                      "ki"});
  ControllerSpec& c = sc.controller;
  const YNode law = m.required("law");
  ctx.note(law, m.path("law"));
  c.law = as_string(ctx, law, m.path("law"));
  c.a = as_number(ctx, m.required("a"), m.path("a"));
  if (c.law == kFiniteTimeLaw) {
    c.b = as_number(ctx, m.required("b"), m.path("b"));
    c.h = as_number(ctx, m.required("h"), m.path("h"));
  } else {
    c.b = number_or(ctx, m, "b", 1.0);
    c.h = number_or(ctx, m, "h", 1.0);
  }
  c.T = as_number(ctx, m.required("T"), m.path("T"));
  c.tick = as_number(ctx, m.required("tick"), m.path("tick"));
  if (const YNode g = m.optional("max_gain")) c.max_gain = as_number_or_inf(ctx, g, m.path("max_gain"));
  if (const YNode ki = m.optional("ki")) c.ki = as_number(ctx, ki, m.path("ki"));
}

}  // namespace bfsim::scenario_read
