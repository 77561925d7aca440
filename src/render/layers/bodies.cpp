// The robots as their collision shapes (or meshes), coloured per robot, with outlines.
#include <numeric>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class Bodies final : public Layer {
 public:
  std::string name() const override { return "bodies"; }
  void draw(const Frame& f, Canvas& cv) override {
    std::vector<int> all(static_cast<std::size_t>(f.scene.run.scenario.n()));
    std::iota(all.begin(), all.end(), 0);
    cv.bodies(f.scene, all, f.p, f.colours, true);
  }
};

}  // namespace

std::unique_ptr<Layer> bodies_layer() { return std::make_unique<Bodies>(); }

}  // namespace bfsim::render
