#include "shapes.hpp"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <vector>

#include "bullet.hpp"

namespace bfsim::detail {

std::unique_ptr<btCollisionShape> bullet_shape(const BodyShape& s, int dimension) {
  switch (s.kind) {
    case Shape::sphere:
      return std::make_unique<btSphereShape>(s.radius);
    case Shape::cylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.height / 2));
    case Shape::box:
      return std::make_unique<btBoxShape>(bt(s.size / 2));
    case Shape::mesh:
      return hull_shape(*s.mesh, s.bounding_radius(dimension));
  }
  return nullptr;  // not reached: every Shape is a case
}

std::unique_ptr<btCollisionShape> hull_shape(const TriangleMesh& mesh, double bound) {
  std::vector<double> xyz;
  xyz.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
  const double margin =
      std::min(0.04, 0.05 * bound);  // [m] Bullet's default, or less for small bodies
  btConvexHullComputer hull;
  double shrunk = hull.compute(xyz.data(), 3 * static_cast<int>(sizeof(double)),
                               static_cast<int>(mesh.vertices.size()), margin, 0.25);
  if (shrunk < 0 || hull.vertices.size() < 4) {
    shrunk = hull.compute(xyz.data(), 3 * static_cast<int>(sizeof(double)),
                          static_cast<int>(mesh.vertices.size()), 0, 0);
  }
  auto shape = std::make_unique<btConvexHullShape>();
  for (int k = 0; k < hull.vertices.size(); ++k) shape->addPoint(hull.vertices[k], false);
  shape->recalcLocalAabb();
  shape->setMargin(shrunk > 0 ? shrunk : 1e-3 * bound);
  return shape;
}

}  // namespace bfsim::detail
