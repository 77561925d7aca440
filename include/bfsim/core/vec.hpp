// The bottom floor's vectors: positions, velocities and directions in the world frame W
// (z = 0 when d = 2). Every folder may include bfsim/core/; it includes nothing of the project's.
#pragma once

#include <Eigen/Core>

namespace bfsim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

}  // namespace bfsim
