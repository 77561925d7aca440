#include "bfsim/spec/geometry.hpp"

#include <algorithm>

#include "bfsim/spec/limits.hpp"

namespace bfsim {

bool coincident(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  const double len2 = (q - p).squaredNorm();
  const double scale2 = std::max({1.0, p.squaredNorm(), q.squaredNorm()});
  return !(len2 > limits::kCoincidentRel2 * scale2);
}

}  // namespace bfsim
