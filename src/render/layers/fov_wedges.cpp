// Field-of-view wedges of the followers' cameras when the view is limited (top views only).
#include <algorithm>
#include <cmath>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class FovWedges final : public Layer {
 public:
  std::string name() const override { return "fov_wedges"; }
  void draw(const Frame& f, Canvas& cv) override {
    const Scene& s = f.scene;
    const Scenario& sc = s.run.scenario;
    const std::vector<Vec3>& p = f.p;
    const double fov = sc.sensing.fov_deg * M_PI / 180;
    if (!s.planar || !(sc.sensing.fov_deg < 360)) return;
    const double reach = std::min(sc.sensing.range_max, std::max(4 * s.r_max, 0.12 * 2 * s.half_y));
    const int seg = 24;
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role != Role::follower) continue;
      const Vec3 h = sc.robots[i].heading.value_or(Vec3::UnitX());
      const double a0 = std::atan2(h.y(), h.x()) - fov / 2;
      const Colour& c = f.colours[i];
      const Colour fill{c.r, c.g, c.b, 0.16f};
      const Colour rim{c.r * 0.7f, c.g * 0.7f, c.b * 0.7f, 0.6f};
      auto at = [&](int k) {
        const double a = a0 + fov * k / seg;
        return Vec3(p[i].x() + reach * std::cos(a), p[i].y() + reach * std::sin(a), p[i].z());
      };
      for (int k = 0; k < seg; ++k) {
        cv.push(cv.tris, p[i], fill);
        cv.push(cv.tris, at(k), fill);
        cv.push(cv.tris, at(k + 1), fill);
        cv.line(at(k), at(k + 1), rim, rim);
      }
      cv.line(p[i], at(0), rim, rim);
      cv.line(p[i], at(seg), rim, rim);
    }
    cv.flush(GL_TRIANGLES, cv.tris);
    cv.flush(GL_LINES, cv.lines, 1.0f);
  }
};

}  // namespace

std::unique_ptr<Layer> fov_wedges_layer() { return std::make_unique<FovWedges>(); }

}  // namespace bfsim::render
