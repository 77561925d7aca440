#include "render/colouring.hpp"

#include <algorithm>

namespace bfsim::render {

Colouring::Colouring(const Scene& scene, const RunExtras& extras) : scene_(scene), extras_(extras) {
  const RecordedRun& run = scene.run;
  const Scenario& sc = run.scenario;
  saturated_.assign(static_cast<std::size_t>(sc.n()), 0);
  metric_max_ = 1;
  if (scene.opt.color == "error") {
    double m = 0;
    for (std::size_t k = 0; k < run.p_W.size(); ++k) {
      const auto& frame = run.p_W[k];
      const bool moving = k < run.p_star_W.size();  // p*(t) of moving leaders (targets.csv)
      for (int i = 0; i < sc.n(); ++i) {
        m = std::max(m, (frame[i] - (moving ? run.p_star_W[k][i] : sc.robots[i].target_W)).norm());
      }
    }
    metric_max_ = m > 0 ? m : 1;
  } else if (scene.opt.color == "speed") {
    double m = 0;
    for (std::size_t k = 1; k < run.t.size(); ++k) {
      const double dt = run.t[k] - run.t[k - 1];
      if (!(dt > 0)) continue;
      for (int i = 0; i < sc.n(); ++i) m = std::max(m, (run.p_W[k][i] - run.p_W[k - 1][i]).norm() / dt);
    }
    metric_max_ = m > 0 ? m : 1;
  }
}

void Colouring::replay_saturation(double t) {
  if (t < sat_t_) {
    sat_next_ = 0;
    std::fill(saturated_.begin(), saturated_.end(), 0);
  }
  sat_t_ = t;
  for (; sat_next_ < extras_.events.size() && extras_.events[sat_next_].t <= t + 1e-9; ++sat_next_) {
    const RunEvent& e = extras_.events[sat_next_];
    if (e.a < 0) continue;
    if (e.kind == "motor_saturated") saturated_[e.a] = 1;
    if (e.kind == "motor_released") saturated_[e.a] = 0;
  }
}

// One function gives every robot its colour: class colour (role and body) or a metric.
void Colouring::at(double t, const std::vector<Vec3>& p, std::vector<Colour>& out) {
  const RecordedRun& run = scene_.run;
  const Scenario& sc = run.scenario;
  const std::string& mode = scene_.opt.color;
  out.resize(static_cast<std::size_t>(sc.n()));
  if (mode == "saturation") replay_saturation(t);
  std::vector<Vec3> p_prev, p_next;
  double dt = 0;
  if (mode == "speed") {
    const double h = run.t.size() > 1 ? (run.end_time() - run.t.front()) / static_cast<double>(run.t.size() - 1) : 1;
    const double t0 = std::max(run.t.front(), t - h / 2), t1 = std::min(run.end_time(), t0 + h);
    p_prev = run.positions_at(t0);
    p_next = run.positions_at(t1);
    dt = t1 - t0;
  }
  const std::vector<Vec3> p_star = mode == "error" ? run.targets_at(t) : std::vector<Vec3>();
  for (int i = 0; i < sc.n(); ++i) {
    Rgb c = scene_.colour_of_class(scene_.class_of[i]);
    if (mode == "error") {
      c = colour_map((p[i] - p_star[i]).norm() / metric_max_);
    } else if (mode == "speed") {
      c = colour_map(dt > 0 ? (p_next[i] - p_prev[i]).norm() / dt / metric_max_ : 0);
    } else if (mode == "saturation") {
      c = saturated_[i] ? colour_map(1.0) : colour_map(0.0);
    }
    out[i] = colour(c);
  }
}

}  // namespace bfsim::render
