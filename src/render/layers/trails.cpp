// Fading trails of the followers, over the last trail_seconds (0: the whole run), within a
// vertex budget shared by all trails.
#include <algorithm>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

constexpr int kTrailBudget = 40000;     // line segments of all trails together, per frame
constexpr int kMaxTrailSegments = 240;  // per robot

class Trails final : public Layer {
 public:
  std::string name() const override { return "trails"; }
  void draw(const Frame& f, Canvas& cv) override {
    const RecordedRun& run = f.scene.run;
    const Scenario& sc = run.scenario;
    const double t = f.t;
    const std::vector<Vec3>& p = f.p;
    std::vector<int> movers;
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role == Role::follower) movers.push_back(i);
    }
    if (movers.empty() || run.t.empty()) return;
    const double trail_seconds = f.scene.opt.trail_seconds;
    const double trail = trail_seconds > 0 ? trail_seconds : std::max(run.end_time() - run.t.front(), 1e-9);
    const double from = t - trail;
    const auto first = static_cast<std::size_t>(std::lower_bound(run.t.begin(), run.t.end(), from) - run.t.begin());
    const auto last = static_cast<std::size_t>(std::upper_bound(run.t.begin(), run.t.end(), t) - run.t.begin());
    const int per_robot = std::clamp(kTrailBudget / static_cast<int>(movers.size()), 4, kMaxTrailSegments);
    const std::size_t span = last > first ? last - first : 0;
    const std::size_t stride = std::max<std::size_t>(1, (span + per_robot - 1) / per_robot);
    cv.lines.reserve(cv.lines.size() + movers.size() * 2 * (span / stride + 2));
    for (int i : movers) {
      const Colour base = f.colours[i];
      auto faded = [&](double a) { return Colour{base.r, base.g, base.b, static_cast<float>(a)}; };
      Vec3 prev = first < last ? run.p_W[first][i] : p[i];
      double prev_a = 0;
      for (std::size_t k = first; k < last; k += stride) {
        const double a = 0.85 * (run.t[k] - from) / trail;
        cv.line(prev, run.p_W[k][i], faded(prev_a), faded(a));
        prev = run.p_W[k][i];
        prev_a = a;
      }
      cv.line(prev, p[i], faded(prev_a), faded(0.85));
    }
    cv.flush(GL_LINES, cv.lines, sc.n() > 200 ? 1.0f : 2.0f);
  }
};

}  // namespace

std::unique_ptr<Layer> trails_layer() { return std::make_unique<Trails>(); }

}  // namespace bfsim::render
