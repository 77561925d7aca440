// 3-D views: a line from each robot down to the ground grid, with a cross where it lands.
#include <algorithm>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class DropLines final : public Layer {
 public:
  std::string name() const override { return "drop_lines"; }
  void draw(const Frame& f, Canvas& cv) override {
    const Scene& sn = f.scene;
    if (sn.planar) return;
    const Scenario& sc = sn.run.scenario;
    const std::vector<Vec3>& p = f.p;
    const Colour c{0.35f, 0.38f, 0.45f, 0.7f};
    const double s = std::max(0.3 * sc.collision.radius, 2 / sn.px_per_m());
    for (int i = 0; i < sc.n(); ++i) {
      const Vec3 g(p[i].x(), p[i].y(), sn.ground_z);
      cv.line(p[i], g, c, c);
      cv.line(g - Vec3(s, 0, 0), g + Vec3(s, 0, 0), c, c);
      cv.line(g - Vec3(0, s, 0), g + Vec3(0, s, 0), c, c);
    }
    cv.flush(GL_LINES, cv.lines, 1.0f);
  }
};

}  // namespace

std::unique_ptr<Layer> drop_lines_layer() { return std::make_unique<DropLines>(); }

}  // namespace bfsim::render
