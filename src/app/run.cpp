#include "bfsim/app/run.hpp"

#include <memory>
#include <optional>
#include <system_error>

#include "bfsim/io/files.hpp"
#include "bfsim/io/recorder.hpp"
#include "bfsim/core/error.hpp"

namespace bfsim {

namespace {

// A run must never write over the scenario file it runs (--out being the scenario's own folder,
// with the scenario named scenario.yaml): refused even with --force.
void refuse_overwriting_source(const Model& m, const std::filesystem::path& out) {
  std::error_code ec;
  const std::filesystem::path src = m.scenario.source;
  if (src.empty()) return;
  for (const std::string& name : run_folder_names()) {
    if (std::filesystem::equivalent(out / name, src, ec)) {
      throw InputError({out.string(), 0, 0}, "--out",
                       "would overwrite the scenario being run (" + src.string() + "); choose another folder");
    }
  }
}

}  // namespace

// Output folder protocol (io/files.hpp, OutputDir): the run writes into a locked folder; a
// forced rerun over a previous run writes beside it and replaces it only when it finished.
// An interrupted forced rerun keeps the previous run and removes the new, partial one (the CLI
// exits 130/143); an interrupted first run keeps its consistent, shorter outputs with status
// "interrupted" in summary.json. Any error removes everything the run wrote.
Summary run_scenario(const Model& m, const RunOptions& opt, const TickObserver& observer) {
  State s(m);
  return run_scenario(m, s, opt, observer);
}

Summary run_scenario(const Model& m, State& s0, const RunOptions& opt, const TickObserver& observer) {
  std::optional<OutputDir> out;
  std::unique_ptr<Recorder> rec;
  if (!opt.out.empty()) {
    refuse_overwriting_source(m, opt.out);
    out.emplace(opt.out, opt.force);
    rec = std::make_unique<Recorder>(m, out->write_dir(), opt.threads);
  }
  RunControl ctl;
  ctl.stop = opt.stop;
  ctl.on_progress = opt.on_progress;
  ctl.threads = opt.threads;
  if (rec || observer) {
    ctl.on_tick = [&](const Model& mm, const State& st) {
      if (rec) rec->on_tick(mm, st);
      if (observer) observer(mm, st);
    };
  }
  const Summary s = simulate(m, s0, ctl);
  if (rec) {
    rec->finish(m, s);
    rec.reset();
    if (!(s.status == RunStatus::interrupted && out->replacing())) out->commit();
  }
  return s;
}

}  // namespace bfsim
