// Draws a recorded run: ground grid (tick labels and a scale bar in 2-D; axes, labels and drop
// lines in 3-D), target ghosts, fading trails, the neighbour graph (measured bearings solid, edges
// not measured dashed), field-of-view wedges, gamma rings and contact markers, the robots as
// their collision shapes; then, on the CPU after readback, robot names (when legible), the
// heads-up display, the legend, a colour bar and the timeline of events, in DejaVu Sans.
//
// Scale: each shape class is one unit mesh (render/meshes.hpp) whose instances are transformed
// into one vertex batch and drawn with one glDrawArrays, at a level of detail chosen from its
// size on screen; the world -> clip transform is one 4x4 matrix per frame.
#include "bfsim/render/renderer.hpp"

#include <Eigen/Geometry>
#include <stb/stb_truetype.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <stdexcept>

#include "bfsim/sim/clearance.hpp"
#include "bfsim/core/error.hpp"
#include "render/gl_context.hpp"
#include "render/meshes.hpp"
#include "render/run_extras.hpp"

namespace bfsim {

namespace fs = std::filesystem;

Rgb leader_colour() { return {31, 119, 180}; }    // blue
Rgb follower_colour() { return {255, 127, 14}; }  // orange
Rgb below_gamma_colour() { return {214, 39, 40}; }
Rgb near_gamma_colour() { return {240, 170, 0}; }

Rgb class_colour(Role role, int k) {
  // Leaders in blues and purples, followers in oranges, greens and browns; never the red of a
  // pair below gamma.
  static const Rgb kLeaders[] = {{31, 119, 180}, {148, 103, 189}, {23, 190, 207}, {57, 59, 121}};
  static const Rgb kFollowers[] = {{255, 127, 14}, {44, 160, 44}, {140, 86, 75}, {188, 189, 34}, {227, 119, 194}};
  if (role == Role::leader) return kLeaders[k % 4];
  return kFollowers[k % 5];
}

Rgb colour_map(double s) {
  // viridis at 9 stops, linearly interpolated.
  static const double kStops[9][3] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},   {44, 114, 142}, {33, 145, 140},
                                      {40, 174, 128}, {94, 201, 98},  {173, 220, 48}, {253, 231, 37}};
  s = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * 8;
  const int k = std::min(7, static_cast<int>(s));
  const double f = s - k;
  auto mix = [&](int c) { return static_cast<std::uint8_t>(kStops[k][c] * (1 - f) + kStops[k + 1][c] * f + 0.5); };
  return {mix(0), mix(1), mix(2)};
}

const std::vector<std::string>& colour_modes() {
  static const std::vector<std::string> m{"role", "error", "speed", "saturation"};
  return m;
}
const std::vector<std::string>& label_modes() {
  static const std::vector<std::string> m{"auto", "all", "none"};
  return m;
}

// ---- text ----------------------------------------------------------------------------------

namespace {

const char* font_path() {
  if (const char* env = std::getenv("BFSIM_FONT")) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

// ASCII 32..126 baked once at one pixel height into an alpha atlas; text is blitted from it.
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

double nice_step(double extent, double parts = 12) {
  const double raw = extent / parts;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

// A robot's body class: role, shape and size. Robots of one class share a colour and a legend
// entry; robots of one shape share a mesh and a draw call.
struct BodyClass {
  Role role;
  Shape shape;
  Vec3 dims;  // sphere/cylinder: (r, r, height), box: edge lengths; mesh: 1 (metres in the file)
  std::string mesh;              // shape mesh: the file
  std::optional<Vec3> color;     // the robots' own `color`, RGB in [0, 1]
};

constexpr int kTrailBudget = 40000;   // line segments of all trails together, per frame
constexpr double kPointRadius = 2.5;  // [px] bodies smaller than this on screen are dots
constexpr int kMaxTrailSegments = 240;  // per robot
constexpr int kMaxLabels = 80;         // --labels auto: at most this many names

}  // namespace

// ---- renderer ------------------------------------------------------------------------------

struct Renderer::Impl {
  const RecordedRun& run;
  RenderOptions opt;
  std::unique_ptr<gl::Context> ctx;
  Font hud_font, name_font, small_font;
  std::vector<std::uint8_t> rgba, rgb;
  std::vector<Vertex> tris, lines, points;
  std::vector<Vec3> at_, dims_;      // per-frame scratch of bodies()
  std::vector<Colour> cols_;
  std::vector<double> bounding;     // [m] per robot: Scenario::bounding_radius
  render::RunExtras extras;
  render::SensingReplay replay;
  render::MeshCache meshes;
  FrameStats st;
  bool planar = true;
  Vec3 centre = Vec3::Zero();
  double half_x = 1, half_y = 1;  // 2-D orthographic half extents [m]
  double dist = 10, radius_scene = 1, ground_z = 0;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();  // world -> clip of the frame being drawn
  double M_t = -1e300;                              // the time M was made for (orbit moves)
  std::vector<BodyClass> classes;
  std::vector<int> class_of;        // robot -> class
  std::vector<Colour> robot_rgba;   // this frame's robot colours
  double metric_max = 1;            // colour bar range [0, metric_max]
  std::vector<double> event_cols;   // timeline: for reuse
  std::size_t sat_next = 0;
  double sat_t = -1e300;
  std::vector<char> saturated;      // per robot, replayed from events.csv
  double r_max = 0;                 // [m] largest bounding radius

  Impl(const RecordedRun& r, const RenderOptions& o, const std::vector<unsigned char>& ttf)
      : run(r),
        opt(o),
        hud_font(ttf, std::max(11.0f, static_cast<float>(o.height) / 36)),
        name_font(ttf, std::max(10.0f, static_cast<float>(o.height) / 48)),
        small_font(ttf, std::max(9.0f, static_cast<float>(o.height) / 60)),
        extras(render::load_run_extras(r.dir, r.scenario)),
        replay(&extras.sensing) {
    ctx = gl::create_context(opt.gl, opt.width, opt.height);
    rgba.resize(static_cast<std::size_t>(opt.width) * opt.height * 4);
    rgb.resize(static_cast<std::size_t>(opt.width) * opt.height * 3);
    planar = r.scenario.dimension == 2 && opt.view != "three-quarter" && opt.view != "orbit";
    if (opt.view == "auto") planar = r.scenario.dimension == 2;
    if (opt.view == "top") planar = true;
    const Scenario& sc = run.scenario;
    for (int i = 0; i < sc.n(); ++i) bounding.push_back(sc.bounding_radius(i));
    for (double b : bounding) r_max = std::max(r_max, b);
    make_classes();
    frame_scene();
    saturated.assign(static_cast<std::size_t>(sc.n()), 0);
    metric_range();
  }

  // ---- set-up ----

  void make_classes() {
    const Scenario& sc = run.scenario;
    class_of.resize(static_cast<std::size_t>(sc.n()));
    for (int i = 0; i < sc.n(); ++i) {
      const Shape s = sc.shape_of(i);
      const Vec3 dims = s == Shape::box ? sc.box_size_of(i)
                        : s == Shape::mesh ? Vec3::Ones()
                        : s == Shape::cylinder
                            ? Vec3(sc.radius_of(i), sc.radius_of(i), sc.cylinder_height_of(i))
                            : Vec3::Constant(sc.radius_of(i));
      const std::string mesh = s == Shape::mesh && sc.robots[i].mesh ? *sc.robots[i].mesh : "";
      const std::optional<Vec3>& color = sc.robots[i].color;
      int k = 0;
      for (; k < static_cast<int>(classes.size()); ++k) {
        const BodyClass& c = classes[k];
        if (c.role == sc.robots[i].role && c.shape == s && (c.dims - dims).norm() <= 1e-12 && c.mesh == mesh &&
            c.color == color) {
          break;
        }
      }
      if (k == static_cast<int>(classes.size())) classes.push_back({sc.robots[i].role, s, dims, mesh, color});
      class_of[i] = k;
    }
  }

  // The colour of class k: the k-th class of its role gets that role's k-th colour.
  Rgb colour_of_class(int k) const {
    if (const auto& c = classes[k].color) {  // the scenario's own colour
      const auto byte = [](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
      return {byte(c->x()), byte(c->y()), byte(c->z())};
    }
    int nth = 0;
    for (int j = 0; j < k; ++j) nth += classes[j].role == classes[k].role && !classes[j].color;
    return class_colour(classes[k].role, nth);
  }

  void metric_range() {
    const Scenario& sc = run.scenario;
    metric_max = 1;
    if (opt.color == "error") {
      double m = 0;
      for (std::size_t k = 0; k < run.p_W.size(); ++k) {
        const auto& frame = run.p_W[k];
        const bool moving = k < run.p_star_W.size();  // p*(t) of moving leaders (targets.csv)
        for (int i = 0; i < sc.n(); ++i) {
          m = std::max(m, (frame[i] - (moving ? run.p_star_W[k][i] : sc.robots[i].target_W)).norm());
        }
      }
      metric_max = m > 0 ? m : 1;
    } else if (opt.color == "speed") {
      double m = 0;
      for (std::size_t k = 1; k < run.t.size(); ++k) {
        const double dt = run.t[k] - run.t[k - 1];
        if (!(dt > 0)) continue;
        for (int i = 0; i < sc.n(); ++i) m = std::max(m, (run.p_W[k][i] - run.p_W[k - 1][i]).norm() / dt);
      }
      metric_max = m > 0 ? m : 1;
    }
  }

  // Frames the starts, targets and every recorded position, below the heads-up display and
  // above the timeline.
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
    const double r = std::max(run.scenario.collision.radius, r_max);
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
    // The top fifth of the frame holds the heads-up display, the bottom 12 % the legend and the
    // timeline: the scene sits between, in normalised y [-0.76, 0.6].
    half_y /= 0.68;
    half_x = std::max(half_x, half_y * aspect);
    centre.y() += 0.08 * half_y;
    half_x /= opt.zoom;
    half_y /= opt.zoom;
    radius_scene = std::max((hi - lo).norm() / 2, 4 * r);
    dist = radius_scene / std::sin(20.0 * M_PI / 180.0) * 1.05 / opt.zoom;
    ground_z = lo.z() - 0.5 * r;
  }

  // ---- camera ----

  Eigen::Matrix4d camera(double t) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    if (planar) {
      m(0, 0) = 1 / half_x;
      m(0, 3) = -centre.x() / half_x;
      m(1, 1) = 1 / half_y;
      m(1, 3) = -centre.y() / half_y;
      m(3, 3) = 1;
      return m;
    }
    const double az = (opt.view == "orbit" ? 2 * M_PI * t / std::max(run.end_time(), 1e-9) : 0.0) +
                      M_PI / 4 - M_PI / 2;
    const double el = 30.0 * M_PI / 180.0;
    const Vec3 eye = centre + dist * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Vec3 f = (centre - eye).normalized();
    const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
    const Vec3 u = s.cross(f);
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();  // eye space, looking down -z
    view.block<1, 3>(0, 0) = s.transpose();
    view.block<1, 3>(1, 0) = u.transpose();
    view.block<1, 3>(2, 0) = -f.transpose();
    view(0, 3) = -s.dot(eye);
    view(1, 3) = -u.dot(eye);
    view(2, 3) = f.dot(eye);
    const double fov = 40.0 * M_PI / 180.0;
    const double fy = 1.0 / std::tan(fov / 2), fx = fy * opt.height / opt.width;
    const double n = dist / 20, fa = dist * 4;
    Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
    proj(0, 0) = fx;
    proj(1, 1) = fy;
    proj(2, 2) = (fa + n) / (n - fa);
    proj(2, 3) = 2 * fa * n / (n - fa);
    proj(3, 2) = -1;
    return proj * view;
  }

  void set_camera(double t) {
    M = camera(t);
    M_t = t;
  }

  Eigen::Vector4d clip(const Vec3& p) const { return M * p.homogeneous(); }

  // [px per m] at the scene centre (2-D: exact).
  double px_per_m() const {
    if (planar) return opt.width / (2 * half_x);
    const double fy = 1.0 / std::tan(20.0 * M_PI / 180.0);
    return opt.height / 2.0 * fy / dist;
  }

  // ---- vertex batches ----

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
  void dashed(const Vec3& a, const Vec3& b, Colour c) {
    const auto pa = screen(a), pb = screen(b);
    const double len = (pa && pb) ? std::hypot(pa->first - pb->first, pa->second - pb->second) : 0;
    const int n = std::clamp(static_cast<int>(len / 14), 1, 200);
    for (int k = 0; k < n; ++k) {
      const double s0 = static_cast<double>(k) / n, s1 = (k + 8.0 / 14.0) / n;
      line(a + s0 * (b - a), a + s1 * (b - a), c, c);
    }
  }
  std::optional<std::pair<double, double>> screen(const Vec3& p) const {
    const Eigen::Vector4d q = clip(p);
    if (q[3] <= 0) return std::nullopt;
    return std::make_pair((q[0] / q[3] + 1) / 2 * opt.width, (1 - q[1] / q[3]) / 2 * opt.height);
  }

  void flush(GLenum mode, std::vector<Vertex>& buf, float line_width = 1.5f) {
    if (buf.empty()) return;
    const gl::GlApi& g = ctx->api();
    g.LineWidth(line_width);
    g.VertexPointer(4, GL_FLOAT, sizeof(Vertex), &buf[0].x);
    g.ColorPointer(4, GL_FLOAT, sizeof(Vertex), &buf[0].r);
    g.DrawArrays(mode, 0, static_cast<GLsizei>(buf.size()));
    ++st.draw_calls;
    if (mode == GL_TRIANGLES) st.triangles += static_cast<int>(buf.size() / 3);
    if (mode == GL_LINES) st.line_vertices += static_cast<int>(buf.size());
    buf.clear();
  }

  // Instances of one unit mesh: robot k of `who` at centre[k], scaled by dims[k], coloured
  // col[k] (times the mesh's shade). One batch, appended to `tris` (or `lines` for outlines).
  void instances(const render::Mesh& mesh, const std::vector<Vec3>& at, const std::vector<Vec3>& dims,
                 const std::vector<Colour>& col, bool outline, Colour outline_col) {
    std::vector<Vertex>& buf = outline ? lines : tris;
    const auto& verts = outline ? mesh.outline : mesh.v;
    buf.reserve(buf.size() + verts.size() * at.size());
    const Eigen::Matrix<double, 4, 3> L = M.block<4, 3>(0, 0);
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

  // Bodies (or their target ghosts) of the robots in `who`: one draw call per shape class.
  // Bodies under kPointRadius px across are square dots (one vertex each, GL points).
  void bodies(const std::vector<int>& who, const std::vector<Vec3>& p, const std::vector<Colour>& col,
              bool outlines) {
    const double ppm = px_per_m();
    // One batch per primitive shape, and one per mesh file.
    std::vector<std::pair<Shape, std::string>> batches = {
        {Shape::cylinder, ""}, {Shape::sphere, ""}, {Shape::box, ""}};
    for (const BodyClass& c : classes) {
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
        const BodyClass& c = classes[class_of[i]];
        if (c.shape != shape || c.mesh != mesh_file) continue;
        at_.push_back(p[i]);
        dims_.push_back(c.dims);
        cols_.push_back(col[i]);
        rmax = std::max(rmax, bounding[i]);
      }
      if (at_.empty()) continue;
      const double rpx = rmax * ppm;
      if (rpx < kPointRadius) {
        for (std::size_t k = 0; k < at_.size(); ++k) push(points, at_[k], cols_[k]);
        const gl::GlApi& g = ctx->api();
        g.PointSize(static_cast<float>(std::max(2.0, std::round(2 * rpx))));
        flush(GL_POINTS, points);
        continue;
      }
      const render::Mesh& mesh = shape == Shape::mesh ? meshes.get_file(mesh_file)
                                                      : meshes.get(shape, planar, render::level_of_detail(rpx));
      instances(mesh, at_, dims_, cols_, false, {});
      flush(GL_TRIANGLES, tris);
      if (outlines && rpx >= 4 && !mesh.outline.empty()) {
        instances(mesh, at_, dims_, cols_, true, {0.1f, 0.1f, 0.12f, cols_.front().a < 1 ? 0.6f * cols_.front().a * 2 : 0.9f});
        flush(GL_LINES, lines, rpx >= 12 ? 1.5f : 1.0f);
      }
    }
  }

  // ---- per-frame data ----

  void replay_saturation(double t) {
    if (t < sat_t) {
      sat_next = 0;
      std::fill(saturated.begin(), saturated.end(), 0);
    }
    sat_t = t;
    for (; sat_next < extras.events.size() && extras.events[sat_next].t <= t + 1e-9; ++sat_next) {
      const render::RunEvent& e = extras.events[sat_next];
      if (e.a < 0) continue;
      if (e.kind == "motor_saturated") saturated[e.a] = 1;
      if (e.kind == "motor_released") saturated[e.a] = 0;
    }
  }

  // One function gives every robot its colour: class colour (role and body) or a metric.
  void robot_colours(double t, const std::vector<Vec3>& p) {
    const Scenario& sc = run.scenario;
    robot_rgba.resize(static_cast<std::size_t>(sc.n()));
    if (opt.color == "saturation") replay_saturation(t);
    std::vector<Vec3> p_prev, p_next;
    double dt = 0;
    if (opt.color == "speed") {
      const double h = run.t.size() > 1 ? (run.end_time() - run.t.front()) / static_cast<double>(run.t.size() - 1) : 1;
      const double t0 = std::max(run.t.front(), t - h / 2), t1 = std::min(run.end_time(), t0 + h);
      p_prev = run.positions_at(t0);
      p_next = run.positions_at(t1);
      dt = t1 - t0;
    }
    const std::vector<Vec3> p_star = opt.color == "error" ? run.targets_at(t) : std::vector<Vec3>();
    for (int i = 0; i < sc.n(); ++i) {
      Rgb c = colour_of_class(class_of[i]);
      if (opt.color == "error") {
        c = colour_map((p[i] - p_star[i]).norm() / metric_max);
      } else if (opt.color == "speed") {
        c = colour_map(dt > 0 ? (p_next[i] - p_prev[i]).norm() / dt / metric_max : 0);
      } else if (opt.color == "saturation") {
        c = saturated[i] ? colour_map(1.0) : colour_map(0.0);
      }
      robot_rgba[i] = colour(c);
    }
  }

  struct Pair {
    int i, j;
    double sep;  // [m] centre to centre
    bool contact;
  };

  // True when metrics.csv proves that no pair is within 1.5 gamma or in contact at time t: the
  // positions are interpolated between the records around t, so a pair's separation is at least
  // the smallest recorded between them (every tick) minus twice the largest displacement.
  bool provably_apart(double t, double gamma, double tol) const {
    if (run.t.size() < 2 || run.metric_t.empty()) return false;
    const auto up = static_cast<std::size_t>(std::upper_bound(run.t.begin(), run.t.end(), t) - run.t.begin());
    const std::size_t a = up == 0 ? 0 : std::min(up - 1, run.t.size() - 2), b = a + 1;
    double moved = 0;
    for (std::size_t i = 0; i < run.p_W[a].size(); ++i) moved = std::max(moved, (run.p_W[b][i] - run.p_W[a][i]).norm());
    double sep = 1e300, clear = 1e300;
    const auto m0 = static_cast<std::size_t>(std::lower_bound(run.metric_t.begin(), run.metric_t.end(), run.t[a] - 1e-9) - run.metric_t.begin());
    std::size_t rows = 0;
    for (std::size_t k = m0; k < run.metric_t.size() && run.metric_t[k] <= run.t[b] + 1e-9; ++k, ++rows) {
      sep = std::min(sep, run.min_separation[k]);
      clear = std::min(clear, run.min_clearance[k]);
    }
    return rows >= 2 && sep - 2 * moved >= 1.5 * gamma && clear - 2 * moved > tol;
  }

  // Pairs within 1.5 gamma or in contact, by a uniform grid of cells at least that wide (O(n)
  // for a team whose bodies do not overlap).
  std::vector<Pair> near_pairs(const std::vector<Vec3>& p, double t) const {
    const Scenario& sc = run.scenario;
    const double gamma = sc.collision.gamma;
    const double tol = contact_tolerance(sc.collision.radius);
    if (provably_apart(t, gamma, tol)) return {};
    const double cell = std::max({1.5 * gamma, 2 * r_max + tol, 1e-9});
    const int n = sc.n();
    const bool flat = sc.dimension == 2;
    auto key = [&](const Vec3& q, int dx, int dy, int dz) {
      const auto c = [&](double v, int d) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) + d) & 0x1fffff; };
      return c(q.x(), dx) | c(q.y(), dy) << 21 | (flat ? 0 : c(q.z(), dz)) << 42;
    };
    std::vector<std::pair<std::uint64_t, int>> cells(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) cells[i] = {key(p[i], 0, 0, 0), i};
    std::sort(cells.begin(), cells.end());
    std::vector<Pair> out;
    const int zr = flat ? 0 : 1;
    for (int i = 0; i < n; ++i) {
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -zr; dz <= zr; ++dz) {
            const std::uint64_t k = key(p[i], dx, dy, dz);
            for (auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(k, -1));
                 it != cells.end() && it->first == k; ++it) {
              const int j = it->second;
              if (j <= i) continue;
              const double sep = (p[i] - p[j]).norm();
              const bool contact = sep <= bounding[i] + bounding[j] + tol;
              if (sep >= 1.5 * gamma && !contact) continue;
              out.push_back({i, j, sep, contact});
            }
          }
    }
    return out;
  }

  // ---- scene parts ----

  void grid() {
    const Colour c{0.82f, 0.84f, 0.87f, 1.0f};
    if (planar) {
      const double step = nice_step(2 * std::max(half_x, half_y));
      const double x0 = std::floor((centre.x() - half_x) / step) * step;
      const double y0 = std::floor((centre.y() - half_y) / step) * step;
      for (double x = x0; x <= centre.x() + half_x; x += step) {
        line({x, centre.y() - half_y, 0}, {x, centre.y() + half_y, 0}, c, c);
      }
      for (double y = y0; y <= centre.y() + half_y; y += step) {
        line({centre.x() - half_x, y, 0}, {centre.x() + half_x, y, 0}, c, c);
      }
      return;
    }
    const double ext = radius_scene * 1.3;
    const double step = nice_step(2 * ext);
    const double x0 = std::floor((centre.x() - ext) / step) * step, y0 = std::floor((centre.y() - ext) / step) * step;
    for (double x = x0; x <= centre.x() + ext; x += step) {
      line({x, y0, ground_z}, {x, centre.y() + ext, ground_z}, c, c);
    }
    for (double y = y0; y <= centre.y() + ext; y += step) {
      line({x0, y, ground_z}, {centre.x() + ext, y, ground_z}, c, c);
    }
    const double len = step * 2;
    const Vec3 o(x0, y0, ground_z);
    line(o, o + Vec3(len, 0, 0), {0.85f, 0.2f, 0.2f, 1}, {0.85f, 0.2f, 0.2f, 1});
    line(o, o + Vec3(0, len, 0), {0.2f, 0.65f, 0.2f, 1}, {0.2f, 0.65f, 0.2f, 1});
    line(o, o + Vec3(0, 0, len), {0.2f, 0.3f, 0.9f, 1}, {0.2f, 0.3f, 0.9f, 1});
  }

  // The 3-D axes' origin, length and step (for their labels).
  void axes_frame(Vec3& o, double& len) const {
    const double ext = radius_scene * 1.3;
    const double step = nice_step(2 * ext);
    o = Vec3(std::floor((centre.x() - ext) / step) * step, std::floor((centre.y() - ext) / step) * step, ground_z);
    len = step * 2;
  }

  // Fading trails, over the last trail_seconds (0: the whole run), within a vertex budget.
  void trails(double t, const std::vector<Vec3>& p) {
    const Scenario& sc = run.scenario;
    std::vector<int> movers;
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role == Role::follower) movers.push_back(i);
    }
    if (movers.empty() || run.t.empty()) return;
    const double trail = opt.trail_seconds > 0 ? opt.trail_seconds : std::max(run.end_time() - run.t.front(), 1e-9);
    const double from = t - trail;
    const auto first = static_cast<std::size_t>(std::lower_bound(run.t.begin(), run.t.end(), from) - run.t.begin());
    const auto last = static_cast<std::size_t>(std::upper_bound(run.t.begin(), run.t.end(), t) - run.t.begin());
    const int per_robot = std::clamp(kTrailBudget / static_cast<int>(movers.size()), 4, kMaxTrailSegments);
    const std::size_t span = last > first ? last - first : 0;
    const std::size_t stride = std::max<std::size_t>(1, (span + per_robot - 1) / per_robot);
    lines.reserve(lines.size() + movers.size() * 2 * (span / stride + 2));
    for (int i : movers) {
      const Colour base = robot_rgba[i];
      auto faded = [&](double a) { return Colour{base.r, base.g, base.b, static_cast<float>(a)}; };
      Vec3 prev = first < last ? run.p_W[first][i] : p[i];
      double prev_a = 0;
      for (std::size_t k = first; k < last; k += stride) {
        const double a = 0.85 * (run.t[k] - from) / trail;
        line(prev, run.p_W[k][i], faded(prev_a), faded(a));
        prev = run.p_W[k][i];
        prev_a = a;
      }
      line(prev, p[i], faded(prev_a), faded(0.85));
    }
    flush(GL_LINES, lines, sc.n() > 200 ? 1.0f : 2.0f);
  }

  // The graph: edges with a bearing measured now solid, the others dashed and faint; edges a
  // switching sensor added (not in the graph) solid purple.
  void graph_edges(double t, const std::vector<Vec3>& p) {
    const Scenario& sc = run.scenario;
    // Dense graphs (edges a few pixels long) fade so that the bodies stay visible.
    const float fade = static_cast<float>(std::clamp(typical_edge_m() * px_per_m() / 24, 0.3, 1.0));
    const Colour measured{0.30f, 0.35f, 0.45f, 0.75f * fade}, hidden{0.45f, 0.48f, 0.55f, 0.55f * fade},
        switched{0.58f, 0.40f, 0.74f, 0.85f * fade};
    const float wide = sc.n() > 200 ? 1.0f : 1.5f;
    if (!extras.has_sensing) {
      for (const Edge& e : sc.edges) line(p[e.i], p[e.j], measured, measured);
      st.measured_edges = static_cast<int>(sc.edges.size());
      flush(GL_LINES, lines, wide);
      return;
    }
    std::map<std::pair<int, int>, bool> seen;  // undirected pair -> measured in some direction
    for (const render::EdgeStatus& s : replay.at(t)) {
      const auto key = std::minmax(s.robot, s.neighbour);
      bool& v = seen[{key.first, key.second}];
      v = v || s.visible;
    }
    std::vector<std::pair<int, int>> graph;
    for (const Edge& e : sc.edges) {
      const auto key = std::minmax(e.i, e.j);
      graph.emplace_back(key.first, key.second);
      const auto it = seen.find({key.first, key.second});
      if (it != seen.end() && it->second) {
        line(p[e.i], p[e.j], measured, measured);
        ++st.measured_edges;
      }
    }
    flush(GL_LINES, lines, wide);
    std::sort(graph.begin(), graph.end());
    for (const auto& [ij, vis] : seen) {
      if (vis && !std::binary_search(graph.begin(), graph.end(), ij)) {
        line(p[ij.first], p[ij.second], switched, switched);
        ++st.switched_edges;
      }
    }
    flush(GL_LINES, lines, wide);
    for (const Edge& e : sc.edges) {
      const auto key = std::minmax(e.i, e.j);
      const auto it = seen.find({key.first, key.second});
      if (it == seen.end() || !it->second) {
        dashed(p[e.i], p[e.j], hidden);
        ++st.hidden_edges;
      }
    }
    flush(GL_LINES, lines, 1.0f);
  }

  // [m] median length of the graph's edges in the target formation (0 without edges).
  double typical_edge_m() {
    if (edge_m_ >= 0) return edge_m_;
    std::vector<double> len;
    for (const Edge& e : run.scenario.edges) len.push_back((run.scenario.robots[e.i].target_W - run.scenario.robots[e.j].target_W).norm());
    edge_m_ = 0;
    if (!len.empty()) {
      std::nth_element(len.begin(), len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2), len.end());
      edge_m_ = len[len.size() / 2];
    }
    return edge_m_;
  }
  double edge_m_ = -1;

  // Field-of-view wedges of the followers' cameras when the view is limited (2-D views).
  void fov_wedges(const std::vector<Vec3>& p) {
    const Scenario& sc = run.scenario;
    const double fov = sc.sensing.fov_deg * M_PI / 180;
    if (!planar || !(sc.sensing.fov_deg < 360)) return;
    const double reach = std::min(sc.sensing.range_max, std::max(4 * r_max, 0.12 * 2 * half_y));
    const int seg = 24;
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role != Role::follower) continue;
      const Vec3 h = sc.robots[i].heading.value_or(Vec3::UnitX());
      const double a0 = std::atan2(h.y(), h.x()) - fov / 2;
      const Colour fill{robot_rgba[i].r, robot_rgba[i].g, robot_rgba[i].b, 0.16f};
      const Colour rim{robot_rgba[i].r * 0.7f, robot_rgba[i].g * 0.7f, robot_rgba[i].b * 0.7f, 0.6f};
      auto at = [&](int k) {
        const double a = a0 + fov * k / seg;
        return Vec3(p[i].x() + reach * std::cos(a), p[i].y() + reach * std::sin(a), p[i].z());
      };
      for (int k = 0; k < seg; ++k) {
        push(tris, p[i], fill);
        push(tris, at(k), fill);
        push(tris, at(k + 1), fill);
        line(at(k), at(k + 1), rim, rim);
      }
      line(p[i], at(0), rim, rim);
      line(p[i], at(seg), rim, rim);
    }
    flush(GL_TRIANGLES, tris);
    flush(GL_LINES, lines, 1.0f);
  }

  // Rings of radius gamma/2 around both robots of each pair within 1.5 gamma (they touch when
  // the pair is exactly gamma apart): amber, red below gamma with a red line between the pair.
  void gamma_rings(const std::vector<Vec3>& p, const std::vector<Pair>& pairs) {
    const Scenario& sc = run.scenario;
    const double g = sc.collision.gamma;
    if (!(g > 0)) return;
    const Colour red = colour(below_gamma_colour(), 0.95f), amber = colour(near_gamma_colour(), 0.9f);
    const int seg = std::clamp(static_cast<int>(g / 2 * px_per_m()), 12, 64);
    std::vector<int> ring(static_cast<std::size_t>(sc.n()), 0);  // 0 none, 1 amber, 2 red
    for (const Pair& q : pairs) {
      if (!(q.sep < 1.5 * g)) continue;
      ++st.gamma_pairs;
      const int level = q.sep < g ? 2 : 1;
      st.below_gamma += level == 2;
      ring[q.i] = std::max(ring[q.i], level);
      ring[q.j] = std::max(ring[q.j], level);
      if (level == 2) line(p[q.i], p[q.j], red, red);
    }
    for (int i = 0; i < sc.n(); ++i) {
      if (!ring[i]) continue;
      const Colour c = ring[i] == 2 ? red : amber;
      for (int k = 0; k < seg; ++k) {
        const double a0 = 2 * M_PI * k / seg, a1 = 2 * M_PI * (k + 1) / seg;
        line(p[i] + g / 2 * Vec3(std::cos(a0), std::sin(a0), 0), p[i] + g / 2 * Vec3(std::cos(a1), std::sin(a1), 0), c, c);
      }
    }
    flush(GL_LINES, lines, 2.0f);
  }

  // A cross at the contact point of each pair in contact.
  void contact_markers(const std::vector<Vec3>& p, const std::vector<Pair>& pairs) {
    const Scenario& sc = run.scenario;
    const Colour c{0.55f, 0.0f, 0.05f, 1.0f};
    const double s = std::max(0.5 * sc.collision.radius, 5 / px_per_m());
    for (const Pair& q : pairs) {
      if (!q.contact) continue;
      ++st.contacts;
      const double ri = sc.bounding_radius(q.i), rj = sc.bounding_radius(q.j);
      const Vec3 at = p[q.i] + (p[q.j] - p[q.i]) * (ri / std::max(ri + rj, 1e-12));
      line(at + Vec3(-s, -s, 0), at + Vec3(s, s, 0), c, c);
      line(at + Vec3(-s, s, 0), at + Vec3(s, -s, 0), c, c);
    }
    flush(GL_LINES, lines, 2.5f);
  }

  // 3-D: a line from each robot down to the ground grid, with a dot where it lands.
  void drop_lines(const std::vector<Vec3>& p) {
    const Scenario& sc = run.scenario;
    const Colour c{0.35f, 0.38f, 0.45f, 0.7f};
    const double s = std::max(0.3 * sc.collision.radius, 2 / px_per_m());
    for (int i = 0; i < sc.n(); ++i) {
      const Vec3 g(p[i].x(), p[i].y(), ground_z);
      line(p[i], g, c, c);
      line(g - Vec3(s, 0, 0), g + Vec3(s, 0, 0), c, c);
      line(g - Vec3(0, s, 0), g + Vec3(0, s, 0), c, c);
    }
    flush(GL_LINES, lines, 1.0f);
  }

  // ---- the frame ----

  const std::vector<std::uint8_t>& draw(double t) {
    const gl::GlApi& g = ctx->api();
    const Scenario& sc = run.scenario;
    const std::vector<Vec3> p = run.positions_at(t);
    st = FrameStats{};
    set_camera(t);
    robot_colours(t, p);
    const std::vector<Pair> pairs = near_pairs(p, t);

    g.Viewport(0, 0, opt.width, opt.height);
    g.ClearColor(0.975f, 0.978f, 0.985f, 1.0f);
    g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    g.MatrixMode(GL_PROJECTION);
    g.LoadIdentity();
    g.MatrixMode(GL_MODELVIEW);
    g.LoadIdentity();
    g.Enable(GL_BLEND);
    g.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // Smoothed lines cost llvmpipe several times plain ones: only for small teams.
    if (sc.n() <= 200) {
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

    grid();
    flush(GL_LINES, lines, 1.0f);
    trails(t, p);
    fov_wedges(p);
    graph_edges(t, p);
    if (!planar) drop_lines(p);

    std::vector<int> all(static_cast<std::size_t>(sc.n())), followers;
    std::iota(all.begin(), all.end(), 0);
    for (int i = 0; i < sc.n(); ++i) {
      if (sc.robots[i].role == Role::follower) followers.push_back(i);
    }
    // The targets p*(t): they move with moving leaders (targets.csv), else the scenario's.
    const std::vector<Vec3> targets = run.targets_at(t);
    std::vector<Colour> ghost(static_cast<std::size_t>(sc.n()));
    for (int i = 0; i < sc.n(); ++i) {
      ghost[i] = Colour{robot_rgba[i].r, robot_rgba[i].g, robot_rgba[i].b, 0.28f};
    }
    if (planar) {  // the targets under the bodies in the plane
      bodies(followers, targets, ghost, true);
      gamma_rings(p, pairs);
    }
    bodies(all, p, robot_rgba, true);
    if (!planar) {  // translucent: after the opaque bodies, without depth writes
      gamma_rings(p, pairs);
      g.DepthMask(GL_FALSE);
      bodies(followers, targets, ghost, false);
      g.DepthMask(GL_TRUE);
    }
    contact_markers(p, pairs);

    g.Finish();
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    g.ReadPixels(0, 0, opt.width, opt.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    // GL rows run bottom-up; images top-down.
    const int w = opt.width, h = opt.height;
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* __restrict src = &rgba[static_cast<std::size_t>(h - 1 - y) * w * 4];
      std::uint8_t* __restrict dst = &rgb[static_cast<std::size_t>(y) * w * 3];
      for (int x = 0; x < w; ++x) {
        dst[3 * x] = src[4 * x];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
      }
    }
    overlay(t, p, pairs);
    return rgb;
  }

  std::optional<std::pair<int, int>> project(const Vec3& pw, double t) const {
    const Eigen::Vector4d q = camera(t) * pw.homogeneous();
    if (q[3] <= 0) return std::nullopt;
    const double x = q[0] / q[3], y = q[1] / q[3];
    const int col = static_cast<int>(std::floor((x + 1) / 2 * opt.width));
    const int row = static_cast<int>(std::floor((1 - y) / 2 * opt.height));
    if (col < 0 || row < 0 || col >= opt.width || row >= opt.height) return std::nullopt;
    return std::make_pair(col, row);
  }

  // ---- overlay (CPU, after readback) ----

  int timeline_height() const { return std::max(14, opt.height / 28); }

  bool labels_legible() const {
    const Scenario& sc = run.scenario;
    if (opt.labels == "all") return true;
    if (opt.labels == "none") return false;
    // auto: few enough names that they do not cover the scene, bodies big enough to name.
    const double rpx = run.scenario.collision.radius * px_per_m();
    const double label_area = static_cast<double>(sc.n()) * name_font.height() * name_font.height() * 3;
    return sc.n() <= kMaxLabels && rpx >= 2 && label_area < 0.08 * opt.width * opt.height;
  }

  void overlay(double t, const std::vector<Vec3>& p, const std::vector<Pair>& pairs) {
    const Scenario& sc = run.scenario;
    const int w = opt.width, h = opt.height;
    // Robot names beside their bodies.
    st.labels = labels_legible();
    if (st.labels) {
      for (int i = 0; i < sc.n(); ++i) {
        const auto px = project(p[i], t);
        if (!px) continue;
        const auto edge_px = project(p[i] + Vec3(sc.bounding_radius(i), 0, 0), t);
        const float rp = edge_px ? static_cast<float>(std::abs(edge_px->first - px->first)) : 6.0f;
        name_font.draw(rgb, w, h, static_cast<float>(px->first) + rp + 3, static_cast<float>(px->second) - rp - 2,
                       sc.robots[i].name, {40, 40, 48});
      }
    }
    // The separation of each pair below gamma (the closest dozen).
    {
      std::vector<Pair> below;
      for (const Pair& q : pairs) {
        if (q.sep < sc.collision.gamma) below.push_back(q);
      }
      std::sort(below.begin(), below.end(), [](const Pair& a, const Pair& b) { return a.sep < b.sep; });
      if (below.size() > 12) below.resize(12);
      for (const Pair& q : below) {
        const auto px = project((p[q.i] + p[q.j]) / 2, t);
        if (!px) continue;
        const std::string s = fmt("%.3g m", q.sep);
        const float tw = small_font.width(s);
        const int x0 = px->first + 4, y0 = px->second - static_cast<int>(small_font.height()) - 2;
        fill_rect(rgb, w, h, x0 - 2, y0, x0 + static_cast<int>(tw) + 2, y0 + static_cast<int>(small_font.height()) + 3,
                  {255, 255, 255}, 200);
        small_font.draw(rgb, w, h, static_cast<float>(x0), static_cast<float>(y0) + small_font.height(), s,
                        below_gamma_colour());
      }
    }
    if (planar) {
      grid_labels(t);
      scale_bar(t);
    } else {
      axis_labels(t);
    }
    hud(t);
    legend();
    colour_bar();
    timeline(t);
  }

  // Tick labels of the 2-D grid, along the left and bottom edges of the scene area.
  void grid_labels(double t) {
    const int w = opt.width, h = opt.height;
    const double step = nice_step(2 * std::max(half_x, half_y));
    const Rgb c{110, 115, 125};
    const int bottom = h - timeline_height() - static_cast<int>(name_font.height() * 1.6) - 8;
    const int top = h / 5 + 4;
    const double label_every = step * std::ceil(small_font.width("-000.0") * 1.5 / (step * px_per_m()));
    for (double x = std::ceil((centre.x() - half_x) / label_every) * label_every; x <= centre.x() + half_x; x += label_every) {
      const auto px = project({x, centre.y(), 0}, t);
      if (!px) continue;
      const std::string s = fmt("%g", std::abs(x) < 1e-9 * step ? 0.0 : x);
      small_font.draw(rgb, w, h, static_cast<float>(px->first) + 2, static_cast<float>(bottom), s, c);
    }
    const double label_every_y = step * std::ceil(small_font.height() * 2.5 / (step * px_per_m()));
    for (double y = std::ceil((centre.y() - half_y) / label_every_y) * label_every_y; y <= centre.y() + half_y; y += label_every_y) {
      const auto px = project({centre.x(), y, 0}, t);
      if (!px || px->second < top || px->second > bottom - 4) continue;
      const std::string s = fmt("%g", std::abs(y) < 1e-9 * step ? 0.0 : y);
      small_font.draw(rgb, w, h, 3, static_cast<float>(px->second) - 2, s, c);
    }
  }

  // A bar of a round number of metres, about a sixth of the frame wide, at the bottom right.
  void scale_bar(double t) {
    const int w = opt.width, h = opt.height;
    const double metres = nice_step(2 * half_x, 6);
    const int row = h - timeline_height() - 12;
    // World x of the bar's right end: 16 px from the right edge.
    const double x1 = centre.x() + half_x * (1 - 2.0 * 16 / w);
    const double y = centre.y();
    const auto a = project({x1 - metres, y, 0}, t), b = project({x1, y, 0}, t);
    if (!a || !b) return;
    const Rgb ink{20, 20, 24};
    fill_rect(rgb, w, h, a->first, row - 1, b->first, row + 2, ink, 255);
    fill_rect(rgb, w, h, a->first, row - 6, a->first + 2, row + 2, ink, 255);
    fill_rect(rgb, w, h, b->first - 2, row - 6, b->first, row + 2, ink, 255);
    const std::string s = fmt("%g m", metres);
    small_font.draw(rgb, w, h, static_cast<float>((a->first + b->first) / 2) - small_font.width(s) / 2,
                    static_cast<float>(row - 8), s, ink);
    st.scale_bar = ScaleBar{metres, a->first, b->first, row};
  }

  void axis_labels(double t) {
    Vec3 o;
    double len = 0;
    axes_frame(o, len);
    const int w = opt.width, h = opt.height;
    auto label = [&](const Vec3& at, const std::string& s, Rgb c) {
      const auto px = project(at, t);
      if (px) small_font.draw(rgb, w, h, static_cast<float>(px->first) + 3, static_cast<float>(px->second) - 3, s, c);
    };
    const std::string l = fmt("%g m", len);
    label(o + Vec3(len, 0, 0), "x " + l, {200, 40, 40});
    label(o + Vec3(0, len, 0), "y " + l, {40, 140, 40});
    label(o + Vec3(0, 0, len), "z " + l, {40, 60, 210});
  }

  void hud(double t) {
    const Scenario& sc = run.scenario;
    const int w = opt.width, h = opt.height;
    const std::size_t k = run.metric_index(t);
    const double sep = run.min_separation[k];
    const bool contact = run.min_clearance[k] <= contact_tolerance(sc.collision.radius);
    const bool below = sep < sc.collision.gamma;
    const std::string l1 = sc.name + "    t = " + fmt("%.2f s", t) + "    T = " + fmt("%g s", sc.controller.T) +
                           (sc.n() > 9 ? "    " + std::to_string(sc.n()) + " robots" : "");
    const std::string l2 = "||p - p*|| = " + fmt("%.4g m", run.error[k]);
    const std::string l3 = "min separation " + fmt("%.3g m", sep) + (below ? "  <  " : "  >=  ") + "gamma " +
                           fmt("%.3g m", sc.collision.gamma) + (contact ? "   CONTACT" : "");
    const float lh = hud_font.height() * 1.25f;
    const float box_w = std::max({hud_font.width(l1), hud_font.width(l2), hud_font.width(l3)}) + 24;
    fill_rect(rgb, w, h, 10, 10, 10 + static_cast<int>(box_w), 10 + static_cast<int>(lh * 3 + 14), {255, 255, 255}, 210);
    const Rgb text{25, 25, 32};
    hud_font.draw(rgb, w, h, 22, 10 + lh, l1, text);
    hud_font.draw(rgb, w, h, 22, 10 + 2 * lh, l2, text);
    hud_font.draw(rgb, w, h, 22, 10 + 3 * lh, l3, (below || contact) ? below_gamma_colour() : text);
  }

  // Bottom left, above the timeline: robot classes, then the annotations present.
  void legend() {
    const Scenario& sc = run.scenario;
    const int w = opt.width, h = opt.height;
    const Rgb text{25, 25, 32};
    const int sw = std::max(8, static_cast<int>(name_font.height() * 0.8));
    const float ly = static_cast<float>(h - timeline_height() - 10);
    float x = 14;
    auto entry = [&](Rgb c, const std::string& s, bool ring) {
      if (ring) {
        fill_rect(rgb, w, h, static_cast<int>(x), static_cast<int>(ly) - sw, static_cast<int>(x) + sw, static_cast<int>(ly), c, 255);
        fill_rect(rgb, w, h, static_cast<int>(x) + 3, static_cast<int>(ly) - sw + 3, static_cast<int>(x) + sw - 3,
                  static_cast<int>(ly) - 3, {250, 250, 252}, 255);
      } else {
        fill_rect(rgb, w, h, static_cast<int>(x), static_cast<int>(ly) - sw, static_cast<int>(x) + sw, static_cast<int>(ly), c, 255);
      }
      name_font.draw(rgb, w, h, x + static_cast<float>(sw) + 6, ly, s, text);
      x += static_cast<float>(sw) + 18 + name_font.width(s);
    };
    const bool metric = opt.color != "role";
    if (!metric) {
      const bool uniform = classes.size() <= 2;
      for (std::size_t k = 0; k < classes.size(); ++k) {
        const BodyClass& c = classes[k];
        std::string s = c.role == Role::leader ? "leader" : "follower";
        if (!uniform) {
          s += std::string(" ") +
               (c.shape == Shape::mesh ? std::filesystem::path(c.mesh).filename().string()
                : c.shape == Shape::box
                    ? std::string("box") + fmt(" %gx", c.dims.x()) + fmt("%gx", c.dims.y()) + fmt("%g m", c.dims.z())
                    : to_string(c.shape) + fmt(" r %g m", c.dims.x()));
        }
        if (c.role == Role::follower && k + 1 == classes.size()) s += " (ghost: target)";
        entry(colour_of_class(static_cast<int>(k)), s, false);
      }
    }
    if (sc.collision.gamma > 0 && (st.gamma_pairs > 0)) {
      entry(near_gamma_colour(), "within 1.5 gamma", true);
      if (st.below_gamma > 0) entry(below_gamma_colour(), "below gamma", true);
    }
    if (st.contacts > 0) entry({140, 0, 13}, "contact", false);
    if (extras.has_sensing) {
      entry({77, 89, 115}, "measured", false);
      entry({170, 175, 185}, "not measured (dashed)", false);
      if (st.switched_edges > 0) entry({148, 102, 189}, "switched in", false);
    }
  }

  // Metric colourings: a vertical colour bar at the right with its range.
  void colour_bar() {
    if (opt.color == "role") return;
    const int w = opt.width, h = opt.height;
    const Rgb text{25, 25, 32};
    const int bw = std::max(10, w / 90), x0 = w - bw - 16, y0 = h / 5 + 10, y1 = h - timeline_height() - 48;
    if (y1 <= y0 + 10) return;
    std::string title, top, bottom;
    if (opt.color == "saturation") {
      fill_rect(rgb, w, h, x0, y0, x0 + bw, (y0 + y1) / 2, colour_map(1.0), 255);
      fill_rect(rgb, w, h, x0, (y0 + y1) / 2, x0 + bw, y1, colour_map(0.0), 255);
      title = "motor";
      top = "saturated";
      bottom = "free";
    } else {
      for (int y = y0; y < y1; ++y) {
        fill_rect(rgb, w, h, x0, y, x0 + bw, y + 1, colour_map(1.0 - static_cast<double>(y - y0) / (y1 - y0 - 1)), 255);
      }
      title = opt.color == "error" ? "||p_i - p*_i||" : "speed";
      const char* unit = opt.color == "error" ? " m" : " m/s";
      top = fmt("%.3g", metric_max) + unit;
      bottom = std::string("0") + unit;
    }
    small_font.draw(rgb, w, h, static_cast<float>(x0 + bw) - small_font.width(title), static_cast<float>(y0) - 18, title, text);
    small_font.draw(rgb, w, h, static_cast<float>(x0) - small_font.width(top) - 4, static_cast<float>(y0) + small_font.height(), top, text);
    small_font.draw(rgb, w, h, static_cast<float>(x0) - small_font.width(bottom) - 4, static_cast<float>(y1), bottom, text);
  }

  // A strip along the bottom: the run's time axis with T, the time now, and the events of
  // events.csv (gamma entries red, contacts dark red, motor saturations grey).
  void timeline(double t) {
    const Scenario& sc = run.scenario;
    const int w = opt.width, h = opt.height, th = timeline_height();
    const int y0 = h - th, y1 = h;
    fill_rect(rgb, w, h, 0, y0, w, y1, {232, 234, 238}, 255);
    const double end = std::max(run.end_time(), 1e-9);
    const float label_w = small_font.width("t 0000.0 s") + 10;
    const int x0 = static_cast<int>(label_w), x1 = w - 10;
    auto col = [&](double s) {
      const int c = x0 + static_cast<int>(std::lround(std::clamp(s / end, 0.0, 1.0) * std::max(0, x1 - x0 - 1)));
      return std::clamp(c, 0, w - 1);
    };
    fill_rect(rgb, w, h, x0, y0 + 2, col(t) + 1, y1 - 2, {200, 214, 232}, 255);
    // Events, one mark per pixel column and kind.
    std::vector<std::uint8_t> marks(static_cast<std::size_t>(w), 0);
    for (const render::RunEvent& e : extras.events) {
      const int c = col(e.t);
      if (e.kind == "gamma_enter") marks[c] |= 1;
      else if (e.kind == "contact") marks[c] |= 2;
      else if (e.kind == "motor_saturated") marks[c] |= 4;
    }
    const int third = std::max(1, (th - 4) / 3);
    for (int c = 0; c < w; ++c) {
      if (marks[c] & 4) fill_rect(rgb, w, h, c, y0 + 2 + 2 * third, c + 1, y1 - 2, {120, 120, 128}, 255);
      if (marks[c] & 1) fill_rect(rgb, w, h, c, y0 + 2, c + 1, y0 + 2 + third, below_gamma_colour(), 255);
      if (marks[c] & 2) fill_rect(rgb, w, h, c, y0 + 2 + third, c + 1, y0 + 2 + 2 * third, {140, 0, 13}, 255);
    }
    const int cT = col(sc.controller.T);
    if (sc.controller.T <= end) {
      fill_rect(rgb, w, h, cT - 1, y0, cT + 1, y1, {20, 20, 24}, 255);
      small_font.draw(rgb, w, h, static_cast<float>(cT + 3), static_cast<float>(y1 - 3), "T", {20, 20, 24});
    }
    const int cn = col(t);
    fill_rect(rgb, w, h, cn, y0, cn + 2, y1, {31, 90, 160}, 255);
    small_font.draw(rgb, w, h, 6, static_cast<float>(y1 - 3), fmt("t %.1f s", t), {25, 25, 32});
  }
};

Renderer::Renderer(const RecordedRun& run, const RenderOptions& opt)
    : impl_(std::make_unique<Impl>(run, opt, read_font())) {}
Renderer::~Renderer() = default;
const std::vector<std::uint8_t>& Renderer::draw(double t) { return impl_->draw(t); }
std::optional<std::pair<int, int>> Renderer::project(const Vec3& p_W, double t) const {
  return impl_->project(p_W, t);
}
const FrameStats& Renderer::stats() const { return impl_->st; }
std::string Renderer::provider() const { return impl_->ctx->provider(); }
bool Renderer::multisampled() const { return impl_->ctx->multisampled(); }
std::vector<std::string> Renderer::providers() { return gl::available_providers(); }

}  // namespace bfsim
