#include "bfsim/bearing.hpp"

#include <algorithm>

namespace bfsim {

std::optional<Bearing> Bearing::between(const Vec3& p_i_W, const Vec3& p_j_W) {
  const Vec3 e_ij = p_j_W - p_i_W;  // [m] edge vector, eq. (1)
  const double len = e_ij.norm();
  // Below this the direction is rounding noise: relative to the coordinates' magnitude.
  const double scale = std::max({1.0, p_i_W.norm(), p_j_W.norm()});
  if (!(len > 1e-12 * scale)) return std::nullopt;
  return Bearing(e_ij / len);
}

}  // namespace bfsim
