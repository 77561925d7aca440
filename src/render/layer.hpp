// The layers of the scene drawn on the GPU each frame, in order (later ones on top): each is one
// unit behind one interface, in its own file under render/layers/. A new layer (obstacles, ...)
// is one file there, its factory declared below, and one line in make_layers() (layers.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/canvas.hpp"
#include "render/frame.hpp"

namespace bfsim::render {

class Layer {
 public:
  virtual ~Layer() = default;
  virtual std::string name() const = 0;
  // Appends this layer's vertices to the canvas's batches and flushes them (its draw calls);
  // may count what it drew in canvas.stats. A layer for one kind of view draws nothing in others.
  virtual void draw(const Frame& f, Canvas& canvas) = 0;
};

// Every layer, in drawing order.
std::vector<std::unique_ptr<Layer>> make_layers();

// The layers (render/layers/NAME.cpp). `planar`: the one drawn in top views, else the one of
// 3-D views (ghosts and gamma rings go under the bodies in the plane, over them in 3-D).
std::unique_ptr<Layer> grid_layer();
std::unique_ptr<Layer> obstacles_layer();  // top views only
std::unique_ptr<Layer> trails_layer();
std::unique_ptr<Layer> fov_wedges_layer();
std::unique_ptr<Layer> graph_edges_layer();
std::unique_ptr<Layer> drop_lines_layer();
std::unique_ptr<Layer> ghosts_layer(bool planar);
std::unique_ptr<Layer> gamma_rings_layer(bool planar);
std::unique_ptr<Layer> bodies_layer();
std::unique_ptr<Layer> contact_markers_layer();

}  // namespace bfsim::render
