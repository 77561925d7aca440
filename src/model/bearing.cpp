#include "bfsim/model/bearing.hpp"

#include <algorithm>
#include <cmath>

#include "bfsim/spec/geometry.hpp"

namespace bfsim {

std::optional<Bearing> Bearing::between(const Vec3& p_i_W, const Vec3& p_j_W) {
  // Below 1e-12 of the coordinates' magnitude the direction is rounding noise: one definition
  // of "coincident", shared with the validator (spec/geometry.hpp).
  if (coincident(p_i_W, p_j_W)) return std::nullopt;
  const Vec3 e_ij = p_j_W - p_i_W;  // [m] edge vector, eq. (1)
  return Bearing(e_ij / std::sqrt(e_ij.squaredNorm()));
}

std::optional<Bearing> Bearing::from_unit(const Vec3& unit_W) {
  if (!(std::abs(unit_W.norm() - 1.0) <= 1e-9)) return std::nullopt;
  return Bearing(unit_W);
}

}  // namespace bfsim
