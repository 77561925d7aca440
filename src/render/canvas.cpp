#include "render/canvas.hpp"

#include <algorithm>
#include <cmath>

namespace bfsim::render {

namespace {
constexpr double kPointRadius = 2.5;  // [px] bodies smaller than this on screen are dots
}  // namespace

Canvas::Canvas(const RenderOptions& opt) : width_(opt.width), height_(opt.height) {
  ctx_ = gl::create_context(opt.gl, opt.width, opt.height);
  rgba_.resize(static_cast<std::size_t>(opt.width) * opt.height * 4);
  rgb_.resize(static_cast<std::size_t>(opt.width) * opt.height * 3);
}

void Canvas::begin(const Eigen::Matrix4d& M, bool planar, bool smooth_lines) {
  stats = FrameStats{};
  M_ = M;
  const gl::GlApi& g = ctx_->api();
  g.Viewport(0, 0, width_, height_);
  g.ClearColor(0.975f, 0.978f, 0.985f, 1.0f);
  g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  g.MatrixMode(GL_PROJECTION);
  g.LoadIdentity();
  g.MatrixMode(GL_MODELVIEW);
  g.LoadIdentity();
  g.Enable(GL_BLEND);
  g.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  if (smooth_lines) {
    g.Enable(GL_LINE_SMOOTH);
    g.Hint(GL_LINE_SMOOTH_HINT, GL_NICEST);
  } else {
    g.Disable(GL_LINE_SMOOTH);
  }
  g.EnableClientState(GL_VERTEX_ARRAY);
  g.EnableClientState(GL_COLOR_ARRAY);
  if (planar) {
    g.Disable(GL_DEPTH_TEST);
  } else {
    g.Enable(GL_DEPTH_TEST);
    g.DepthFunc(GL_LEQUAL);
  }
}

std::vector<std::uint8_t>& Canvas::read_pixels() {
  const gl::GlApi& g = ctx_->api();
  g.Finish();
  g.PixelStorei(GL_PACK_ALIGNMENT, 1);
  g.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  // GL rows run bottom-up; images top-down.
  const int w = width_, h = height_;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* __restrict src = &rgba_[static_cast<std::size_t>(h - 1 - y) * w * 4];
    std::uint8_t* __restrict dst = &rgb_[static_cast<std::size_t>(y) * w * 3];
    for (int x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return rgb_;
}

void Canvas::dashed(const Vec3& a, const Vec3& b, Colour c) {
  const auto pa = screen(a), pb = screen(b);
  const double len = (pa && pb) ? std::hypot(pa->first - pb->first, pa->second - pb->second) : 0;
  const int n = std::clamp(static_cast<int>(len / 14), 1, 200);
  for (int k = 0; k < n; ++k) {
    const double s0 = static_cast<double>(k) / n, s1 = (k + 8.0 / 14.0) / n;
    line(a + s0 * (b - a), a + s1 * (b - a), c, c);
  }
}

std::optional<std::pair<double, double>> Canvas::screen(const Vec3& p) const {
  const Eigen::Vector4d q = clip(p);
  if (q[3] <= 0) return std::nullopt;
  return std::make_pair((q[0] / q[3] + 1) / 2 * width_, (1 - q[1] / q[3]) / 2 * height_);
}

void Canvas::flush(GLenum mode, std::vector<Vertex>& buf, float line_width) {
  if (buf.empty()) return;
  const gl::GlApi& g = ctx_->api();
  g.LineWidth(line_width);
  g.VertexPointer(4, GL_FLOAT, sizeof(Vertex), &buf[0].x);
  g.ColorPointer(4, GL_FLOAT, sizeof(Vertex), &buf[0].r);
  g.DrawArrays(mode, 0, static_cast<GLsizei>(buf.size()));
  ++stats.draw_calls;
  if (mode == GL_TRIANGLES) stats.triangles += static_cast<int>(buf.size() / 3);
  if (mode == GL_LINES) stats.line_vertices += static_cast<int>(buf.size());
  buf.clear();
}

void Canvas::depth_writes(bool on) { ctx_->api().DepthMask(on ? GL_TRUE : GL_FALSE); }

void Canvas::instances(const Mesh& mesh, const std::vector<Vec3>& at, const std::vector<Vec3>& dims,
                       const std::vector<Colour>& col, bool outline, Colour outline_col) {
  std::vector<Vertex>& buf = outline ? lines : tris;
  const auto& verts = outline ? mesh.outline : mesh.v;
  buf.reserve(buf.size() + verts.size() * at.size());
  const Eigen::Matrix<double, 4, 3> L = M_.block<4, 3>(0, 0);
  for (std::size_t k = 0; k < at.size(); ++k) {
    const Eigen::Vector4d b = clip(at[k]);
    const Eigen::Matrix<float, 4, 3> A = (L * dims[k].asDiagonal()).cast<float>();
    const Eigen::Vector4f bf = b.cast<float>();
    const Colour c = outline ? outline_col : col[k];
    for (std::size_t v = 0; v < verts.size(); ++v) {
      const Eigen::Vector4f q = bf + A * verts[v];
      const float s = outline ? 1.0f : mesh.shade[v];
      buf.push_back({q[0], q[1], q[2], q[3], c.r * s, c.g * s, c.b * s, c.a});
    }
  }
}

void Canvas::bodies(const Scene& scene, const std::vector<int>& who, const std::vector<Vec3>& p,
                    const std::vector<Colour>& col, bool outlines) {
  const double ppm = scene.px_per_m();
  // One batch per primitive shape, and one per mesh file.
  std::vector<std::pair<Shape, std::string>> batches = {
      {Shape::cylinder, ""}, {Shape::sphere, ""}, {Shape::box, ""}};
  for (const BodyClass& c : scene.classes) {
    if (c.shape == Shape::mesh &&
        std::find(batches.begin(), batches.end(), std::make_pair(Shape::mesh, c.mesh)) == batches.end()) {
      batches.emplace_back(Shape::mesh, c.mesh);
    }
  }
  for (const auto& [shape, mesh_file] : batches) {
    at_.clear();
    dims_.clear();
    cols_.clear();
    double rmax = 0;
    for (int i : who) {
      const BodyClass& c = scene.classes[scene.class_of[i]];
      if (c.shape != shape || c.mesh != mesh_file) continue;
      at_.push_back(p[i]);
      dims_.push_back(c.dims);
      cols_.push_back(col[i]);
      rmax = std::max(rmax, scene.bounding[i]);
    }
    if (at_.empty()) continue;
    const double rpx = rmax * ppm;
    if (rpx < kPointRadius) {
      for (std::size_t k = 0; k < at_.size(); ++k) push(points, at_[k], cols_[k]);
      const gl::GlApi& g = ctx_->api();
      g.PointSize(static_cast<float>(std::max(2.0, std::round(2 * rpx))));
      flush(GL_POINTS, points);
      continue;
    }
    const Mesh& mesh = shape == Shape::mesh ? meshes_.get_file(mesh_file)
                                            : meshes_.get(shape, scene.planar, level_of_detail(rpx));
    instances(mesh, at_, dims_, cols_, false, {});
    flush(GL_TRIANGLES, tris);
    if (outlines && rpx >= 4 && !mesh.outline.empty()) {
      instances(mesh, at_, dims_, cols_, true, {0.1f, 0.1f, 0.12f, cols_.front().a < 1 ? 0.6f * cols_.front().a * 2 : 0.9f});
      flush(GL_LINES, lines, rpx >= 12 ? 1.5f : 1.0f);
    }
  }
}

}  // namespace bfsim::render
