// Target ghosts: the followers' bodies, translucent, at their targets p*(t) (they move with
// moving leaders: targets.csv). Top views draw them under the bodies, with outlines; 3-D views
// after the opaque bodies, without depth writes.
#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class Ghosts final : public Layer {
 public:
  explicit Ghosts(bool planar) : planar_(planar) {}
  std::string name() const override { return planar_ ? "ghosts (top views)" : "ghosts (3-D)"; }
  void draw(const Frame& f, Canvas& cv) override {
    if (f.scene.planar != planar_) return;
    const RecordedRun& run = f.scene.run;
    const Scenario& sc = run.scenario;
    std::vector<int> followers;
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role == Role::follower) followers.push_back(i);
    }
    const std::vector<Vec3> targets = run.targets_at(f.t);
    std::vector<Colour> ghost(static_cast<std::size_t>(sc.n()));
    for (int i = 0; i < sc.n(); ++i) ghost[i] = Colour{f.colours[i].r, f.colours[i].g, f.colours[i].b, 0.28f};
    if (planar_) {
      cv.bodies(f.scene, followers, targets, ghost, true);
    } else {
      cv.depth_writes(false);
      cv.bodies(f.scene, followers, targets, ghost, false);
      cv.depth_writes(true);
    }
  }

 private:
  bool planar_;
};

}  // namespace

std::unique_ptr<Layer> ghosts_layer(bool planar) { return std::make_unique<Ghosts>(planar); }

}  // namespace bfsim::render
