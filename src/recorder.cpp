#include "bfsim/recorder.hpp"

#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

#include "bfsim/error.hpp"
#include "bfsim/report.hpp"

namespace bfsim {

namespace fs = std::filesystem;

namespace {

// Shortest text that reads back to the same double: deterministic and lossless.
void put(std::string& out, double v) {
  if (!std::isfinite(v)) v = 0;  // never reached: simulate() keeps the state finite
  if (v == 0) v = 0;             // no "-0"
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

nlohmann::json opt(const std::optional<double>& v) {
  return v ? json_number(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json summary_json(const Model& m, const Summary& s) {
  using nlohmann::json;
  const Scenario& sc = m.scenario;
  const Formation& f = m.formation;
  auto name = [&](int i) { return sc.robots[i].name; };
  const json check = check_json(sc, f);
  json j;
  j["scenario"] = sc.name;
  j["source"] = sc.source;
  j["law"] = to_string(sc.controller.law);
  j["dimension"] = sc.dimension;
  j["robots"] = f.n;
  j["followers"] = f.followers.size();
  j["edges"] = f.m;
  j["T"] = sc.controller.T;
  j["tick"] = sc.controller.tick;
  j["physics_step"] = sc.physics.step;
  j["ticks"] = s.ticks;
  j["steps"] = s.steps;
  j["sim_seconds"] = s.sim_seconds;
  j["error_initial"] = s.error_initial;
  j["error_final"] = s.error_final;
  j["error_at_T"] = opt(s.error_at_T);
  j["tolerance"] = sc.tolerance;
  j["convergence_time"] = opt(s.convergence_time);
  j["min_separation"] = s.min_separation;
  j["min_separation_pair"] = {name(s.min_separation_pair.first), name(s.min_separation_pair.second)};
  j["min_separation_time"] = s.min_separation_time;
  j["min_clearance"] = s.min_clearance;
  j["min_clearance_pair"] = {name(s.min_clearance_pair.first), name(s.min_clearance_pair.second)};
  j["min_clearance_time"] = s.min_clearance_time;
  j["gamma"] = sc.collision.gamma;
  j["gamma_violations"] = s.gamma_violations;
  j["contacts"] = s.contacts;
  j["motor_saturations"] = s.saturation_events;
  j["bearing_undefined"] = s.bearing_undefined;
  j["max_control_norm"] = s.max_control_norm;
  j["max_control_norm_time"] = s.max_control_norm_time;
  j["control_jump_at_T"] = opt(s.control_jump_at_T);
  j["control_norm_T_minus_tick"] = opt(s.control_norm_T_minus_tick);
  j["control_norm_T_minus_1"] = opt(s.control_norm_T_minus_1);
  j["max_control_rate"] = s.max_control_rate;
  j["bound21_printed_ratio_max"] = opt(s.bound21_printed_ratio_max);
  j["bound21_proved_ratio_max"] = opt(s.bound21_proved_ratio_max);
  j["assumption1"] = check["assumption1"];
  j["condition13"] = check["condition13"];
  j["condition14"] = check["condition14"];
  json team = json::array();
  for (int i = 0; i < f.n; ++i) {
    const RobotSpec& r = sc.robots[i];
    team.push_back({{"name", r.name},
                    {"role", to_string(r.role)},
                    {"start", {r.start_W.x(), r.start_W.y(), r.start_W.z()}},
                    {"target", {r.target_W.x(), r.target_W.y(), r.target_W.z()}}});
  }
  j["team"] = team;
  json edges = json::array();
  for (const Edge& e : f.edges) edges.push_back({name(e.i), name(e.j)});
  j["graph_edges"] = edges;
  j["radius"] = sc.collision.radius;
  j["wall_seconds"] = s.wall_seconds;
  j["real_time_factor"] = s.real_time_factor;
  j["status"] = s.status;
  return j;
}

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (!fs::exists(dir / "summary.json", ec)) return;
  if (!force) {
    throw InputError({dir.string(), 0, 0}, "--out",
                     "holds a previous run (summary.json); pass --force to overwrite it");
  }
  for (const char* f : {"trajectory.csv", "trajectory.bin", "metrics.csv", "events.csv", "summary.json",
                        "scenario.yaml", "video.mp4", "fig1_trajectories.png", "fig2_controls.png",
                        "fig3_error.png", "fig4_separation.png"}) {
    fs::remove(dir / f, ec);
  }
  fs::remove_all(dir / "frames", ec);
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError({path.string(), 0, 0}, "", "cannot write the file");
    }
  }
  fs::rename(tmp, path);
}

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
    const std::uint32_t head[2] = {static_cast<std::uint32_t>(m.formation.n), 9};
    std::fwrite(kTrajectoryMagic, 1, 8, traj_.f);
    std::fwrite(head, sizeof head, 1, traj_.f);
  } else {
    traj_ = open_csv("trajectory.csv", "t,robot,x,y,z,vx,vy,vz,ux,uy,uz\n");
  }
  metrics_ = open_csv("metrics.csv", "t,error,min_separation,min_clearance\n");
  events_ = open_csv("events.csv", "t,kind,robot_a,robot_b,value\n");
  write_file_atomically(dir_ / "scenario.yaml", scenario_yaml(m.scenario));
}

Recorder::~Recorder() {
  if (!finished_) close_all(false);
}

Recorder::Csv Recorder::open_csv(const std::string& name, const char* header) {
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
  std::fputs(header, c.f);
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
  const bool failed = !s.events.empty() && s.events.front().kind == "numerical_failure";
  if (failed) {  // the state of this tick is not finite: only the event is written
    line_.clear();
    put(line_, t);
    line_ += ",numerical_failure,,,0\n";
    std::fwrite(line_.data(), 1, line_.size(), events_.f);
    return;
  }
  if ((k % m.scenario.record_every == 0 || k == m.ticks) && binary_) {
    row_.clear();
    row_.push_back(t);
    for (int i = 0; i < m.formation.n; ++i) {
      for (const Vec3* v : {&s.p_W[i], &s.v_W[i], &s.u[i]}) row_.insert(row_.end(), v->data(), v->data() + 3);
    }
    std::fwrite(row_.data(), sizeof(double), row_.size(), traj_.f);
  } else if (k % m.scenario.record_every == 0 || k == m.ticks) {
    for (int i = 0; i < m.formation.n; ++i) {
      line_.clear();
      put(line_, t);
      line_ += ',';
      line_ += robots[i].name;
      for (const Vec3* v : {&s.p_W[i], &s.v_W[i], &s.u[i]}) {
        for (int a = 0; a < 3; ++a) {
          line_ += ',';
          put(line_, (*v)[a]);
        }
      }
      line_ += '\n';
      std::fwrite(line_.data(), 1, line_.size(), traj_.f);
    }
  }
  line_.clear();
  put(line_, t);
  line_ += ',';
  put(line_, s.error);
  line_ += ',';
  put(line_, s.clearance.min_separation);
  line_ += ',';
  put(line_, s.clearance.min_clearance);
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), metrics_.f);
  for (const Event& e : s.events) {
    line_.clear();
    put(line_, e.t);
    line_ += ',' + e.kind + ',' + (e.a >= 0 ? robots[e.a].name : std::string()) + ',';
    if (e.b >= 0) line_ += robots[e.b].name;
    line_ += ',';
    put(line_, e.value);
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
  write_file_atomically(dir_ / "summary.json", summary_json(m, s).dump(2) + "\n");
}

}  // namespace bfsim
