// maneuver: a moving target formation (translate, scale, rotate).
#include "read_sections.hpp"

namespace bfsim::scenario_read {

void read_maneuver(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "maneuver", {"translate", "scale_rate", "rotate_deg_s", "from", "until"});
  ManeuverSpec& mv = sc.maneuver;
  mv.present = true;
  if (const YNode t = m.optional("translate")) mv.translate_W = as_vector(ctx, t, m.path("translate"), sc.dimension, 0.0);
  mv.scale_rate = number_or(ctx, m, "scale_rate", 0.0);
  mv.rotate_deg_s = number_or(ctx, m, "rotate_deg_s", 0.0);
  mv.from = number_or(ctx, m, "from", 0.0);
  if (const YNode u = m.optional("until")) mv.until = as_number_or_inf(ctx, u, m.path("until"));
}

}  // namespace bfsim::scenario_read
