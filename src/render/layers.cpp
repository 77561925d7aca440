#include "render/layer.hpp"

namespace bfsim::render {

std::vector<std::unique_ptr<Layer>> make_layers() {
  std::vector<std::unique_ptr<Layer>> l;
  l.push_back(grid_layer());
  l.push_back(obstacles_layer());          // top views: under everything that moves
  l.push_back(trails_layer());
  l.push_back(fov_wedges_layer());
  l.push_back(graph_edges_layer());
  l.push_back(drop_lines_layer());         // 3-D only
  l.push_back(ghosts_layer(true));         // top views: the targets under the bodies
  l.push_back(gamma_rings_layer(true));
  l.push_back(bodies_layer());
  l.push_back(gamma_rings_layer(false));   // 3-D: translucent, after the opaque bodies
  l.push_back(ghosts_layer(false));
  l.push_back(contact_markers_layer());
  return l;
}

}  // namespace bfsim::render
