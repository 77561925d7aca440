#include "render/scene.hpp"

#include "bfsim/scenario/body_shape.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace bfsim::render {

double nice_step(double extent, double parts) {
  const double raw = extent / parts;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

Scene::Scene(const RecordedRun& r, const RenderOptions& o) : run(r), opt(o) {
  planar = r.scenario.dimension == 2 && opt.view != "three-quarter" && opt.view != "orbit";
  if (opt.view == "auto") planar = r.scenario.dimension == 2;
  if (opt.view == "top") planar = true;
  const Scenario& sc = run.scenario;
  for (int i = 0; i < sc.n(); ++i) bounding.push_back(sc.bounding_radius(i));
  for (double b : bounding) r_max = std::max(r_max, b);
  make_classes();
  frame_scene();
}

void Scene::make_classes() {
  const Scenario& sc = run.scenario;
  class_of.resize(static_cast<std::size_t>(sc.n()));
  for (int i = 0; i < sc.n(); ++i) {
    // The body's one resolved description (scenario/body_shape.hpp), as Bullet and FCL build
    // theirs; a mesh is drawn from its file (meshes.cpp), its triangles not needed here.
    BodyShape shape;
    shape.kind = Shape::mesh;
    if (sc.shape_of(i) != Shape::mesh) shape = body_shape(sc, i);
    const Shape s = shape.kind;
    Vec3 dims = Vec3::Ones();  // mesh: drawn at its own size
    switch (s) {
      case Shape::box: dims = shape.size; break;
      case Shape::cylinder: dims = Vec3(shape.radius, shape.radius, shape.height); break;
      case Shape::sphere: dims = Vec3::Constant(shape.radius); break;
      case Shape::mesh: break;
    }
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

Rgb Scene::colour_of_class(int k) const {
  if (const auto& c = classes[k].color) {  // the scenario's own colour
    const auto byte = [](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    return {byte(c->x()), byte(c->y()), byte(c->z())};
  }
  int nth = 0;
  for (int j = 0; j < k; ++j) nth += classes[j].role == classes[k].role && !classes[j].color;
  return class_colour(classes[k].role, nth);
}

// Frames the starts, targets and every recorded position, below the heads-up display and
// above the timeline.
void Scene::frame_scene() {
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

Eigen::Matrix4d Scene::camera(double t) const {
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

double Scene::px_per_m() const {
  if (planar) return opt.width / (2 * half_x);
  const double fy = 1.0 / std::tan(20.0 * M_PI / 180.0);
  return opt.height / 2.0 * fy / dist;
}

std::optional<std::pair<int, int>> Scene::project(const Vec3& pw, double t) const {
  const Eigen::Vector4d q = camera(t) * pw.homogeneous();
  if (q[3] <= 0) return std::nullopt;
  const double x = q[0] / q[3], y = q[1] / q[3];
  const int col = static_cast<int>(std::floor((x + 1) / 2 * opt.width));
  const int row = static_cast<int>(std::floor((1 - y) / 2 * opt.height));
  if (col < 0 || row < 0 || col >= opt.width || row >= opt.height) return std::nullopt;
  return std::make_pair(col, row);
}

void Scene::axes_frame(Vec3& o, double& len) const {
  const double ext = radius_scene * 1.3;
  const double step = nice_step(2 * ext);
  o = Vec3(std::floor((centre.x() - ext) / step) * step, std::floor((centre.y() - ext) / step) * step, ground_z);
  len = step * 2;
}

}  // namespace bfsim::render
