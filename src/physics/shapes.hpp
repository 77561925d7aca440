// Robot bodies' shapes in Bullet. Private to src/physics/.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <memory>

#include "bfsim/scenario/scenario.hpp"

namespace bfsim::detail {

// Robot i's collision shape: a sphere, an upright cylinder (axis z), an axis-aligned box, or a
// mesh's convex hull (hull_shape).
std::unique_ptr<btCollisionShape> bullet_shape(const Scenario& sc, int i);

// A mesh body in Bullet: the convex hull of its vertices (btConvexHullComputer), shrunk by the
// collision margin and then given that margin back, so the body Bullet collides is the hull itself
// (its edges rounded by the margin) rather than the hull inflated by it.
std::unique_ptr<btCollisionShape> hull_shape(const TriangleMesh& mesh, double bound);

}  // namespace bfsim::detail
