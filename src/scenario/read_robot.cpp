// robots: each robot's fields and sub-blocks, and the list (read on two threads when long).
#include "read_sections.hpp"

#include "obstacles_io.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <system_error>
#include <thread>

namespace bfsim::scenario_read {

// A relative mesh path is looked up in the scenario file's folder, then the working directory;
// the file found is kept as an absolute path (so the run folder's scenario.yaml works from
// anywhere), a path that names no file is kept as written (validate() reports it).
std::string resolve_mesh_path(const std::string& source, const std::string& written) {
  namespace fs = std::filesystem;
  if (written.empty()) return written;
  std::error_code ec;
  const fs::path p(written);
  std::vector<fs::path> tries;
  if (p.is_absolute()) {
    tries.push_back(p);
  } else {
    const fs::path dir = fs::path(source).parent_path();
    if (!dir.empty()) tries.push_back(dir / p);
    tries.push_back(p);
  }
  for (const fs::path& t : tries) {
    if (fs::exists(t, ec)) {
      const fs::path abs = fs::absolute(t, ec);
      return ec ? t.string() : abs.lexically_normal().string();
    }
  }
  return written;
}

namespace {

// A display colour: "#rrggbb" (hex digits), or [r, g, b] with entries in [0, 1] (range checked
// by validate()).
Vec3 as_color(const Context& ctx, const YNode& n, const std::string& path) {
  ctx.note(n, path);
  const char* want = "expected a colour '#rrggbb' or [r, g, b] with entries in [0, 1], got ";
  if (n.is_sequence()) {
    if (n.size() != 3) ctx.fail(n, path, want + std::to_string(n.size()) + " entries");
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = as_number(ctx, n[k], path + "[" + std::to_string(k) + "]");
    return c;
  }
  if (!n.is_scalar()) ctx.fail(n, path, want + std::string(kind_name(n)));
  const std::string t = n.str();
  const bool hex = t.size() == 7 && t[0] == '#' &&
                   std::all_of(t.begin() + 1, t.end(), [](unsigned char ch) { return std::isxdigit(ch) != 0; });
  if (!hex) ctx.fail(n, path, want + quoted(t));
  Vec3 c;
  for (int k = 0; k < 3; ++k) c[k] = std::stoi(t.substr(1 + 2 * k, 2), nullptr, 16) / 255.0;
  return c;
}

}  // namespace

RobotSpec read_robot(const Context& ctx, const YNode& n, std::size_t idx, int d) {
  const std::string fallback = "robots[" + std::to_string(idx) + "]";
  if (!n.is_map()) ctx.fail(n, fallback, std::string("expected a robot map, got ") + kind_name(n));
  RobotSpec r;
  {
    const YNode nm = n["name"];
    if (!nm) ctx.fail(n, fallback + ".name", "required field is missing");
    ctx.note(nm, fallback + ".name");
    r.name = as_string(ctx, nm, fallback + ".name");
  }
  // Fields are named by the robot's name; a name validate() will refuse is not used in paths.
  const MapReader m(ctx, n, valid_identifier(r.name) ? "robots." + r.name : fallback,
                    {"name", "role", "start", "target", "S", "S_model", "mass", "body", "shape",
                     "radius", "size", "heading", "max_speed", "mesh", "max_force", "motor_tau",
                     "color", "motion", "start_velocity", "dynamics"});
  const YNode role = m.required("role");
  const std::string role_s = as_string(ctx, role, m.path("role"));
  if (role_s == "leader") {
    r.role = Role::leader;
  } else if (role_s == "follower") {
    r.role = Role::follower;
  } else {
    ctx.fail(role, m.path("role"), "expected leader or follower, got " + quoted(role_s));
  }
  r.start_W = as_vector(ctx, m.required("start"), m.path("start"), d, 0.0);
  if (r.role == Role::follower) {
    r.target_W = as_vector(ctx, m.required("target"), m.path("target"), d, 0.0);
  } else {
    // validate() checks a leader's target equals its start; parse_scenario() then uses the start.
    const YNode t = m.optional("target");
    r.target_W = t ? as_vector(ctx, t, m.path("target"), d, 0.0) : r.start_W;
  }
  if (const YNode s = m.optional("S")) r.S = as_vector(ctx, s, m.path("S"), d, 1.0);
  r.S_model = r.S;
  if (const YNode s = m.optional("S_model")) {
    r.S_model = as_vector(ctx, s, m.path("S_model"), d, 1.0);
  }
  r.mass = number_or(ctx, m, "mass", 1.0);
  if (const YNode b = m.optional("body")) {
    const std::string k = as_string(ctx, b, m.path("body"));
    if (k == "static") {
      r.body = BodyKind::static_body;
    } else if (k == "kinematic") {
      r.body = BodyKind::kinematic;
    } else if (k == "dynamic") {
      r.body = BodyKind::dynamic;
    } else {
      ctx.fail(b, m.path("body"), "expected static, kinematic or dynamic, got " + quoted(k));
    }
  }
  if (const YNode sh = m.optional("shape")) {
    ctx.note(sh, m.path("shape"));
    const std::string k = as_string(ctx, sh, m.path("shape"));
    r.shape = scenario_sections::shape_named(k);
    if (!r.shape) ctx.fail(sh, m.path("shape"), "expected sphere, cylinder, box or mesh, got " + quoted(k));
  }
  if (const YNode rad = m.optional("radius")) r.radius = as_number(ctx, rad, m.path("radius"));
  // Edge lengths x, y, z: three entries in either dimension (a box has a height in 2-D too).
  if (const YNode sz = m.optional("size")) r.size = as_vector(ctx, sz, m.path("size"), 3, 0.0);
  if (const YNode h = m.optional("heading")) {
    if (d == 2) {
      // [deg] the camera axis in the plane, counter-clockwise from +x.
      const double deg = as_number(ctx, h, m.path("heading"));
      const double rad = deg * 3.14159265358979323846 / 180;
      r.heading = Vec3(std::cos(rad), std::sin(rad), 0);
    } else {
      r.heading = as_vector(ctx, h, m.path("heading"), 3, 0.0);  // a direction; validate() normalises
    }
  }
  if (const YNode ms = m.optional("max_speed")) r.max_speed = as_number_or_inf(ctx, ms, m.path("max_speed"));
  if (const YNode dy = m.optional("dynamics")) read_dynamics(ctx, dy, m.path("dynamics"), r);
  if (const YNode me = m.optional("mesh")) {
    ctx.note(me, m.path("mesh"));
    r.mesh = resolve_mesh_path(ctx.file(), as_string(ctx, me, m.path("mesh")));
  }
  if (const YNode f = m.optional("max_force")) r.max_force = as_number(ctx, f, m.path("max_force"));
  if (const YNode t = m.optional("motor_tau")) r.motor_tau = as_number(ctx, t, m.path("motor_tau"));
  if (const YNode c = m.optional("color")) r.color = as_color(ctx, c, m.path("color"));
  if (const YNode mo = m.optional("motion")) r.motion = read_motion(ctx, mo, m.path("motion"), d);
  if (const YNode sv = m.optional("start_velocity")) {
    r.start_velocity = as_vector(ctx, sv, m.path("start_velocity"), d, 0.0);
  }
  return r;
}

// Lists from this many robots are read on two threads, the second half on its own thread with
// its notes kept aside and recorded after the first half's: the same robots, the same map in the
// same order, the first error in the file's order (a 10 000-robot file: bench_startup).
constexpr std::size_t kTwoThreadRobots = 2000;

void read_robots(const Context& ctx, const YNode& robots, Scenario& sc) {
  const std::size_t n = robots.size();
  const int d = sc.dimension;
  sc.robots.reserve(n);
  const std::size_t mid = n >= kTwoThreadRobots ? n / 2 : n;
  PendingNotes pending;
  const Context second(ctx, pending);
  std::vector<RobotSpec> tail;
  std::exception_ptr tail_error;
  std::atomic<bool> stop{false};
  std::thread other;
  if (mid < n) {
    tail.reserve(n - mid);
    try {
      other = std::thread([&] {
        try {
          for (std::size_t k = mid; k < n && !stop.load(std::memory_order_relaxed); ++k) {
            tail.push_back(read_robot(second, robots[k], k, d));
          }
        } catch (...) {
          tail_error = std::current_exception();
        }
      });
    } catch (const std::system_error&) {
      // No second thread: this one reads them all, in turn.
    }
  }
  const std::size_t here = other.joinable() ? mid : n;
  try {
    for (std::size_t k = 0; k < here; ++k) sc.robots.push_back(read_robot(ctx, robots[k], k, d));
  } catch (...) {
    stop = true;  // an error in the first half comes first
    if (other.joinable()) other.join();
    throw;
  }
  if (!other.joinable()) return;
  other.join();
  if (tail_error) std::rethrow_exception(tail_error);
  pending.replay(sc.locations, ctx.file());
  for (RobotSpec& r : tail) sc.robots.push_back(std::move(r));
}

}  // namespace bfsim::scenario_read
