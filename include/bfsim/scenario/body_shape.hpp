// Body shape descriptors: one resolved description of a body's shape (robots: from the
// scenario; static world geometry: built by hand until issue #25 gives it a scenario field).
#pragma once

#include <memory>
#include <string>

#include "bfsim/core/vec.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// One body's shape, resolved once (body_shape() below for a robot; built by hand for static
// world geometry): what every back-end builds its own geometry from — the Bullet world
// (physics/shapes.cpp), the FCL clearance monitor (sim/clearance.cpp), the robot classes
// (scenario/classes.cpp). Each of them has one switch over `kind` without a default, so a new
// Shape does not compile until every back-end handles it. (The renderer still reads
// shape_of/box_size_of/...; it is to consume this descriptor once its split is done.)
// In the body frame: centred on the body's position, axes the world's (turned by its yaw, if any).
struct BodyShape {
  Shape kind = Shape::sphere;
  // [m] sphere and cylinder radius (box: half its x edge; mesh: its bounding radius), as
  // Scenario::radius_of.
  double radius = 0;
  double height = 0;         // [m] cylinder: along z; 0 for other shapes
  Vec3 size = Vec3::Zero();  // [m] box: edge lengths; 0 for other shapes
  std::string mesh_file;     // mesh: the file as written (bodies with the same file share geometry)
  std::shared_ptr<const TriangleMesh> mesh;  // mesh: its triangles
  // [m] radius of the smallest centred sphere (d = 3) or disc (d = 2, in the plane) holding it.
  double bounding_radius(int dimension) const;
};

// Static world geometry (an obstacle, a wall): a shape at a pose that never changes. No
// scenario field reads one yet (issue #25); the World and the clearance monitor take a list.
struct StaticBody {
  BodyShape shape;
  Vec3 position_W = Vec3::Zero();  // [m] the shape's centre
  double yaw = 0;                  // [rad] about z
};

// Robot i's shape with the defaults resolved (shape: mesh reads the mesh: throws MeshError as
// Scenario::mesh_of).
BodyShape body_shape(const Scenario& sc, int i);

}  // namespace bfsim
