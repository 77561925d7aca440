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
    const std::vector<Neighbor>& nbs = f.neighbors[i];
    std::vector<Measurement>& row = out.measured[s];
    if (row.size() != nbs.size()) {  // first tick: the neighbours and their g*, once
      row.clear();
      for (const Neighbor& nb : nbs) row.push_back({nb.j, std::nullopt, f.g_star_from(i, nb)});
    }
    // Every edge at every tick (1 000 robots: ~7 000 edges a tick): raw pointers and the
    // position of i in registers, so nothing is reloaded around the stores.
    const std::size_t deg = nbs.size();
    const Neighbor* nb = nbs.data();
    Measurement* meas = row.data();
    Vec3* held = state.held[s].data();
    const Vec3 p_i = p_W[i];
    for (std::size_t k = 0; k < deg; ++k) {
      if (const std::optional<Bearing> g = Bearing::between(p_i, p_W[nb[k].j])) {
        held[k] = g->g();
        meas[k].g = *g;
      } else {
        out.undefined.push_back({i, nb[k].j});  // report the previous reading
        meas[k].g = Bearing::from_unit(held[k]);
      }
    }
  }
}

}  // namespace bfsim
