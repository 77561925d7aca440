// The ground grid: in top views lines at a round step over the frame; in 3-D a grid under the
// team with the x (red), y (green) and z (blue) axes at its corner.
#include <cmath>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class Grid final : public Layer {
 public:
  std::string name() const override { return "grid"; }
  void draw(const Frame& f, Canvas& cv) override {
    lines(f.scene, cv);
    cv.flush(GL_LINES, cv.lines, 1.0f);
  }

 private:
  static void lines(const Scene& s, Canvas& cv) {
    const Colour c{0.82f, 0.84f, 0.87f, 1.0f};
    const Vec3& centre = s.centre;
    if (s.planar) {
      const double step = nice_step(2 * std::max(s.half_x, s.half_y));
      const double x0 = std::floor((centre.x() - s.half_x) / step) * step;
      const double y0 = std::floor((centre.y() - s.half_y) / step) * step;
      for (double x = x0; x <= centre.x() + s.half_x; x += step) {
        cv.line({x, centre.y() - s.half_y, 0}, {x, centre.y() + s.half_y, 0}, c, c);
      }
      for (double y = y0; y <= centre.y() + s.half_y; y += step) {
        cv.line({centre.x() - s.half_x, y, 0}, {centre.x() + s.half_x, y, 0}, c, c);
      }
      return;
    }
    const double ext = s.radius_scene * 1.3;
    const double step = nice_step(2 * ext);
    const double x0 = std::floor((centre.x() - ext) / step) * step, y0 = std::floor((centre.y() - ext) / step) * step;
    for (double x = x0; x <= centre.x() + ext; x += step) {
      cv.line({x, y0, s.ground_z}, {x, centre.y() + ext, s.ground_z}, c, c);
    }
    for (double y = y0; y <= centre.y() + ext; y += step) {
      cv.line({x0, y, s.ground_z}, {centre.x() + ext, y, s.ground_z}, c, c);
    }
    const double len = step * 2;
    const Vec3 o(x0, y0, s.ground_z);
    cv.line(o, o + Vec3(len, 0, 0), {0.85f, 0.2f, 0.2f, 1}, {0.85f, 0.2f, 0.2f, 1});
    cv.line(o, o + Vec3(0, len, 0), {0.2f, 0.65f, 0.2f, 1}, {0.2f, 0.65f, 0.2f, 1});
    cv.line(o, o + Vec3(0, 0, len), {0.2f, 0.3f, 0.9f, 1}, {0.2f, 0.3f, 0.9f, 1});
  }
};

}  // namespace

std::unique_ptr<Layer> grid_layer() { return std::make_unique<Grid>(); }

}  // namespace bfsim::render
