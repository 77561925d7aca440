// The scenario reader's sections (internal to src/scenario): one function per top-level section
// or robot sub-block, each in its own read_<name>.cpp, called from read_root (read_scenario.cpp)
// or read_robot (read_robot.cpp). A new section is one function here, its file, and one call.
#pragma once

#include "read_context.hpp"

namespace bfsim::scenario_read {

// Top-level sections, in the order read_root reads them (robots before graph, disturbances and
// expect: those name robots; controller before expect: bounds relative to T).
void read_controller(const Context& ctx, const YNode& n, Scenario& sc);
void read_collision(const Context& ctx, const YNode& n, Scenario& sc);
void read_physics(const Context& ctx, const YNode& n, Scenario& sc);
void read_robots(const Context& ctx, const YNode& robots, Scenario& sc);
void read_graph(const Context& ctx, const YNode& n, Scenario& sc);
void read_expect(const Context& ctx, const YNode& n, Scenario& sc);
void read_sensing(const Context& ctx, const YNode& n, Scenario& sc);
void read_disturbances(const Context& ctx, const YNode& n, Scenario& sc);
void read_maneuver(const Context& ctx, const YNode& n, Scenario& sc);

// Robot sub-blocks (robots.NAME.<block>); d is the scenario's dimension.
void read_dynamics(const Context& ctx, const YNode& n, const std::string& path, RobotSpec& r);
LeaderMotion read_motion(const Context& ctx, const YNode& n, const std::string& path, int d);

// A mesh file named in the scenario: relative to the scenario file's folder, then the working
// directory; kept absolute when found (read_robot.cpp).
std::string resolve_mesh_path(const std::string& source, const std::string& written);

// --set key=value, applied to the YAML tree before it is read.
void apply_override(Context& ctx, yaml_doc::Tree& tree, const Override& ov);

}  // namespace bfsim::scenario_read
