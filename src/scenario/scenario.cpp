// The Scenario's small helpers: names of the schema's enums, per-robot accessors (a robot's own
// value or the scenario default) and a robot's body shape. Reading lives in read_*.cpp, writing
// in write_scenario.cpp, the source map in source_map.cpp, --set in overrides.cpp.
#include "bfsim/scenario/scenario.hpp"
#include "bfsim/scenario/body_shape.hpp"

#include <cmath>

namespace bfsim {

const char* to_string(Role r) { return r == Role::leader ? "leader" : "follower"; }
const char* to_string(BodyKind k) {
  switch (k) {
    case BodyKind::static_body: return "static";
    case BodyKind::kinematic: return "kinematic";
    case BodyKind::dynamic: return "dynamic";
  }
  return "dynamic";
}
const char* to_string(DynamicsKind k) {
  switch (k) {
    case DynamicsKind::omni: return "omni";
    case DynamicsKind::unicycle: return "unicycle";
  }
  return "omni";
}
const char* to_string(Shape sh) {
  switch (sh) {
    case Shape::sphere: return "sphere";
    case Shape::cylinder: return "cylinder";
    case Shape::box: return "box";
    case Shape::mesh: return "mesh";
  }
  return "sphere";
}

const char* to_string(Switching sw) { return sw == Switching::nearest ? "nearest" : "none"; }
const char* to_string(DisturbanceKind k) {
  switch (k) {
    case DisturbanceKind::constant: return "constant";
    case DisturbanceKind::step: return "step";
    case DisturbanceKind::impulse: return "impulse";
    case DisturbanceKind::sine: return "sine";
    case DisturbanceKind::white: return "white";
  }
  return "constant";
}

bool Expectation::empty() const {
  for (const auto& n : kNumbers) {
    if (this->*n.field) return false;
  }
  for (const auto& c : kCounts) {
    if (this->*c.field) return false;
  }
  return true;
}

long Scenario::ticks_per_step_ratio() const {
  return std::lround(controller.tick / physics.step);
}

BodyKind Scenario::body_of(int i) const {
  const RobotSpec& r = robots[i];
  if (r.body) return *r.body;
  if (r.role == Role::leader && (r.motion.present() || maneuver.present)) return BodyKind::kinematic;
  return r.role == Role::leader ? BodyKind::static_body : BodyKind::dynamic;
}

bool Scenario::leaders_move() const {
  if (maneuver.present) return true;
  return std::any_of(robots.begin(), robots.end(), [](const RobotSpec& r) { return r.motion.present(); });
}

Shape Scenario::shape_of(int i) const {
  const RobotSpec& r = robots[i];
  if (r.shape) return *r.shape;
  return dimension == 2 ? Shape::cylinder : Shape::sphere;
}

double Scenario::radius_of(int i) const {
  const RobotSpec& r = robots[i];
  if (shape_of(i) == Shape::box) return box_size_of(i).x() / 2;
  if (shape_of(i) == Shape::mesh) return bounding_radius(i);
  return r.radius ? *r.radius : collision.radius;
}

Vec3 Scenario::box_size_of(int i) const {
  const RobotSpec& r = robots[i];
  return r.size ? *r.size : Vec3::Constant(2 * collision.radius);
}

double Scenario::cylinder_height_of(int i) const {
  return physics.height > 0 ? physics.height : 2 * radius_of(i);
}

double Scenario::bounding_radius(int i) const {
  return bfsim::body_shape(*this, i).bounding_radius(dimension);
}

BodyShape body_shape(const Scenario& sc, int i) {
  BodyShape s;
  s.kind = sc.shape_of(i);
  switch (s.kind) {
    case Shape::sphere: s.radius = sc.radius_of(i); break;
    case Shape::cylinder:
      s.radius = sc.radius_of(i);
      s.height = sc.cylinder_height_of(i);
      break;
    case Shape::box:
      s.size = sc.box_size_of(i);
      s.radius = sc.radius_of(i);
      break;
    case Shape::mesh:
      s.mesh = sc.mesh_of(i);
      s.mesh_file = *sc.robots[i].mesh;
      s.radius = s.mesh->bounding_radius(sc.dimension);
      break;
  }
  return s;
}

double BodyShape::bounding_radius(int dimension) const {
  switch (kind) {
    case Shape::sphere:
    case Shape::cylinder: return radius;
    case Shape::box: {
      const Vec3 half = size / 2;
      return dimension == 2 ? half.head<2>().norm() : half.norm();
    }
    case Shape::mesh: return mesh ? mesh->bounding_radius(dimension) : radius;
  }
  return radius;
}

bool Scenario::turns(int i) const {
  return dimension == 2 && robots[i].dynamics == DynamicsKind::unicycle && body_of(i) == BodyKind::dynamic;
}

bool Scenario::has_unicycles() const {
  for (int i = 0; i < n(); ++i) {
    if (turns(i)) return true;
  }
  return false;
}

bool Scenario::uniform_bodies() const {
  if (n() > 0 && shape_of(0) == Shape::mesh) return false;
  for (int i = 1; i < n(); ++i) {
    if (shape_of(i) != shape_of(0) || radius_of(i) != radius_of(0)) return false;
    if (shape_of(i) == Shape::box && box_size_of(i) != box_size_of(0)) return false;
  }
  return true;
}

std::shared_ptr<const TriangleMesh> Scenario::mesh_of(int i) const {
  const RobotSpec& r = robots[i];
  if (!r.mesh) throw MeshError("robot '" + r.name + "' has shape: mesh but no mesh file");
  return load_mesh_cached(*r.mesh);
}

double Scenario::max_force_of(int i) const { return robots[i].max_force.value_or(physics.max_force); }
double Scenario::motor_tau_of(int i) const { return robots[i].motor_tau.value_or(physics.motor_tau); }

}  // namespace bfsim
