// The GL side of a frame: the off-screen context and its state, vertex batches already in clip
// space (one world -> clip matrix per frame), the robot classes' unit meshes drawn as instances
// (one draw call per shape class), and the readback into an RGB image. Layers append vertices
// and flush them; every flush is one draw call counted in stats().
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bfsim/render/renderer.hpp"
#include "render/gl_context.hpp"
#include "render/meshes.hpp"
#include "render/scene.hpp"

namespace bfsim::render {

struct Vertex {
  float x, y, z, w, r, g, b, a;
};

struct Colour {
  float r, g, b, a;
};

inline Colour colour(Rgb c, float a = 1.0f) { return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, a}; }

class Canvas {
 public:
  // Creates and makes current the context (throws std::runtime_error when it cannot).
  explicit Canvas(const RenderOptions& opt);

  // Starts a frame: the camera `M`, cleared buffers and stats, and the GL state of the view.
  void begin(const Eigen::Matrix4d& M, bool planar, bool smooth_lines);
  // Ends the frame: reads the pixels back, top row first (GL rows run bottom-up).
  std::vector<std::uint8_t>& read_pixels();

  void push(std::vector<Vertex>& buf, const Vec3& p, Colour c) const {
    const Eigen::Vector4d q = clip(p);
    buf.push_back({static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
                   static_cast<float>(q[3]), c.r, c.g, c.b, c.a});
  }
  void line(const Vec3& a, const Vec3& b, Colour ca, Colour cb) {
    push(lines, a, ca);
    push(lines, b, cb);
  }
  // A dashed segment: dashes of about 8 px with gaps of 6 px on screen.
  void dashed(const Vec3& a, const Vec3& b, Colour c);
  // One draw call of `buf` (then emptied) as GL_LINES, GL_TRIANGLES or GL_POINTS.
  void flush(GLenum mode, std::vector<Vertex>& buf, float line_width = 1.5f);
  // Bodies (or their target ghosts) of the robots in `who`: one draw call per shape class.
  // Bodies under kPointRadius px across are square dots (one vertex each, GL points).
  void bodies(const Scene& scene, const std::vector<int>& who, const std::vector<Vec3>& p,
              const std::vector<Colour>& col, bool outlines);
  // Translucent bodies after opaque ones are drawn without depth writes.
  void depth_writes(bool on);

  std::vector<Vertex> tris, lines, points;  // batches being filled
  FrameStats stats;                         // of the frame being drawn

  std::string provider() const { return ctx_->provider(); }
  bool multisampled() const { return ctx_->multisampled(); }

 private:
  Eigen::Vector4d clip(const Vec3& p) const { return M_ * p.homogeneous(); }
  std::optional<std::pair<double, double>> screen(const Vec3& p) const;
  // Instances of one unit mesh at centre[k], scaled by dims[k], coloured col[k] (times the
  // mesh's shade). One batch, appended to `tris` (or `lines` for outlines).
  void instances(const Mesh& mesh, const std::vector<Vec3>& at, const std::vector<Vec3>& dims,
                 const std::vector<Colour>& col, bool outline, Colour outline_col);

  int width_, height_;
  std::unique_ptr<gl::Context> ctx_;
  std::vector<std::uint8_t> rgba_, rgb_;
  Eigen::Matrix4d M_ = Eigen::Matrix4d::Identity();  // world -> clip of the frame being drawn
  MeshCache meshes_;
  std::vector<Vec3> at_, dims_;  // per-frame scratch of bodies()
  std::vector<Colour> cols_;
};

}  // namespace bfsim::render
