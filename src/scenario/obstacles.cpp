// The scenario's static bodies (obstacles: and arena:) as shapes at poses, and their checks.
#include <cmath>
#include <numbers>
#include <unordered_set>

#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/scenario/limits.hpp"
#include "obstacles_io.hpp"
#include "text.hpp"

namespace bfsim {

namespace {

const char* const kArenaWalls[] = {"arena_xmin", "arena_xmax", "arena_ymin", "arena_ymax"};

StaticBody box_wall(const char* name, const Vec3& centre, const Vec3& size) {
  StaticBody b;
  b.name = name;
  b.position_W = centre;
  b.shape.kind = Shape::box;
  b.shape.size = size;
  b.shape.radius = size.x() / 2;
  return b;
}

}  // namespace

std::vector<StaticBody> static_bodies(const Scenario& sc) {
  std::vector<StaticBody> out;
  for (const ObstacleSpec& o : sc.obstacles) {
    StaticBody b;
    b.name = o.name;
    b.position_W = o.position_W;
    b.yaw = o.yaw_deg * std::numbers::pi / 180;
    BodyShape& s = b.shape;
    s.kind = o.shape;
    switch (o.shape) {
      case Shape::box:
        s.size = o.size;
        s.radius = o.size.x() / 2;  // as a robot box's (Scenario::radius_of)
        break;
      case Shape::cylinder:
        s.radius = o.radius;
        s.height = o.height.value_or(kObstacleHeight);
        break;
      case Shape::sphere:
        s.radius = o.radius;
        break;
      case Shape::mesh:
        s.mesh_file = o.mesh;
        s.mesh = load_mesh_cached(o.mesh);
        s.radius = s.mesh->bounding_radius(sc.dimension);
        break;
    }
    out.push_back(std::move(b));
  }
  if (sc.arena.present) {
    // Each wall spans the region plus both walls across it, so the corners are closed.
    const Vec3 lo = sc.arena.min_W, hi = sc.arena.max_W;
    const double t = kArenaWall, h = kObstacleHeight;
    const double mx = (lo.x() + hi.x()) / 2, my = (lo.y() + hi.y()) / 2;
    const double wx = hi.x() - lo.x() + 2 * t, wy = hi.y() - lo.y() + 2 * t;
    out.push_back(box_wall(kArenaWalls[0], Vec3(lo.x() - t / 2, my, 0), Vec3(t, wy, h)));
    out.push_back(box_wall(kArenaWalls[1], Vec3(hi.x() + t / 2, my, 0), Vec3(t, wy, h)));
    out.push_back(box_wall(kArenaWalls[2], Vec3(mx, lo.y() - t / 2, 0), Vec3(wx, t, h)));
    out.push_back(box_wall(kArenaWalls[3], Vec3(mx, hi.y() + t / 2, 0), Vec3(wx, t, h)));
  }
  return out;
}

std::vector<std::string> static_body_names(const Scenario& sc) {
  std::vector<std::string> out;
  for (const ObstacleSpec& o : sc.obstacles) out.push_back(o.name);
  if (sc.arena.present) out.insert(out.end(), std::begin(kArenaWalls), std::end(kArenaWalls));
  return out;
}

namespace scenario_sections {

namespace {

using spec_text::fmt_num;
using spec_text::quoted;

[[noreturn]] void fail(const Scenario& sc, const std::string& path, const std::string& problem) {
  throw InputError(sc.location_of(path), path, problem);
}

void positive(const Scenario& sc, const std::string& path, double v, double hi) {
  if (!(v > 0)) fail(sc, path, "must be > 0, got " + fmt_num(v));
  if (!(v <= hi)) fail(sc, path, "must be <= " + fmt_num(hi) + " (simulator limit), got " + fmt_num(v));
}

void coordinates(const Scenario& sc, const std::string& path, const Vec3& v) {
  for (int k = 0; k < sc.dimension; ++k) {
    if (!(std::abs(v[k]) <= limits::kMaxCoordinate)) {  // NaN too
      fail(sc, path + "[" + std::to_string(k) + "]",
           "must be within +-" + fmt_num(limits::kMaxCoordinate) + " (simulator limit), got " + fmt_num(v[k]));
    }
  }
}

}  // namespace

void validate_obstacles(const Scenario& sc) {
  std::unordered_set<std::string> names;
  for (const RobotSpec& r : sc.robots) names.insert(r.name);
  if (sc.arena.present) names.insert(std::begin(kArenaWalls), std::end(kArenaWalls));
  for (std::size_t k = 0; k < sc.obstacles.size(); ++k) {
    const ObstacleSpec& o = sc.obstacles[k];
    const bool named = spec_text::valid_identifier(o.name);
    const std::string base = named ? "obstacles." + o.name : "obstacles[" + std::to_string(k) + "]";
    if (!named) {
      fail(sc, base + ".name", "an obstacle name is 1 to " + std::to_string(limits::kMaxNameChars) +
                                   " letters, digits, '_', '-' or '.', got " + quoted(o.name));
    }
    if (!names.insert(o.name).second) {
      fail(sc, base + ".name", quoted(o.name) + " is already the name of a robot, an obstacle or an arena wall");
    }
    coordinates(sc, base + ".position", o.position_W);
    if (!(std::abs(o.yaw_deg) <= limits::kMaxMagnitude)) {
      fail(sc, base + ".yaw_deg", "must be within +-1e9, got " + fmt_num(o.yaw_deg));
    }
    switch (o.shape) {
      case Shape::box:
        for (int a = 0; a < 3; ++a) positive(sc, base + ".size[" + std::to_string(a) + "]", o.size[a], limits::kMaxBoxEdge);
        break;
      case Shape::cylinder:
        positive(sc, base + ".radius", o.radius, limits::kMaxRadius);
        // d = 3: a cylinder stands in space, so its extent along z is the user's to give.
        if (sc.dimension == 3 && !o.height) fail(sc, base + ".shape", "a cylinder obstacle in d = 3 needs a height");
        if (o.height) positive(sc, base + ".height", *o.height, limits::kMaxHeight);
        break;
      case Shape::sphere:
        positive(sc, base + ".radius", o.radius, limits::kMaxRadius);
        break;
      case Shape::mesh:
        try {
          (void)load_mesh_cached(o.mesh);
        } catch (const MeshError& e) {
          fail(sc, base + ".mesh", quoted(o.mesh) + ": " + e.what());
        }
        break;
    }
  }
  if (sc.arena.present) {
    // d = 3: four walls do not enclose a volume; six boxes in obstacles: do.
    if (sc.dimension == 3) fail(sc, "arena", "an arena is for d = 2; in d = 3 list its walls as box obstacles");
    coordinates(sc, "arena.min", sc.arena.min_W);
    coordinates(sc, "arena.max", sc.arena.max_W);
    for (int a = 0; a < sc.dimension; ++a) {
      if (!(sc.arena.min_W[a] < sc.arena.max_W[a])) {
        fail(sc, "arena.max[" + std::to_string(a) + "]",
             "must be > arena.min[" + std::to_string(a) + "] = " + fmt_num(sc.arena.min_W[a]) + ", got " +
                 fmt_num(sc.arena.max_W[a]));
      }
    }
  }
}

}  // namespace scenario_sections

}  // namespace bfsim
