// The one definition of "two points coincide" (their bearing is undefined), shared by the
// validator (no two targets or starts may coincide) and the bearing model (Bearing::between).
#pragma once

#include <Eigen/Core>
#include <algorithm>


namespace bfsim {

namespace limits {
// Two points closer than sqrt(kCoincidentRel2) of their magnitude coincide (see coincident()).
inline constexpr double kCoincidentRel2 = 1e-24;
}  // namespace limits

// True when p and q are too close for the direction q - p to be more than rounding noise:
// |q - p|^2 <= 1e-24 * max(1, |p|^2, |q|^2), i.e. closer than 1e-12 of the coordinates' magnitude.
// Also true if a coordinate is not finite (no direction then either).
// Inline: the bearing sensor asks it for every edge at every tick.
inline bool coincident(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  const double len2 = (q - p).squaredNorm();
  const double scale2 = std::max({1.0, p.squaredNorm(), q.squaredNorm()});
  return !(len2 > limits::kCoincidentRel2 * scale2);
}

}  // namespace bfsim
