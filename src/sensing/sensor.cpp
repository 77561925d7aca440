#include "bfsim/sensing/sensor.hpp"

namespace bfsim {

SensorState IdealBearingSensor::initial_state(const Formation& f) const {
  SensorState st;
  st.held.resize(f.followers.size());
  for (std::size_t s = 0; s < f.followers.size(); ++s) {
    const int i = f.followers[s];
    for (const Neighbor& nb : f.neighbors[i]) {
      // Initial reading: the start bearing (defined: starts are validated apart).
      const auto g = Bearing::between(f.p0_W[i], f.p0_W[nb.j]);
      st.held[s].push_back(g ? g->g() : f.g_star_from(i, nb).g());
    }
  }
  return st;
}

void IdealBearingSensor::sense(const Formation& f, const SenseInput& in, SensorState& state,
                               RandomStreams&, SenseOutput& out) const {
  const std::vector<Vec3>& p_W = *in.p_W;
  out.undefined.clear();
  out.measured.resize(f.followers.size());
  for (std::size_t s = 0; s < f.followers.size(); ++s) {
    const int i = f.followers[s];
    const auto& nbs = f.neighbors[i];
    auto& row = out.measured[s];
    if (row.size() != nbs.size()) {  // first tick: the neighbours and their g*, once
      row.clear();
      for (const Neighbor& nb : nbs) row.push_back({nb.j, std::nullopt, f.g_star_from(i, nb)});
    }
    for (std::size_t k = 0; k < nbs.size(); ++k) {
      std::optional<Bearing> g = Bearing::between(p_W[i], p_W[nbs[k].j]);
      if (g) {
        state.held[s][k] = g->g();
      } else {
        out.undefined.push_back({i, nbs[k].j});  // report the previous reading
        g = Bearing::from_unit(state.held[s][k]);
      }
      row[k].g = g;
    }
  }
}

}  // namespace bfsim
