#include "bfsim/bearing.hpp"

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

}  // namespace bfsim

#include "bfsim/formation.hpp"

namespace bfsim {

BearingSensor::BearingSensor(const Formation& f) : f_(f) {
  readings_.resize(f.followers.size());
  for (std::size_t s = 0; s < f.followers.size(); ++s) {
    const int i = f.followers[s];
    for (const Neighbor& nb : f.neighbors[i]) {
      // Initial reading: the start bearing (defined: starts are validated apart).
      const auto g = Bearing::between(f.p0_W[i], f.p0_W[nb.j]);
      readings_[s].push_back(g ? *g : f.g_star_from(i, nb));
    }
  }
}

int BearingSensor::sense(const std::vector<Vec3>& p_W) {
  undefined_.clear();
  for (std::size_t s = 0; s < f_.followers.size(); ++s) {
    const int i = f_.followers[s];
    const auto& nbs = f_.neighbors[i];
    for (std::size_t k = 0; k < nbs.size(); ++k) {
      if (auto g = Bearing::between(p_W[i], p_W[nbs[k].j])) {
        readings_[s][k] = *g;
      } else {
        undefined_.push_back({i, nbs[k].j});  // hold the previous reading
      }
    }
  }
  return static_cast<int>(undefined_.size());
}

}  // namespace bfsim
