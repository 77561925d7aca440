// The library boundary of a run: model -> simulate -> record, the one pipeline that the CLI,
// the tests, batches and other front ends (Python) share.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>

#include "bfsim/model/model.hpp"
#include "bfsim/sim/prepare.hpp"
#include "bfsim/sim/simulate.hpp"

namespace bfsim {

struct RunOptions {
  std::filesystem::path out;  // run folder to write (io/recorder.hpp); empty: nothing written
  bool force = false;         // replace a previous run in `out`
  const std::atomic<bool>* stop = nullptr;  // checked every tick; a stopped run is `interrupted`
  std::function<void(double t, double duration)> on_progress;  // about every 0.1 s of wall time
  int threads = 0;  // RunControl::threads: 0 auto, 1, or 2 (Bullet beside the recorder)
};

// Called every tick, after the recorder, with the state just measured.
using TickObserver = std::function<void(const Model&, const State&)>;

// Runs `m` to its duration (or until stopped), writing `opt.out` when given. Throws InputError
// for an output folder it may not use.
Summary run_scenario(const Model& m, const RunOptions& opt = {}, const TickObserver& observer = {});
// The same from `s`, a State at t = 0 made from `m` (prepare()'s, whose world is already built).
Summary run_scenario(const Model& m, State& s, const RunOptions& opt = {}, const TickObserver& observer = {});

}  // namespace bfsim
