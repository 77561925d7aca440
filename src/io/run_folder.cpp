#include "bfsim/io/run_folder.hpp"

#include <algorithm>

#include "bfsim/io/formats.hpp"
#include "bfsim/core/error.hpp"

namespace bfsim {

namespace fs = std::filesystem;

RecordedRun load_run(const fs::path& dir) {
  RecordedRun run;
  run.dir = dir;
  const fs::path scen = dir / "scenario.yaml";
  const bool binary = fs::exists(dir / "trajectory.bin");
  const fs::path traj = dir / (binary ? "trajectory.bin" : "trajectory.csv");
  const fs::path metr = dir / "metrics.csv";
  for (const fs::path& f : {scen, traj, metr}) {
    if (!fs::exists(f)) {
      throw InputError({dir.string(), 0, 0}, "",
                       "not a bfsim run folder: " + f.filename().string() + " is missing");
    }
  }
  run.scenario = load_scenario(scen.string());
  TrajectoryData tr = read_trajectory(traj, run.scenario);
  run.t = std::move(tr.t);
  run.p_W = std::move(tr.p_W);
  if (fs::exists(dir / "targets.csv")) {
    TrajectoryData ta = read_targets(dir / "targets.csv", run.scenario);
    if (ta.t != run.t) {
      throw InputError({(dir / "targets.csv").string(), 0, 0}, "t", "times differ from the trajectory's");
    }
    run.p_star_W = std::move(ta.p_W);
  }
  MetricsData me = read_metrics(metr);
  run.metric_t = std::move(me.t);
  run.error = std::move(me.error);
  run.min_separation = std::move(me.min_separation);
  run.min_clearance = std::move(me.min_clearance);
  return run;
}

namespace {
std::vector<Vec3> interpolate(const std::vector<double>& t, const std::vector<std::vector<Vec3>>& p_W, double time) {
  if (time <= t.front()) return p_W.front();
  if (time >= t.back()) return p_W.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  const std::size_t lo = hi - 1;
  const double s = (time - t[lo]) / (t[hi] - t[lo]);
  std::vector<Vec3> out(p_W[lo].size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (1 - s) * p_W[lo][i] + s * p_W[hi][i];
  return out;
}
}  // namespace

std::vector<Vec3> RecordedRun::positions_at(double time) const { return interpolate(t, p_W, time); }

std::vector<Vec3> RecordedRun::targets_at(double time) const {
  if (!p_star_W.empty()) return interpolate(t, p_star_W, time);
  std::vector<Vec3> out;
  for (const RobotSpec& r : scenario.robots) out.push_back(r.target_W);
  return out;
}

std::size_t RecordedRun::metric_index(double time) const {
  const auto it = std::upper_bound(metric_t.begin(), metric_t.end(), time + 1e-9);
  return it == metric_t.begin() ? 0 : static_cast<std::size_t>(it - metric_t.begin()) - 1;
}

}  // namespace bfsim
