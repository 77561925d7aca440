#include "bfsim/model/bearing.hpp"

#include <algorithm>
#include <cmath>

namespace bfsim {

std::optional<Bearing> Bearing::between(const Vec3& p_i_W, const Vec3& p_j_W) {
  const Vec3 e_ij = p_j_W - p_i_W;  // [m] edge vector, eq. (1)
  const double len2 = e_ij.squaredNorm();
  // Below 1e-12 of the coordinates' magnitude the direction is rounding noise (squared here:
  // this runs for every edge at every tick).
  const double scale2 = std::max({1.0, p_i_W.squaredNorm(), p_j_W.squaredNorm()});
  if (!(len2 > 1e-24 * scale2)) return std::nullopt;
  return Bearing(e_ij / std::sqrt(len2));
}

std::optional<Bearing> Bearing::from_unit(const Vec3& unit_W) {
  if (!(std::abs(unit_W.norm() - 1.0) <= 1e-9)) return std::nullopt;
  return Bearing(unit_W);
}

}  // namespace bfsim
