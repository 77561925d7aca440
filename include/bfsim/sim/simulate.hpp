// A whole run: tick 0 .. ticks with the physics steps between, the Summary accumulated.
#pragma once

#include <atomic>
#include <functional>

#include "bfsim/model/model.hpp"
#include "bfsim/sim/state.hpp"
#include "bfsim/sim/step.hpp"
#include "bfsim/sim/summary.hpp"

namespace bfsim {

struct RunControl {
  const std::atomic<bool>* stop = nullptr;  // checked every tick
  // Called every tick with the state just measured; for recorders and other observers.
  std::function<void(const Model&, const State&)> on_tick;
  // Called about every 0.1 s of wall time: (t, duration).
  std::function<void(double, double)> on_progress;
};

Summary simulate(const Model& m, const RunControl& ctl = {});

}  // namespace bfsim
