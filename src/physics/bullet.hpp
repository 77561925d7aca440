// bfsim vectors to Bullet's and back. Private to src/physics/.
#pragma once

#include <LinearMath/btVector3.h>

#include "bfsim/core/vec.hpp"

namespace bfsim::detail {

inline btVector3 bt(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
inline Vec3 eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace bfsim::detail
