// Robot classes: robots with the same body (shape and its dimensions, or mesh file) and the same
// display colour form a class, so a renderer draws each class once (one mesh, one colour) and a
// plot gives each class one legend entry. Colours default by role, as the renderer and
// tools/plot.py draw them: leaders blue #1f77b4, followers orange #ff7f0e.
#pragma once

#include <string>
#include <vector>

#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

inline const Vec3 kLeaderColor = Vec3(31, 119, 180) / 255.0;    // #1f77b4
inline const Vec3 kFollowerColor = Vec3(255, 127, 14) / 255.0;  // #ff7f0e

// Robot i's display colour, RGB in [0, 1]: its `color`, else the colour of its role.
Vec3 color_of(const Scenario& sc, int i);

struct RobotClass {
  Shape shape = Shape::sphere;
  // [m] the shape's dimensions: sphere (r, 0, 0); cylinder (r, height, 0); box edge lengths;
  // mesh: zero (the mesh file says).
  Vec3 dims = Vec3::Zero();
  std::string mesh;              // shape mesh: the mesh file (as in RobotSpec::mesh), else empty
  Vec3 color = Vec3::Zero();     // RGB in [0, 1]
  std::vector<int> members;      // robot indices, increasing
  std::string label;             // e.g. "sphere r=0.25 #ff7f0e", "mesh quadrotor.obj #1f77b4"
};

struct RobotClasses {
  std::vector<RobotClass> classes;  // in order of their first member
  std::vector<int> class_of;        // per robot: its index in `classes`
};

// The classes of a scenario's robots (shapes with their defaults resolved). Two robots are in
// one class exactly when shape, dimensions, mesh file and colour are equal.
RobotClasses robot_classes(const Scenario& sc);

}  // namespace bfsim
