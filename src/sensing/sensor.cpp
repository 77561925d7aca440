#include "bfsim/sensing/sensor.hpp"

#include <Eigen/Geometry>

#include <functional>
#include <stdexcept>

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

void run_beside(SideThread& side, const std::function<void()>& beside, const std::function<void()>& here) {
  side.fork(beside);
  try {
    here();
  } catch (...) {
    try {
      side.join();
    } catch (...) {  // this thread's exception is the one to report
    }
    throw;
  }
  side.join();
}

void IdealBearingSensor::sense(const Formation& f, const SenseInput& in, SensorState& state,
                               RandomStreams&, SenseOutput& out) const {
  out.undefined.clear();
  out.measured.resize(f.followers.size());
  const std::size_t slots = f.followers.size();
  if (!in.side || slots < kIdealSplitFollowers) return sense_slots(f, in, state, out, 0, slots, out.undefined);
  // Two threads, each its half of the followers (each slot's readings are its own); the side
  // thread's undefined bearings come after this thread's, as in one pass.
  const std::size_t mid = slots / 2;
  std::vector<std::pair<int, int>> later;
  run_beside(
      *in.side, [&] { sense_slots(f, in, state, out, mid, slots, later); },
      [&] { sense_slots(f, in, state, out, 0, mid, out.undefined); });
  out.undefined.insert(out.undefined.end(), later.begin(), later.end());
}

void IdealBearingSensor::sense_slots(const Formation& f, const SenseInput& in, SensorState& state,
                                     SenseOutput& out, std::size_t begin, std::size_t end,
                                     std::vector<std::pair<int, int>>& undefined) const {
  const std::vector<Vec3>& p_W = *in.p_W;
  for (std::size_t s = begin; s < end; ++s) {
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
        undefined.push_back({i, nb[k].j});  // report the previous reading
        meas[k].g = Bearing::from_unit(held[k]);
      }
    }
  }
}

Bearing body_to_world(const Bearing& g_B, const Mat3& R_WB) {
  // Renormalised against rounding; from_unit() fails only for an R_WB that sends g_B to zero.
  const std::optional<Bearing> g = Bearing::from_unit((R_WB * g_B.g()).normalized());
  if (!g) throw std::invalid_argument("body_to_world: the attitude sends the bearing to zero");
  return *g;
}

Mat3 planar_attitude(double psi) { return Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix(); }

void express_in_world(SenseOutput& out) {
  if (out.frame == Frame::world) return;
  if (out.attitude_WB.size() != out.measured.size()) {
    throw std::logic_error("body-frame readings without an attitude per follower");
  }
  for (std::size_t s = 0; s < out.measured.size(); ++s) {
    for (Measurement& m : out.measured[s]) {
      if (m.g) m.g = body_to_world(*m.g, out.attitude_WB[s]);
    }
  }
  out.frame = Frame::world;
}

std::span<const SensorEntry> sensor_models() {
  static const SensorEntry table[] = {
      {"camera", [](const Scenario& sc) { return sc.sensing.present; },
       [](const Scenario& sc, const Formation& f) -> std::unique_ptr<SensorModel> {
         return std::make_unique<CameraSensor>(sc, f);
       }},
      {"ideal", [](const Scenario&) { return true; },
       [](const Scenario&, const Formation&) -> std::unique_ptr<SensorModel> {
         return std::make_unique<IdealBearingSensor>();
       }},
  };
  return table;
}

const SensorEntry& sensor_entry_for(const Scenario& sc) {
  for (const SensorEntry& e : sensor_models()) {
    if (e.selects(sc)) return e;
  }
  throw std::logic_error("no sensor model selects the scenario");  // the last entry takes any
}

std::unique_ptr<SensorModel> make_sensor(const Scenario& sc, const Formation& f) {
  return sensor_entry_for(sc).make(sc, f);
}

}  // namespace bfsim
