// obstacles: and arena: — reading (form only: fields known, given once, of the right kind, the
// fields each shape needs) and writing into scenario.yaml. Ranges are validate_obstacles()'s.
#include "obstacles_io.hpp"

#include <yaml-cpp/yaml.h>

#include "bfsim/scenario/limits.hpp"
#include "text.hpp"

namespace bfsim::scenario_sections {

namespace {

using yaml_doc::Node;

// Obstacle k's field paths: by its name when it has a usable one (as robots.NAME), else by index.
std::string obstacle_path(const Node& n, std::size_t k) {
  const Node nm = n.is_map() ? n["name"] : Node();
  if (nm && nm.is_scalar() && spec_text::valid_identifier(nm.str())) return "obstacles." + nm.str();
  return "obstacles[" + std::to_string(k) + "]";
}

ObstacleSpec read_obstacle(const SectionReader& in, const Node& n, std::size_t k, int d) {
  const std::string base = obstacle_path(n, k);
  in.fields(n, base, {"name", "shape", "position", "yaw_deg", "size", "radius", "height", "mesh"});
  auto required = [&](const char* key) {
    const Node v = n[key];
    if (!v) in.fail(n, base + "." + key, "required field is missing");
    return v;
  };
  ObstacleSpec o;
  o.name = in.text(required("name"), base + ".name");
  const Node sh = required("shape");
  const std::string kind = in.text(sh, base + ".shape");
  if (const auto s = shape_named(kind)) {
    o.shape = *s;
  } else {
    in.fail(sh, base + ".shape", "unknown shape " + spec_text::quoted(kind) + "; expected box, cylinder, sphere or mesh");
  }
  o.position_W = in.vector(required("position"), base + ".position", d, 0.0);
  if (const Node y = n["yaw_deg"]) o.yaw_deg = in.number(y, base + ".yaw_deg");
  // Each shape's own size fields, and no other shape's (a radius on a box is a mistake).
  auto refuse = [&](const char* key, const char* why) {
    if (const Node v = n[key]) in.fail(v, base + "." + key, why);
  };
  switch (o.shape) {
    case Shape::box:
      o.size = in.vector(required("size"), base + ".size", 3, 0.0);  // x, y, z in either d
      refuse("radius", "a box has size: [x, y, z], not a radius");
      refuse("height", "a box has size: [x, y, z], not a height");
      break;
    case Shape::cylinder:
      o.radius = in.number(required("radius"), base + ".radius");
      if (const Node h = n["height"]) o.height = in.number(h, base + ".height");
      refuse("size", "a cylinder has radius and height, not a size");
      break;
    case Shape::sphere:
      o.radius = in.number(required("radius"), base + ".radius");
      refuse("size", "a sphere has a radius, not a size");
      refuse("height", "a sphere has a radius, not a height");
      break;
    case Shape::mesh:
      o.mesh = in.file_path(in.text(required("mesh"), base + ".mesh"));
      refuse("size", "a mesh has its own size");
      refuse("radius", "a mesh has its own size, not a radius");
      refuse("height", "a mesh has its own size, not a height");
      break;
  }
  if (o.shape != Shape::mesh) refuse("mesh", "a mesh file is for shape: mesh");
  return o;
}

}  // namespace

std::optional<Shape> shape_named(std::string_view name) {
  for (const Shape s : {Shape::sphere, Shape::cylinder, Shape::box, Shape::mesh}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

void read_obstacles(const SectionReader& in, const Node& root, Scenario& sc) {
  if (const Node list = root["obstacles"]) {
    if (!list.is_sequence()) in.fail(list, "obstacles", "expected a list of obstacles");
    if (list.size() > limits::kMaxObstacles) {
      in.fail(list, "obstacles", std::to_string(list.size()) + " obstacles, more than the limit of " +
                                     std::to_string(limits::kMaxObstacles));
    }
    for (std::size_t k = 0; k < list.size(); ++k) {
      sc.obstacles.push_back(read_obstacle(in, list[k], k, sc.dimension));
    }
  }
  if (const Node a = root["arena"]) {
    in.fields(a, "arena", {"min", "max"});
    auto corner = [&](const char* key) {
      const Node v = a[key];
      if (!v) in.fail(a, std::string("arena.") + key, "required field is missing");
      return in.vector(v, std::string("arena.") + key, sc.dimension, 0.0);
    };
    sc.arena.present = true;
    sc.arena.min_W = corner("min");
    sc.arena.max_W = corner("max");
  }
}

void emit_obstacles(YAML::Emitter& y, const Scenario& sc) {
  const int d = sc.dimension;
  auto vec = [&](const Vec3& v, int entries) {
    y << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < entries; ++k) y << v[k];
    y << YAML::EndSeq;
  };
  if (!sc.obstacles.empty()) {
    y << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
    for (const ObstacleSpec& o : sc.obstacles) {
      y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << o.name << YAML::Key << "shape"
        << YAML::Value << to_string(o.shape) << YAML::Key << "position" << YAML::Value;
      vec(o.position_W, d);
      y << YAML::Key << "yaw_deg" << YAML::Value << o.yaw_deg;
      switch (o.shape) {
        case Shape::box:
          y << YAML::Key << "size" << YAML::Value;
          vec(o.size, 3);
          break;
        case Shape::cylinder:
          y << YAML::Key << "radius" << YAML::Value << o.radius;
          if (o.height) y << YAML::Key << "height" << YAML::Value << *o.height;
          break;
        case Shape::sphere:
          y << YAML::Key << "radius" << YAML::Value << o.radius;
          break;
        case Shape::mesh:
          y << YAML::Key << "mesh" << YAML::Value << o.mesh;
          break;
      }
      y << YAML::EndMap;
    }
    y << YAML::EndSeq;
  }
  if (sc.arena.present) {
    y << YAML::Key << "arena" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value;
    vec(sc.arena.min_W, d);
    y << YAML::Key << "max" << YAML::Value;
    vec(sc.arena.max_W, d);
    y << YAML::EndMap;
  }
}

}  // namespace bfsim::scenario_sections
