#include "bfsim/core/bearing.hpp"

#include <algorithm>
#include <cmath>

#include "bfsim/core/geometry.hpp"

namespace bfsim {

std::optional<Bearing> Bearing::between(const Vec3& p_i_W, const Vec3& p_j_W) {
  // Below 1e-12 of the coordinates' magnitude the direction is rounding noise: one definition
  // of "coincident", shared with the validator (core/geometry.hpp).
  if (coincident(p_i_W, p_j_W)) return std::nullopt;
  const Vec3 e_ij = p_j_W - p_i_W;  // [m] edge vector, eq. (1)
  return Bearing(e_ij / std::sqrt(e_ij.squaredNorm()));
}

std::optional<Bearing> Bearing::between(const Vec3& p_i_W, const Vec3& p_j_W, double dist) {
  // e / sqrt(e.squaredNorm()) as above: dist is that square root (Eigen's norm()).
  if (coincident(p_i_W, p_j_W)) return std::nullopt;
  return Bearing((p_j_W - p_i_W) / dist);
}

std::optional<Bearing> Bearing::from_unit(const Vec3& unit_W) {
  // |n - 1| = |n^2 - 1| / (n + 1): within 1e-9 of 1 squared, the norm is within 0.5e-9 (plus
  // half an ulp of rounding), so the root is taken only for the rare vector further off.
  const double n2 = unit_W.squaredNorm();
  if (std::abs(n2 - 1.0) <= 1e-9) return Bearing(unit_W);
  if (!(std::abs(std::sqrt(n2) - 1.0) <= 1e-9)) return std::nullopt;
  return Bearing(unit_W);
}

}  // namespace bfsim
