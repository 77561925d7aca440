// Test helper: every value an observer can see at every tick of a run, and its Summary.
#pragma once

#include <vector>

#include "bfsim/sim/simulate.hpp"

namespace test {

struct Observed {
  std::vector<std::vector<bfsim::Vec3>> p, v, u, p_star;
  std::vector<bfsim::ClearanceReading> clearance;
  std::vector<double> error;
  std::vector<bfsim::Event> events;
  bfsim::Summary summary;
};

// The run of `m` on `threads` threads, from `from` (a State at t = 0) or from a fresh State(m).
inline Observed observe(const bfsim::Model& m, int threads, bfsim::State* from = nullptr) {
  Observed o;
  bfsim::RunControl ctl;
  ctl.threads = threads;
  ctl.on_tick = [&o](const bfsim::Model&, const bfsim::State& s) {
    o.p.push_back(s.p_W);
    o.v.push_back(s.v_W);
    o.u.push_back(s.u);
    o.p_star.push_back(s.p_star_W);
    o.clearance.push_back(s.clearance);
    o.error.push_back(s.error);
    o.events.insert(o.events.end(), s.events.begin(), s.events.end());
  };
  o.summary = from ? bfsim::simulate(m, *from, ctl) : bfsim::simulate(m, ctl);
  return o;
}

// Ticks at which a and b differ in any observed value (bit for bit).
inline std::size_t differing_ticks(const Observed& a, const Observed& b) {
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.p.size() && k < b.p.size(); ++k) {
    differing += a.p[k] != b.p[k] || a.v[k] != b.v[k] || a.u[k] != b.u[k] || a.p_star[k] != b.p_star[k] ||
                 a.error[k] != b.error[k] || a.clearance[k].min_separation != b.clearance[k].min_separation ||
                 a.clearance[k].min_clearance != b.clearance[k].min_clearance;
  }
  return differing;
}

}  // namespace test
