// Robot colours of a frame (RenderOptions::color): the class colour (role and body), or a metric
// on the viridis map: the error to the target, the speed, or motor saturation replayed from
// events.csv.
#pragma once

#include <cstddef>
#include <vector>

#include "render/canvas.hpp"
#include "render/run_extras.hpp"
#include "render/scene.hpp"

namespace bfsim::render {

class Colouring {
 public:
  Colouring(const Scene& scene, const RunExtras& extras);
  // The colour bar's range [0, metric_max()] of the metric colourings (over the whole run).
  double metric_max() const { return metric_max_; }
  // Every robot's colour at time t, positions p, into `out`.
  void at(double t, const std::vector<Vec3>& p, std::vector<Colour>& out);

 private:
  void replay_saturation(double t);

  const Scene& scene_;
  const RunExtras& extras_;
  double metric_max_ = 1;
  std::size_t sat_next_ = 0;
  double sat_t_ = -1e300;
  std::vector<char> saturated_;  // per robot, replayed from events.csv
};

}  // namespace bfsim::render
