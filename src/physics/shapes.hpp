// Robot bodies' shapes in Bullet. Private to src/physics/.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <memory>

#include "bfsim/scenario/body_shape.hpp"

namespace bfsim::detail {

// A body's collision shape: a sphere, an upright cylinder (axis z), a box (axes the body's), or a
// mesh's convex hull (hull_shape). `dimension`: the scenario's (a mesh's bounding radius).
std::unique_ptr<btCollisionShape> bullet_shape(const BodyShape& s, int dimension);

// A mesh body in Bullet: the convex hull of its vertices (btConvexHullComputer), shrunk by the
// collision margin and then given that margin back, so the body Bullet collides is the hull itself
// (its edges rounded by the margin) rather than the hull inflated by it.
std::unique_ptr<btCollisionShape> hull_shape(const TriangleMesh& mesh, double bound);

}  // namespace bfsim::detail
