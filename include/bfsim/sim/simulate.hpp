// A whole run: tick 0 .. ticks with the physics steps between, the Summary accumulated.
#pragma once

#include <atomic>
#include <exception>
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
  // 1: one thread. 2: Bullet's physics steps from tick k to k + 1 run on a second thread beside
  // the clearance monitor, the summary and on_tick of tick k (same results, bit for bit).
  // 0: 2 for teams of kAutoThreadsRobots robots or more when the process may use two cores or
  // more (its CPU affinity: taskset, a Slurm task's cpuset).
  int threads = 0;
};

// The team size from which threads = 0 runs Bullet on a second thread: below it, handing the
// steps over costs more than the overlap wins (tools/bench_sim.cpp).
inline constexpr int kAutoThreadsRobots = 500;
// The thread count `threads` resolves to for model `m` (1 or 2).
int resolve_threads(const Model& m, int threads);
// The cores this process may run on.
int usable_cores();

// Thrown by a control law (e.g. one written in Python that got Ctrl-C) to stop a run at once:
// simulate() ends it `interrupted` at the last whole tick, as a stop request would, and discards
// the tick the law was computing. Thrown at tick 0, when no tick stands, it propagates; outside
// simulate() (step(), control_tick()) it propagates like any exception.
class Interrupted : public std::exception {
 public:
  const char* what() const noexcept override { return "interrupted"; }
};

Summary simulate(const Model& m, const RunControl& ctl = {});
// The same run from `s`, a State at t = 0 made from `m` (State(m), or prepare()'s): throws
// std::invalid_argument if it has already stepped or was made from another Model. `s` is left at
// the run's last tick (within the next tick when a law threw Interrupted).
Summary simulate(const Model& m, State& s, const RunControl& ctl = {});

}  // namespace bfsim
