// A Model and its first State at once, for a run that starts right away (`bfsim run`, the runs of
// a sweep or batch): the State's physics world (Bullet's bodies and broadphase, the FCL clearance
// trees) depends only on the validated scenario and the robots' starts, so it is built on a
// second thread while make_model assembles the formation and runs its eigen-checks, instead of
// at the first tick. The result is the pair make_model(sc, opt) and State(model) would give: a
// run from it is bit-identical; only the start is shorter (tools/bench_startup.cpp).
#pragma once

#include "bfsim/model/model.hpp"
#include "bfsim/sim/state.hpp"

namespace bfsim {

struct Prepared {
  Model model;
  State state;  // t = 0, robots at their starts, its world already built
};

// With threads = 0 (auto), teams from this size get their world built beside the checks when the
// process may use two cores; smaller teams build it at the first tick as State(model) does (a
// thread costs more than it saves there). threads = 1 (e.g. a sweep whose cores already run
// other runs) never starts the thread; 2 always does.
inline constexpr int kPrepareWorldRobots = 500;

// Throws what make_model throws (InputError for a scenario it refuses).
Prepared prepare(Scenario sc, const ModelOptions& opt = {}, int threads = 0);

}  // namespace bfsim
