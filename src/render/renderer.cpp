// Draws a recorded run: ground grid (and axes in 3-D), target ghosts, fading trails, the
// neighbour graph (the bearings being measured), the robots as their collision shapes, then —
// on the CPU, after readback — robot names and a heads-up overlay in DejaVu Sans.
#include "bfsim/render/renderer.hpp"

#include <Eigen/Geometry>
#include <stb/stb_truetype.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bfsim/sim/clearance.hpp"
#include "bfsim/spec/error.hpp"
#include "render/gl_context.hpp"

namespace bfsim {

namespace fs = std::filesystem;

Rgb leader_colour() { return {31, 119, 180}; }    // blue
Rgb follower_colour() { return {255, 127, 14}; }  // orange


// ---- text ----------------------------------------------------------------------------------

namespace {

const char* font_path() {
  if (const char* env = std::getenv("BFSIM_FONT")) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

// ASCII 32..126 baked at one pixel height into an alpha atlas.
class Font {
 public:
  // The atlas grows (512, 1024, ... 4096 px square) until the glyphs fit: --height 4320 draws
  // 120 px text. Sizes that fit in 512 px bake exactly as before.
  Font(const std::vector<unsigned char>& ttf, float pixel_height) {
    for (kSize = 512; kSize <= 4096; kSize *= 2) {
      atlas_.assign(static_cast<std::size_t>(kSize) * kSize, 0);
      if (stbtt_BakeFontBitmap(ttf.data(), 0, pixel_height, atlas_.data(), kSize, kSize, 32, 95,
                               chars_.data()) > 0) {
        height_ = pixel_height;
        return;
      }
    }
    throw std::runtime_error("the font does not fit the glyph atlas");
  }
  float height() const { return height_; }

  float width(const std::string& s) const {
    float x = 0, y = 0;
    for (unsigned char c : s) {
      if (c < 32 || c > 126) continue;
      stbtt_aligned_quad q;
      stbtt_GetBakedQuad(chars_.data(), kSize, kSize, c - 32, &x, &y, &q, 1);
    }
    return x;
  }

  // Alpha-blends text with its baseline at (x, y) into an RGB image.
  void draw(std::vector<std::uint8_t>& img, int w, int h, float x, float y, const std::string& s,
            Rgb col) const {
    for (unsigned char c : s) {
      if (c < 32 || c > 126) continue;
      stbtt_aligned_quad q;
      stbtt_GetBakedQuad(chars_.data(), kSize, kSize, c - 32, &x, &y, &q, 1);
      const int x0 = static_cast<int>(q.x0), y0 = static_cast<int>(q.y0);
      const int gw = static_cast<int>(q.x1 - q.x0), gh = static_cast<int>(q.y1 - q.y0);
      const int u0 = static_cast<int>(q.s0 * static_cast<float>(kSize) + 0.5f),
                v0 = static_cast<int>(q.t0 * static_cast<float>(kSize) + 0.5f);
      for (int r = 0; r < gh; ++r) {
        const int py = y0 + r;
        if (py < 0 || py >= h) continue;
        for (int k = 0; k < gw; ++k) {
          const int px = x0 + k;
          if (px < 0 || px >= w) continue;
          const int a = atlas_[(v0 + r) * kSize + u0 + k];
          if (a == 0) continue;
          std::uint8_t* p = &img[(static_cast<std::size_t>(py) * w + px) * 3];
          p[0] = static_cast<std::uint8_t>((col.r * a + p[0] * (255 - a)) / 255);
          p[1] = static_cast<std::uint8_t>((col.g * a + p[1] * (255 - a)) / 255);
          p[2] = static_cast<std::uint8_t>((col.b * a + p[2] * (255 - a)) / 255);
        }
      }
    }
  }

 private:
  int kSize = 512;  // atlas side [px]
  std::vector<unsigned char> atlas_;
  std::array<stbtt_bakedchar, 95> chars_{};
  float height_ = 0;
};

std::vector<unsigned char> read_font() {
  std::ifstream in(font_path(), std::ios::binary);
  if (!in) {
    throw std::runtime_error(std::string("font ") + font_path() +
                             " not found: install fonts-dejavu-core (or set BFSIM_FONT)");
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void fill_rect(std::vector<std::uint8_t>& img, int w, int h, int x0, int y0, int x1, int y1,
               Rgb c, int alpha) {
  for (int y = std::max(0, y0); y < std::min(h, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(w, x1); ++x) {
      std::uint8_t* p = &img[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>((c.r * alpha + p[0] * (255 - alpha)) / 255);
      p[1] = static_cast<std::uint8_t>((c.g * alpha + p[1] * (255 - alpha)) / 255);
      p[2] = static_cast<std::uint8_t>((c.b * alpha + p[2] * (255 - alpha)) / 255);
    }
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Vertex {
  float x, y, z, w, r, g, b, a;
};

struct Colour {
  float r, g, b, a;
};

Colour colour(Rgb c, float a = 1.0f) { return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, a}; }

double nice_step(double extent) {
  const double raw = extent / 12;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

}  // namespace

// ---- renderer ------------------------------------------------------------------------------

struct Renderer::Impl {
  const RecordedRun& run;
  RenderOptions opt;
  std::unique_ptr<gl::Context> ctx;
  Font hud_font, name_font;
  std::vector<std::uint8_t> rgba, rgb;
  std::vector<Vertex> tris, lines;
  bool planar = true;
  Vec3 centre = Vec3::Zero();
  double half_x = 1, half_y = 1;  // 2-D orthographic half extents [m]
  double dist = 10, radius_scene = 1, ground_z = 0;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();

  Impl(const RecordedRun& r, const RenderOptions& o, const std::vector<unsigned char>& ttf)
      : run(r),
        opt(o),
        hud_font(ttf, std::max(11.0f, static_cast<float>(o.height) / 36)),
        name_font(ttf, std::max(10.0f, static_cast<float>(o.height) / 48)) {
    ctx = gl::create_context(opt.gl, opt.width, opt.height);
    rgba.resize(static_cast<std::size_t>(opt.width) * opt.height * 4);
    rgb.resize(static_cast<std::size_t>(opt.width) * opt.height * 3);
    planar = r.scenario.dimension == 2 && opt.view != "three-quarter" && opt.view != "orbit";
    if (opt.view == "auto") planar = r.scenario.dimension == 2;
    if (opt.view == "top") planar = true;
    frame_scene();
  }

  // Frames the starts, targets and every recorded position.
  void frame_scene() {
    lo = Vec3::Constant(1e300);
    hi = Vec3::Constant(-1e300);
    auto grow = [&](const Vec3& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    };
    for (const RobotSpec& rs : run.scenario.robots) {
      grow(rs.start_W);
      grow(rs.target_W);
    }
    for (const auto& frame : run.p_W) {
      for (const Vec3& p : frame) grow(p);
    }
    const double r = run.scenario.collision.radius;
    lo -= Vec3::Constant(r);
    hi += Vec3::Constant(r);
    centre = (lo + hi) / 2;
    const double aspect = static_cast<double>(opt.width) / opt.height;
    half_x = (hi.x() - lo.x()) / 2 * 1.15 + r;
    half_y = (hi.y() - lo.y()) / 2 * 1.15 + r;
    if (half_x / half_y < aspect) {
      half_x = half_y * aspect;
    } else {
      half_y = half_x / aspect;
    }
    // Keep the top fifth of the frame for the heads-up display: the scene sits below it.
    half_y /= 0.8;
    half_x = std::max(half_x, half_y * aspect);
    centre.y() += 0.2 * half_y;
    half_x /= opt.zoom;
    half_y /= opt.zoom;
    radius_scene = std::max((hi - lo).norm() / 2, 4 * r);
    dist = radius_scene / std::sin(20.0 * M_PI / 180.0) * 1.05 / opt.zoom;
    ground_z = lo.z() - 0.5 * r;
  }

  // World point -> clip coordinates (x, y, z, w) for the current camera.
  Eigen::Vector4d clip(const Vec3& p, double t) const {
    if (planar) {
      return {(p.x() - centre.x()) / half_x, (p.y() - centre.y()) / half_y, 0.0, 1.0};
    }
    const double az = (opt.view == "orbit" ? 2 * M_PI * t / std::max(run.end_time(), 1e-9) : 0.0) +
                      M_PI / 4 - M_PI / 2;
    const double el = 30.0 * M_PI / 180.0;
    const Vec3 eye = centre + dist * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Vec3 f = (centre - eye).normalized();
    const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
    const Vec3 u = s.cross(f);
    const Vec3 q = p - eye;
    const double xe = s.dot(q), ye = u.dot(q), ze = -f.dot(q);  // eye space, looking down -z
    const double fov = 40.0 * M_PI / 180.0;
    const double fy = 1.0 / std::tan(fov / 2), fx = fy * opt.height / opt.width;
    const double n = dist / 20, fa = dist * 4;
    return {fx * xe, fy * ye, (fa + n) / (n - fa) * ze + 2 * fa * n / (n - fa), -ze};
  }

  void push(std::vector<Vertex>& buf, const Vec3& p, Colour c, double t) const {
    const Eigen::Vector4d q = clip(p, t);
    buf.push_back({static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
                   static_cast<float>(q[3]), c.r, c.g, c.b, c.a});
  }
  void line(const Vec3& a, const Vec3& b, Colour ca, Colour cb, double t) {
    push(lines, a, ca, t);
    push(lines, b, cb, t);
  }

  void disc(const Vec3& c, double r, Colour fill, double t) {
    const int seg = 40;
    for (int k = 0; k < seg; ++k) {
      const double a0 = 2 * M_PI * k / seg, a1 = 2 * M_PI * (k + 1) / seg;
      push(tris, c, fill, t);
      push(tris, c + r * Vec3(std::cos(a0), std::sin(a0), 0), fill, t);
      push(tris, c + r * Vec3(std::cos(a1), std::sin(a1), 0), fill, t);
    }
  }
  void circle(const Vec3& c, double r, Colour col, double t) {
    const int seg = 40;
    for (int k = 0; k < seg; ++k) {
      const double a0 = 2 * M_PI * k / seg, a1 = 2 * M_PI * (k + 1) / seg;
      line(c + r * Vec3(std::cos(a0), std::sin(a0), 0), c + r * Vec3(std::cos(a1), std::sin(a1), 0), col, col, t);
    }
  }
  void sphere(const Vec3& c, double r, Colour base, double t) {
    const int nl = 12, nm = 20;
    const Vec3 light = Vec3(0.4, 0.3, 0.85).normalized();
    auto vert = [&](int i, int j) {
      const double th = M_PI * i / nl, ph = 2 * M_PI * j / nm;
      const Vec3 n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      const float shade = static_cast<float>(0.35 + 0.65 * std::max(0.0, n.dot(light)));
      push(tris, c + r * n, {base.r * shade, base.g * shade, base.b * shade, base.a}, t);
    };
    for (int i = 0; i < nl; ++i) {
      for (int j = 0; j < nm; ++j) {
        vert(i, j), vert(i + 1, j), vert(i + 1, j + 1);
        vert(i, j), vert(i + 1, j + 1), vert(i, j + 1);
      }
    }
  }

  void flush(GLenum mode, std::vector<Vertex>& buf, float line_width = 1.5f) {
    if (buf.empty()) return;
    const gl::GlApi& g = ctx->api();
    g.LineWidth(line_width);
    g.VertexPointer(4, GL_FLOAT, sizeof(Vertex), &buf[0].x);
    g.ColorPointer(4, GL_FLOAT, sizeof(Vertex), &buf[0].r);
    g.DrawArrays(mode, 0, static_cast<GLsizei>(buf.size()));
    buf.clear();
  }

  void grid(double t) {
    const Colour c{0.82f, 0.84f, 0.87f, 1.0f};
    if (planar) {
      const double step = nice_step(2 * std::max(half_x, half_y));
      const double x0 = std::floor((centre.x() - half_x) / step) * step;
      const double y0 = std::floor((centre.y() - half_y) / step) * step;
      for (double x = x0; x <= centre.x() + half_x; x += step) {
        line({x, centre.y() - half_y, 0}, {x, centre.y() + half_y, 0}, c, c, t);
      }
      for (double y = y0; y <= centre.y() + half_y; y += step) {
        line({centre.x() - half_x, y, 0}, {centre.x() + half_x, y, 0}, c, c, t);
      }
      return;
    }
    const double ext = radius_scene * 1.3;
    const double step = nice_step(2 * ext);
    const double x0 = std::floor((centre.x() - ext) / step) * step, y0 = std::floor((centre.y() - ext) / step) * step;
    for (double x = x0; x <= centre.x() + ext; x += step) {
      line({x, y0, ground_z}, {x, centre.y() + ext, ground_z}, c, c, t);
    }
    for (double y = y0; y <= centre.y() + ext; y += step) {
      line({x0, y, ground_z}, {centre.x() + ext, y, ground_z}, c, c, t);
    }
    const double len = step * 2;
    const Vec3 o(x0, y0, ground_z);
    line(o, o + Vec3(len, 0, 0), {0.85f, 0.2f, 0.2f, 1}, {0.85f, 0.2f, 0.2f, 1}, t);
    line(o, o + Vec3(0, len, 0), {0.2f, 0.65f, 0.2f, 1}, {0.2f, 0.65f, 0.2f, 1}, t);
    line(o, o + Vec3(0, 0, len), {0.2f, 0.3f, 0.9f, 1}, {0.2f, 0.3f, 0.9f, 1}, t);
  }

  // Target formation as translucent ghosts (3-D: depth writes off, drawn last).
  void ghosts(double t) {
    const gl::GlApi& g = ctx->api();
    const Scenario& sc = run.scenario;
    const double r = sc.collision.radius;
    if (!planar) g.DepthMask(GL_FALSE);
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role == Role::leader) continue;
      const Colour ghost = colour(follower_colour(), 0.28f);
      if (planar) {
        disc(sc.robots[i].target_W, r, ghost, t);
        circle(sc.robots[i].target_W, r, colour(follower_colour(), 0.6f), t);
      } else {
        sphere(sc.robots[i].target_W, r, ghost, t);
      }
    }
    flush(GL_TRIANGLES, tris);
    flush(GL_LINES, lines, 1.0f);
    if (!planar) g.DepthMask(GL_TRUE);
  }

  const std::vector<std::uint8_t>& draw(double t) {
    const gl::GlApi& g = ctx->api();
    const Scenario& sc = run.scenario;
    const double r = sc.collision.radius;
    const std::vector<Vec3> p = run.positions_at(t);

    g.Viewport(0, 0, opt.width, opt.height);
    g.ClearColor(0.975f, 0.978f, 0.985f, 1.0f);
    g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    g.MatrixMode(GL_PROJECTION);
    g.LoadIdentity();
    g.MatrixMode(GL_MODELVIEW);
    g.LoadIdentity();
    g.Enable(GL_BLEND);
    g.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    g.Enable(GL_LINE_SMOOTH);
    g.Hint(GL_LINE_SMOOTH_HINT, GL_NICEST);
    g.EnableClientState(GL_VERTEX_ARRAY);
    g.EnableClientState(GL_COLOR_ARRAY);
    if (planar) {
      g.Disable(GL_DEPTH_TEST);
    } else {
      g.Enable(GL_DEPTH_TEST);
      g.DepthFunc(GL_LEQUAL);
    }

    grid(t);
    flush(GL_LINES, lines, 1.0f);

    // Fading trails over the last trail_seconds.
    const double trail = opt.trail_seconds > 0 ? opt.trail_seconds : std::max(run.end_time() / 5, 1.0);
    const auto first = static_cast<std::size_t>(std::lower_bound(run.t.begin(), run.t.end(), t - trail) - run.t.begin());
    const auto last = static_cast<std::size_t>(std::upper_bound(run.t.begin(), run.t.end(), t) - run.t.begin());
    const std::size_t stride = std::max<std::size_t>(1, (last - std::min(first, last)) / 240);
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role == Role::leader) continue;
      const Rgb base = follower_colour();
      Vec3 prev = first < last ? run.p_W[first][i] : p[i];
      double prev_a = 0;
      for (std::size_t k = first; k < last; k += stride) {
        const double a = 0.85 * (run.t[k] - (t - trail)) / trail;
        line(prev, run.p_W[k][i], colour(base, static_cast<float>(prev_a)), colour(base, static_cast<float>(a)), t);
        prev = run.p_W[k][i];
        prev_a = a;
      }
      line(prev, p[i], colour(base, static_cast<float>(prev_a)), colour(base, 0.85f), t);
    }
    flush(GL_LINES, lines, 2.0f);

    // The neighbour graph: the bearings being measured.
    const Colour edge{0.35f, 0.4f, 0.5f, 0.45f};
    for (const Edge& e : sc.edges) line(p[e.i], p[e.j], edge, edge, t);
    flush(GL_LINES, lines, 1.5f);

    if (planar) ghosts(t);  // under the bodies in the plane

    // Robots as their collision shapes.
    for (int i = 0; i < sc.n(); ++i) {
      const bool leader = sc.robots[i].role == Role::leader;
      const Rgb base = leader ? leader_colour() : follower_colour();
      if (planar) {
        disc(p[i], r, colour(base), t);
        circle(p[i], r, {0.1f, 0.1f, 0.12f, 0.9f}, t);
      } else {
        sphere(p[i], r, colour(base), t);
      }
    }
    flush(GL_TRIANGLES, tris);
    flush(GL_LINES, lines, 1.5f);
    if (!planar) ghosts(t);  // translucent: after the opaque bodies

    g.Finish();
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    g.ReadPixels(0, 0, opt.width, opt.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    // GL rows run bottom-up; images top-down.
    const int w = opt.width, h = opt.height;
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* src = &rgba[static_cast<std::size_t>(h - 1 - y) * w * 4];
      std::uint8_t* dst = &rgb[static_cast<std::size_t>(y) * w * 3];
      for (int x = 0; x < w; ++x) {
        dst[3 * x] = src[4 * x];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
      }
    }
    overlay(t, p);
    return rgb;
  }

  std::optional<std::pair<int, int>> project(const Vec3& pw, double t) const {
    const Eigen::Vector4d q = clip(pw, t);
    if (q[3] <= 0) return std::nullopt;
    const double x = q[0] / q[3], y = q[1] / q[3];
    const int col = static_cast<int>(std::floor((x + 1) / 2 * opt.width));
    const int row = static_cast<int>(std::floor((1 - y) / 2 * opt.height));
    if (col < 0 || row < 0 || col >= opt.width || row >= opt.height) return std::nullopt;
    return std::make_pair(col, row);
  }

  void overlay(double t, const std::vector<Vec3>& p) {
    const Scenario& sc = run.scenario;
    const int w = opt.width, h = opt.height;
    // Robot names beside their bodies.
    for (int i = 0; i < sc.n(); ++i) {
      const auto px = project(p[i], t);
      if (!px) continue;
      const auto edge_px = project(p[i] + Vec3(sc.collision.radius, 0, 0), t);
      const float rp = edge_px ? static_cast<float>(std::abs(edge_px->first - px->first)) : 6.0f;
      name_font.draw(rgb, w, h, static_cast<float>(px->first) + rp + 3, static_cast<float>(px->second) - rp - 2,
                     sc.robots[i].name, {40, 40, 48});
    }
    // Heads-up display.
    const std::size_t k = run.metric_index(t);
    const double sep = run.min_separation[k];
    const bool contact = run.min_clearance[k] <= contact_tolerance(sc.collision.radius);
    const bool below = sep < sc.collision.gamma;
    const std::string l1 = sc.name + "    t = " + fmt("%.2f s", t) + "    T = " + fmt("%g s", sc.controller.T);
    const std::string l2 = "||p - p*|| = " + fmt("%.4g m", run.error[k]);
    const std::string l3 = "min separation " + fmt("%.3g m", sep) + (below ? "  <  " : "  >=  ") + "gamma " +
                           fmt("%.3g m", sc.collision.gamma) + (contact ? "   CONTACT" : "");
    const float lh = hud_font.height() * 1.25f;
    const float box_w = std::max({hud_font.width(l1), hud_font.width(l2), hud_font.width(l3)}) + 24;
    fill_rect(rgb, w, h, 10, 10, 10 + static_cast<int>(box_w), 10 + static_cast<int>(lh * 3 + 14), {255, 255, 255}, 210);
    const Rgb text{25, 25, 32};
    hud_font.draw(rgb, w, h, 22, 10 + lh, l1, text);
    hud_font.draw(rgb, w, h, 22, 10 + 2 * lh, l2, text);
    hud_font.draw(rgb, w, h, 22, 10 + 3 * lh, l3, (below || contact) ? Rgb{214, 39, 40} : text);
    // Legend, bottom left.
    const float ly = static_cast<float>(h) - 16;
    fill_rect(rgb, w, h, 14, static_cast<int>(ly) - 12, 26, static_cast<int>(ly), leader_colour(), 255);
    name_font.draw(rgb, w, h, 32, ly, "leader", text);
    fill_rect(rgb, w, h, 100, static_cast<int>(ly) - 12, 112, static_cast<int>(ly), follower_colour(), 255);
    name_font.draw(rgb, w, h, 118, ly, "follower (ghost: target)", text);
  }
};

Renderer::Renderer(const RecordedRun& run, const RenderOptions& opt)
    : impl_(std::make_unique<Impl>(run, opt, read_font())) {}
Renderer::~Renderer() = default;
const std::vector<std::uint8_t>& Renderer::draw(double t) { return impl_->draw(t); }
std::optional<std::pair<int, int>> Renderer::project(const Vec3& p_W, double t) const {
  return impl_->project(p_W, t);
}
std::string Renderer::provider() const { return impl_->ctx->provider(); }
bool Renderer::multisampled() const { return impl_->ctx->multisampled(); }
std::vector<std::string> Renderer::providers() { return gl::available_providers(); }

}  // namespace bfsim
