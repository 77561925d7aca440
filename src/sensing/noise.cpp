#include "bfsim/sensing/noise.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bfsim {

double sample_von_mises(double kappa, RandomStreams& rng, Stream s) {
  constexpr double pi = std::numbers::pi;
  if (!(kappa > 1e-8)) return pi * (2 * rng.uniform(s) - 1);  // uniform on the circle
  const double tau = 1 + std::sqrt(1 + 4 * kappa * kappa);
  const double rho = (tau - std::sqrt(2 * tau)) / (2 * kappa);
  const double r = (1 + rho * rho) / (2 * rho);
  for (;;) {
    const double u1 = rng.uniform(s), u2 = 1 - rng.uniform(s), u3 = rng.uniform(s);
    const double z = std::cos(pi * u1);
    const double f = (1 + r * z) / (r + z);
    const double c = kappa * (r - f);
    if (c * (2 - c) - u2 > 0 || std::log(c / u2) + 1 - c >= 0) {
      const double theta = std::acos(std::clamp(f, -1.0, 1.0));
      return u3 < 0.5 ? -theta : theta;
    }
  }
}

Vec3 sample_vmf3(const Vec3& mu, double kappa, RandomStreams& rng, Stream s) {
  const double u = 1 - rng.uniform(s);  // (0, 1]
  // w = cos of the angle to mu, by inverting its CDF; log1p form keeps precision for large kappa.
  double w = 1.0;
  if (kappa > 1e-8) {
    w = 1 + std::log(u + (1 - u) * std::exp(-2 * kappa)) / kappa;
  } else {
    w = 2 * u - 1;
  }
  w = std::clamp(w, -1.0, 1.0);
  const double phi = 2 * std::numbers::pi * rng.uniform(s);
  // An orthonormal basis (e1, e2) of the plane normal to mu.
  const Vec3 a = std::abs(mu.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = mu.cross(a).normalized();
  const Vec3 e2 = mu.cross(e1);
  const double sw = std::sqrt(std::max(0.0, 1 - w * w));
  return (w * mu + sw * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
}

}  // namespace bfsim
