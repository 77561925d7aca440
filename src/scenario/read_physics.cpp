// collision (the avoidance term) and physics (the step and motor defaults).
#include "read_sections.hpp"

namespace bfsim::scenario_read {

void read_collision(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "collision", {"gamma", "radius"});
  sc.collision.gamma = as_number(ctx, m.required("gamma"), m.path("gamma"));
  sc.collision.radius = as_number(ctx, m.required("radius"), m.path("radius"));
}

void read_physics(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "physics", {"step", "max_force", "motor_tau", "height"});
  PhysicsSpec& p = sc.physics;
  p.step = number_or(ctx, m, "step", p.step);
  p.max_force = number_or(ctx, m, "max_force", p.max_force);
  p.motor_tau = number_or(ctx, m, "motor_tau", p.motor_tau);
  p.height = number_or(ctx, m, "height", p.height);
}

}  // namespace bfsim::scenario_read
