// Body shape descriptors: one resolved description of a body's shape (robots: from the
// scenario; static world geometry: built by hand until issue #25 gives it a scenario field).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bfsim/core/vec.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// One body's shape, resolved once (body_shape() below for a robot; built by hand for static
// world geometry): what every back-end builds its own geometry from — the Bullet world
// (physics/shapes.cpp), the FCL clearance monitor (sim/clearance.cpp), the robot classes
// (scenario/classes.cpp), the renderer's body classes (src/render/scene.cpp). Each of them has
// one switch over `kind` without a default, so a new Shape does not compile until every back-end
// handles it.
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

// Static world geometry (an obstacle, a wall): a shape at a pose that never changes. The World
// and the clearance monitor take a list (static_bodies() below: the scenario's).
struct StaticBody {
  std::string name;  // as events.csv names it
  BodyShape shape;
  Vec3 position_W = Vec3::Zero();  // [m] the shape's centre
  double yaw = 0;                  // [rad] about z
};

// Robot i's shape with the defaults resolved (shape: mesh reads the mesh: throws MeshError as
// Scenario::mesh_of).
BodyShape body_shape(const Scenario& sc, int i);

// The scenario's static bodies: obstacles[] in order, then the arena's four walls (named
// arena_xmin, arena_xmax, arena_ymin, arena_ymax; kArenaWall thick, kObstacleHeight tall, their
// inner faces on the region's edges). Empty without either field. A mesh obstacle reads its
// mesh (throws MeshError as Scenario::mesh_of).
std::vector<StaticBody> static_bodies(const Scenario& sc);
// The scenario has static bodies (obstacles or an arena): its runs measure and record them.
inline bool has_static_bodies(const Scenario& sc) { return !sc.obstacles.empty() || sc.arena.present; }
// static_bodies(sc)[k].name for every k, without reading meshes (events.csv, summary.json).
std::vector<std::string> static_body_names(const Scenario& sc);
inline constexpr double kArenaWall = 0.5;       // [m] arena wall thickness
inline constexpr double kObstacleHeight = 1.0;  // [m] d = 2: a cylinder's default height, a wall's

}  // namespace bfsim
