#include "bfsim/io/recorder.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

#include "bfsim/io/files.hpp"
#include "bfsim/io/formats.hpp"
#include "bfsim/io/summary.hpp"
#include "bfsim/spec/error.hpp"

namespace bfsim {

namespace fs = std::filesystem;

Recorder::Recorder(const Model& m, fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    throw InputError({dir_.string(), 0, 0}, "--out",
                     "cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
  }
  binary_ = m.scenario.record_binary;
  if (binary_) {
    traj_ = open_csv("trajectory.bin", "");
    const std::string head = trajectory_bin_header(m.formation.n);
    std::fwrite(head.data(), 1, head.size(), traj_.f);
  } else {
    traj_ = open_csv("trajectory.csv", std::string(kTrajectoryHeader) + "\n");
  }
  metrics_ = open_csv("metrics.csv", std::string(kMetricsHeader) + "\n");
  events_ = open_csv("events.csv", std::string(kEventsHeader) + "\n");
  write_file_atomically(dir_ / "scenario.yaml", scenario_yaml(m.scenario));
}

Recorder::~Recorder() {
  if (!finished_) close_all(false);
}

Recorder::Csv Recorder::open_csv(const std::string& name, const std::string& header) {
  Csv c;
  c.final_path = dir_ / name;
  const fs::path partial = c.final_path.string() + ".partial";
  c.f = std::fopen(partial.c_str(), "wb");
  if (!c.f) {
    close_all(false);
    throw InputError({dir_.string(), 0, 0}, "--out",
                     "cannot write in the output folder: " + std::string(std::strerror(errno)));
  }
  std::setvbuf(c.f, nullptr, _IOFBF, 1 << 20);
  std::fputs(header.c_str(), c.f);
  return c;
}

void Recorder::close_all(bool keep) {
  for (Csv* c : {&traj_, &metrics_, &events_}) {
    if (!c->f) continue;
    std::fclose(c->f);
    c->f = nullptr;
    const fs::path partial = c->final_path.string() + ".partial";
    std::error_code ec;
    if (keep) {
      fs::rename(partial, c->final_path, ec);
    } else {
      fs::remove(partial, ec);
    }
  }
}

void Recorder::on_tick(const Model& m, const State& s) {
  const long k = s.tick - 1;  // the tick just taken
  const double t = m.tick_time(k);
  const auto& robots = m.scenario.robots;
  const bool failed = !s.events.empty() && s.events.front().kind == EventKind::numerical_failure;
  if (failed) {  // the state of this tick is not finite: only the event is written
    line_.clear();
    put_number(line_, t);
    line_ += ",numerical_failure,,,0\n";
    std::fwrite(line_.data(), 1, line_.size(), events_.f);
    return;
  }
  if (k % m.scenario.record_every == 0 || k == m.ticks) {
    if (binary_) {
      row_.clear();
      append_trajectory_bin(row_, t, s.p_W, s.v_W, s.u);
      std::fwrite(row_.data(), sizeof(double), row_.size(), traj_.f);
    } else {
      line_.clear();
      append_trajectory_csv(line_, t, m.scenario, s.p_W, s.v_W, s.u);
      std::fwrite(line_.data(), 1, line_.size(), traj_.f);
    }
  }
  line_.clear();
  put_number(line_, t);
  line_ += ',';
  put_number(line_, s.error);
  line_ += ',';
  put_number(line_, s.clearance.min_separation);
  line_ += ',';
  put_number(line_, s.clearance.min_clearance);
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), metrics_.f);
  for (const Event& e : s.events) {
    line_.clear();
    put_number(line_, e.t);
    line_ += ',';
    line_ += to_string(e.kind);
    line_ += ',' + (e.a >= 0 ? robots[e.a].name : std::string()) + ',';
    if (e.b >= 0) line_ += robots[e.b].name;
    line_ += ',';
    put_number(line_, e.value);
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), events_.f);
  }
}

void Recorder::finish(const Model& m, const Summary& s) {
  bool ok = true;
  for (Csv* c : {&traj_, &metrics_, &events_}) ok = ok && std::fflush(c->f) == 0;
  close_all(ok);
  finished_ = true;
  if (!ok) throw InputError({dir_.string(), 0, 0}, "--out", "writing the CSV files failed (disk full?)");
  write_file_atomically(dir_ / "summary.json", summary_json(m, s));
}

}  // namespace bfsim
