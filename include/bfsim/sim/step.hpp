// The simulation loop, MuJoCo-style: step(const Model&, State&).
//
//   each physics step:  velocity motors track the last command, Bullet advances    (physics)
//   each control tick:  sensor model -> measurements -> law -> u_i -> v_cmd = S_i u_i
//                       (sensing, control), then FCL clearance -> events            (sim)
#pragma once

#include "bfsim/model/model.hpp"
#include "bfsim/sim/state.hpp"

namespace bfsim {

// Sense, compute every follower's command, measure clearance, emit events; ++tick.
void control_tick(const Model& m, State& s);
// Motors apply force toward v_cmd, Bullet advances one physics step; ++step.
void physics_step(const Model& m, State& s);
// One physics step, preceded by a control tick when one is due.
void step(const Model& m, State& s);

// Formation error ||p - p*|| over all robots.
double formation_error(const Model& m, const State& s);

}  // namespace bfsim
