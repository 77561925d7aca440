// The table of leader-motion kinds (internal to src/scenario): for each kind of robots[].motion,
// its name, how it is read, written, validated and where it puts the leader at time t. A new
// kind is its enumerator (MotionKind, kMotionKinds in scenario.hpp), its file
// src/scenario/motions/<kind>.cpp defining its MotionSchema, and one entry in motion_kinds.cpp.
#pragma once

#include "bfsim/scenario/scenario.hpp"
#include "checks.hpp"
#include "read_context.hpp"

#include <span>
#include <string>

namespace YAML {
class Emitter;
}

namespace bfsim::motion_kinds {

struct MotionSchema {
  MotionKind kind;
  const char* name;   // its key in the motion map: motion: {<name>: ...}
  const char* extra;  // a sibling key only this kind allows (waypoints: smooth), or nullptr
  // Reads the kind's fields from the motion map m (its key is there) into mo; d: the dimension.
  void (*read)(const scenario_read::Context& ctx, const scenario_read::MapReader& m, LeaderMotion& mo, int d);
  // Writes the kind's keys into the motion's open flow map (scenario.yaml: reads back the same).
  void (*write)(YAML::Emitter& y, const LeaderMotion& mo, int d);
  // Refuses bad values of robot r's motion with located errors; mp is "robots.NAME.motion".
  void (*validate)(const spec_checks::Checker& ck, const Scenario& sc, const RobotSpec& r, const std::string& mp);
  // [m] the leader's position at t [s] for a leader that starts at start_W (validated motions).
  Vec3 (*position)(const LeaderMotion& mo, const Vec3& start_W, double t);
};

// Every kind but none, in kMotionKinds' order (the order of the reader's allowed keys).
std::span<const MotionSchema* const> all();

// The entry of kind k (k != none).
const MotionSchema& of(MotionKind k);

// "velocity, waypoints, circle or ellipse": the kinds' names for messages.
std::string names();

// [m] d entries of v as a flow list [x, y(, z)] (the writer's form of a vector).
void write_vector(YAML::Emitter& y, const Vec3& v, int d);

// The start-on-path tolerance of a leader starting at start_W [m]: 1e-9 (1 + |start|).
inline double start_tolerance(const Vec3& start_W) { return 1e-9 * (1.0 + start_W.norm()); }

}  // namespace bfsim::motion_kinds
