// A cross at the contact point of each pair in contact.
#include <algorithm>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class ContactMarkers final : public Layer {
 public:
  std::string name() const override { return "contact_markers"; }
  void draw(const Frame& f, Canvas& cv) override {
    const Scenario& sc = f.scene.run.scenario;
    const std::vector<Vec3>& p = f.p;
    const Colour c{0.55f, 0.0f, 0.05f, 1.0f};
    const double s = std::max(0.5 * sc.collision.radius, 5 / f.scene.px_per_m());
    for (const Pair& q : f.pairs) {
      if (!q.contact) continue;
      ++cv.stats.contacts;
      const double ri = sc.bounding_radius(q.i), rj = sc.bounding_radius(q.j);
      const Vec3 at = p[q.i] + (p[q.j] - p[q.i]) * (ri / std::max(ri + rj, 1e-12));
      cv.line(at + Vec3(-s, -s, 0), at + Vec3(s, s, 0), c, c);
      cv.line(at + Vec3(-s, s, 0), at + Vec3(s, -s, 0), c, c);
    }
    cv.flush(GL_LINES, cv.lines, 2.5f);
  }
};

}  // namespace

std::unique_ptr<Layer> contact_markers_layer() { return std::make_unique<ContactMarkers>(); }

}  // namespace bfsim::render
