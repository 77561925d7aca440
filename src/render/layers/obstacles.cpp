// The scenario's obstacles and arena walls (static_bodies()) as filled grey shapes with a rim,
// under everything that moves (top views only; 3-D views do not draw them yet).
#include <cmath>

#include "bfsim/scenario/body_shape.hpp"
#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class Obstacles final : public Layer {
 public:
  std::string name() const override { return "obstacles"; }
  void draw(const Frame& f, Canvas& cv) override {
    const Scene& s = f.scene;
    const Scenario& sc = s.run.scenario;
    if (!s.planar || !has_static_bodies(sc)) return;
    if (!built_) {  // the scenario does not change from frame to frame
      bodies_ = static_bodies(sc);
      built_ = true;
    }
    const Colour fill{0.55f, 0.55f, 0.58f, 1.0f}, rim{0.3f, 0.3f, 0.33f, 1.0f};
    for (const StaticBody& b : bodies_) {
      const Vec3 c = b.position_W;
      const double cs = std::cos(b.yaw), sn = std::sin(b.yaw);
      auto placed = [&](double x, double y) { return Vec3(c.x() + cs * x - sn * y, c.y() + sn * x + cs * y, 0); };
      std::vector<Vec3> outline;  // counter-clockwise
      switch (b.shape.kind) {
        case Shape::box: {
          const double hx = b.shape.size.x() / 2, hy = b.shape.size.y() / 2;
          outline = {placed(-hx, -hy), placed(hx, -hy), placed(hx, hy), placed(-hx, hy)};
          break;
        }
        case Shape::cylinder:
        case Shape::sphere:
          for (int k = 0; k < kSegments; ++k) {
            const double a = 2 * M_PI * k / kSegments;
            outline.push_back(placed(b.shape.radius * std::cos(a), b.shape.radius * std::sin(a)));
          }
          break;
        case Shape::mesh:
          // Its triangles seen from above (filled; no outline).
          for (const auto& t : b.shape.mesh->triangles) {
            for (const std::uint32_t v : t) {
              const Eigen::Vector3d& q = b.shape.mesh->vertices[v];
              cv.push(cv.tris, placed(q.x(), q.y()), fill);
            }
          }
          break;
      }
      for (std::size_t k = 1; k + 1 < outline.size(); ++k) {  // a fan: the outlines are convex
        cv.push(cv.tris, outline[0], fill);
        cv.push(cv.tris, outline[k], fill);
        cv.push(cv.tris, outline[k + 1], fill);
      }
      for (std::size_t k = 0; k < outline.size(); ++k) cv.line(outline[k], outline[(k + 1) % outline.size()], rim, rim);
    }
    cv.flush(GL_TRIANGLES, cv.tris);
    cv.flush(GL_LINES, cv.lines, 1.0f);
  }

 private:
  static constexpr int kSegments = 32;
  bool built_ = false;
  std::vector<StaticBody> bodies_;
};

}  // namespace

std::unique_ptr<Layer> obstacles_layer() { return std::make_unique<Obstacles>(); }

}  // namespace bfsim::render
