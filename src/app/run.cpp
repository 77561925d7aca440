#include "bfsim/app/run.hpp"

#include <memory>

#include "bfsim/io/files.hpp"
#include "bfsim/io/recorder.hpp"

namespace bfsim {

Summary run_scenario(const Model& m, const RunOptions& opt, const TickObserver& observer) {
  std::unique_ptr<Recorder> rec;
  if (!opt.out.empty()) {
    prepare_output_dir(opt.out, opt.force);
    rec = std::make_unique<Recorder>(m, opt.out);
  }
  RunControl ctl;
  ctl.stop = opt.stop;
  ctl.on_progress = opt.on_progress;
  if (rec || observer) {
    ctl.on_tick = [&](const Model& mm, const State& st) {
      if (rec) rec->on_tick(mm, st);
      if (observer) observer(mm, st);
    };
  }
  const Summary s = simulate(m, ctl);
  if (rec) rec->finish(m, s);
  return s;
}

}  // namespace bfsim
