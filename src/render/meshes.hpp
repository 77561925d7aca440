// Shape classes as unit triangle meshes, drawn instanced (render/canvas.cpp transforms every
// instance of a class into one vertex batch, one draw call). A sphere has radius 1, a cylinder
// radius 1 and height 1 (axis z), a box edges 1; an instance scales by (r, r, r), (r, r, h) or
// the box's size. Top views (2-D) use flat outlines: a disc or a square, with their rims.
// A loaded triangle mesh (shape: mesh) becomes one more class: its triangles in `v`, a shade per
// vertex from its normals, and no outline.
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "bfsim/scenario/mesh.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim::render {

struct Mesh {
  std::vector<Eigen::Vector3f> v;        // triangles, 3 vertices each, unit size
  std::vector<float> shade;              // per vertex, multiplies the instance colour
  std::vector<Eigen::Vector3f> outline;  // line segments, 2 vertices each (top views)
};

// Level of detail 0..3 from a body's radius on screen [px].
int level_of_detail(double radius_px);

Mesh make_mesh(Shape shape, bool top_view, int lod);
// A loaded triangle mesh: its triangles with a shade from each face's normal.
Mesh make_mesh(const TriangleMesh& tm);

class MeshCache {
 public:
  const Mesh& get(Shape shape, bool top_view, int lod);
  // A robot mesh file (shape: mesh, scenario/mesh.hpp), in metres; loaded once.
  const Mesh& get_file(const std::string& path);

 private:
  std::map<std::tuple<int, bool, int>, Mesh> cache_;
  std::map<std::string, Mesh> files_;
};

}  // namespace bfsim::render
