#include "bfsim/sim/clearance.hpp"

#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/sim/obstacle_clearance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>

namespace bfsim {

namespace {
using Obj = fcl::CollisionObjectd;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;

// Surface clearance between two placed FCL objects, negative when they overlap (see
// ClearanceMonitor::Impl::clearance).
double gap(const Obj& a, const Obj& b) {
  fcl::DistanceRequestd req;
  fcl::DistanceResultd res;
  fcl::distance(&a, &b, req, res);
  if (res.min_distance > 0) return res.min_distance;
  fcl::CollisionRequestd creq(1, /*enable_contact=*/true);
  fcl::CollisionResultd cres;
  fcl::collide(&a, &b, creq, cres);
  double depth = 0;
  for (std::size_t k = 0; k < cres.numContacts(); ++k) {
    depth = std::max(depth, cres.getContact(k).penetration_depth);
  }
  return -depth;
}
}  // namespace

double contact_tolerance(double radius) { return std::max(1e-6, 1e-4 * radius); }

// One broadphase query serves everything: every robot is a bounding sphere ("halo") of radius R
// in FCL's dynamic AABB tree, and one collide() lists the pairs whose halo boxes overlap — a
// superset of the pairs with centre distance < 2R. R = max(gamma, 2r + contact tolerance, s)/2,
// where s is the current separation of the previous tick's nearest pair: the nearest pair now is
// no farther apart than s, so it is among the candidates, and so is every pair closer than gamma
// or touching. Because all separations are >= the minimum, a box of side 2R holds a bounded
// number of centres, so the candidates stay O(n). (The first tick, with no previous pair, uses
// FCL's distance query instead.) When all robots share one shape and size (the uniform path),
// the pair with the closest centres is the pair with the smallest clearance, and FCL's
// narrowphase on the real shapes measures only that pair and the contacts.
//
// Mixed bodies (the general path): each robot's halo is its own sphere of radius
// max(gamma/2, s/2, B_i + c/2), with B_i its bounding radius and c the current clearance of the
// previous tick's nearest pair by surface. Any pair whose clearance is at most c has
// ||p_i - p_j|| <= B_i + B_j + c, so its halos overlap: the nearest pair by surface is among the
// candidates, and the narrowphase measures each candidate whose lower bound
// ||p_i - p_j|| - B_i - B_j does not exceed the best clearance found so far.
struct ClearanceMonitor::Impl {
  double gamma = 0;
  double radius = 0;           // uniform path: the common radius
  double contact_tol = 0;      // uniform path
  double halo_radius = 0;      // [m] of the current query (uniform path)
  double min_halo_radius = 0;  // [m] max(gamma, 2r + contact tolerance) / 2 (uniform path)
  bool uniform = true;
  std::vector<double> bound;   // [m] per robot: bounding radius (general path)
  std::vector<bool> mesh;      // per robot: a mesh body (general path)
  std::shared_ptr<fcl::Sphered> halo_shape;               // shared (uniform path)
  std::vector<std::shared_ptr<fcl::Sphered>> halo_shapes;  // one per robot (general path)
  ClearanceHint own_hint;
  std::vector<std::unique_ptr<Obj>> body;  // real shapes, outside any manager
  // The halos in one block, in robot order: a candidate pair's robots are the offsets of its two
  // objects, found without reading them (at 100 000 robots, reading each object's user data was
  // a cache miss per object: the monitor took 20-22 ms a tick with it, 15 ms without), and the
  // per-tick passes walk memory in order.
  std::vector<Obj> halo;
  Manager halo_tree;
  std::vector<Vec3> p;  // positions of the current query

  ClearanceReading measure_uniform(const std::vector<Vec3>& p_W, ClearanceHint& hint);
  ClearanceReading measure_general(const std::vector<Vec3>& p_W, ClearanceHint& hint);
  // First tick: the nearest pair by centre from FCL's distance query.
  std::pair<RobotPair, double> nearest_by_centre(double halo_min);
  // A pair with a mesh: Bullet rests convex hulls (with their margin) up to ~1e-4 r apart, against
  // 1e-7..1e-6 m for spheres, so touching is measured within 1e-3 r there.
  double contact_tol_of(int i, int j) const {
    const double r = std::min(bound[i], bound[j]);
    return mesh[i] || mesh[j] ? std::max(contact_tolerance(r), 1e-3 * r) : contact_tolerance(r);
  }
  // Robot i's share of the search margin: a pair's tolerance never exceeds the larger of its two.
  double own_tol(int i) const {
    return mesh[i] ? std::max(contact_tolerance(bound[i]), 1e-3 * bound[i]) : contact_tolerance(bound[i]);
  }

  int id(const Obj* o) const { return static_cast<int>(o - halo.data()); }

  // Surface clearance between robots i and j from their FCL shapes, negative when they overlap.
  // Unsigned distance: FCL then uses its exact primitive routines where it has them; its signed
  // mode goes through GJK/EPA, which is inexact for spheres and can hang on coincident centres
  // (FCL issues #337, #346). Overlap depth comes from collide() with contact information.
  double clearance(int i, int j) const {
    if (uniform && (p[i] - p[j]).norm() < 1e-9 * radius) return -2 * radius;  // coincident centres
    if (!uniform && (p[i] - p[j]).norm() < 1e-9 * std::min(bound[i], bound[j])) {
      return -(bound[i] + bound[j]);
    }
    for (int k : {i, j}) {
      body[k]->setTranslation(p[k]);
      body[k]->computeAABB();
    }
    return gap(*body[i], *body[j]);
  }

  struct HaloData {
    const Impl* m;
    ClearanceReading* out;
  };
};

namespace {

// A mesh robot in FCL: a BVH (OBBRSS) of its triangles, so the clearance is between the mesh
// surfaces themselves (the physics collides their convex hulls).
std::shared_ptr<fcl::CollisionGeometryd> fcl_mesh(const TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  model->addSubModel(mesh.vertices, tris);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

std::shared_ptr<fcl::CollisionGeometryd> fcl_shape(const BodyShape& s) {
  switch (s.kind) {
    case Shape::sphere: return std::make_shared<fcl::Sphered>(s.radius);
    case Shape::cylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.height);  // axis z, like Bullet's
    case Shape::box: return std::make_shared<fcl::Boxd>(s.size);
    case Shape::mesh: return fcl_mesh(*s.mesh);
  }
  return nullptr;  // not reached: every Shape is a case
}

}  // namespace

ClearanceMonitor::ClearanceMonitor(const Scenario& sc) : ClearanceMonitor(sc, [&] {
  std::vector<Vec3> p;
  for (const RobotSpec& r : sc.robots) p.push_back(r.start_W);
  return p;
}()) {}

ClearanceMonitor::ClearanceMonitor(const Scenario& sc, const std::vector<Vec3>& p_W)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.gamma = sc.collision.gamma;
  m.uniform = sc.uniform_bodies();
  std::vector<BodyShape> shapes;
  for (int i = 0; i < sc.n(); ++i) {
    shapes.push_back(body_shape(sc, i));
    m.bound.push_back(shapes.back().bounding_radius(sc.dimension));
    m.mesh.push_back(shapes.back().kind == Shape::mesh);
  }
  const double r = sc.n() > 0 ? shapes[0].radius : sc.collision.radius;
  m.radius = r;
  m.contact_tol = contact_tolerance(r);
  std::shared_ptr<fcl::CollisionGeometryd> shared = m.uniform && sc.n() > 0 ? fcl_shape(shapes[0]) : nullptr;
  // A tiny margin keeps pairs exactly at gamma from slipping between AABB tests and the check.
  m.min_halo_radius = std::max(sc.collision.gamma, 2 * r + 2 * m.contact_tol) / 2 * (1 + 1e-9) + 1e-12;
  m.halo_radius = m.min_halo_radius;
  m.halo_shape = std::make_shared<fcl::Sphered>(m.halo_radius);
  m.halo.reserve(sc.n());  // never reallocated: the tree holds pointers into it
  std::map<std::string, std::shared_ptr<fcl::CollisionGeometryd>> meshes;  // one BVH per mesh file
  for (int i = 0; i < sc.n(); ++i) {
    std::shared_ptr<fcl::CollisionGeometryd> geom = shared;
    if (!geom && m.mesh[i]) {
      auto& g = meshes[shapes[i].mesh_file];
      if (!g) g = fcl_shape(shapes[i]);
      geom = g;
    }
    m.body.push_back(std::make_unique<Obj>(geom ? geom : fcl_shape(shapes[i])));
    std::shared_ptr<fcl::Sphered> hs = m.halo_shape;
    if (!m.uniform) {
      hs = std::make_shared<fcl::Sphered>(m.bound[i] + std::max(sc.collision.gamma / 2, contact_tolerance(m.bound[i])));
      m.halo_shapes.push_back(hs);
    }
    Obj& obj = m.halo.emplace_back(hs);
    obj.setTranslation(p_W[i]);
    obj.computeAABB();
  }
  std::vector<Obj*> h;
  for (Obj& obj : m.halo) h.push_back(&obj);
  m.halo_tree.registerObjects(h);
  m.halo_tree.setup();
}

struct ObstacleClearance::Impl {
  std::vector<std::unique_ptr<Obj>> body;  // per robot: its shape, moved to each reading's position
  std::vector<double> bound;               // [m] per robot: bounding radius
  std::vector<std::unique_ptr<Obj>> obstacle;
  std::vector<double> obstacle_bound;  // [m]
  bool planar = false;                 // d = 2
  double touching = 0;                 // [m] contact_tolerance(collision.radius)
};

ObstacleClearance::ObstacleClearance(const Scenario& sc, const std::vector<StaticBody>& obstacles)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.planar = sc.dimension == 2;
  m.touching = contact_tolerance(sc.collision.radius);
  if (obstacles.empty()) return;
  std::map<std::string, std::shared_ptr<fcl::CollisionGeometryd>> meshes;  // one BVH per mesh file
  for (int i = 0; i < sc.n(); ++i) {
    const BodyShape shape = body_shape(sc, i);
    std::shared_ptr<fcl::CollisionGeometryd> geom;
    if (shape.kind == Shape::mesh) {
      auto& g = meshes[shape.mesh_file];
      if (!g) g = fcl_shape(shape);
      geom = g;
    }
    m.body.push_back(std::make_unique<Obj>(geom ? geom : fcl_shape(shape)));
    m.bound.push_back(shape.bounding_radius(sc.dimension));
  }
  for (const StaticBody& o : obstacles) {
    auto obj = std::make_unique<Obj>(fcl_shape(o.shape));
    obj->setTransform(Eigen::AngleAxisd(o.yaw, Vec3::UnitZ()).toRotationMatrix(), o.position_W);
    obj->computeAABB();
    m.obstacle.push_back(std::move(obj));
    m.obstacle_bound.push_back(o.shape.bounding_radius(sc.dimension));
  }
}

ObstacleClearance::~ObstacleClearance() = default;
ObstacleClearance::ObstacleClearance(ObstacleClearance&&) noexcept = default;
ObstacleClearance& ObstacleClearance::operator=(ObstacleClearance&&) noexcept = default;

ObstacleReading ObstacleClearance::measure(const std::vector<Vec3>& p) {
  Impl& m = *impl_;
  ObstacleReading out;
  for (std::size_t k = 0; k < m.obstacle.size(); ++k) {
    const Vec3 c = m.obstacle[k]->getTranslation();
    for (std::size_t i = 0; i < p.size(); ++i) {
      // A lower bound of the gap: centre distance less both bounding radii (d = 2: the radii are
      // of discs in the plane, so the distance is too).
      const Vec3 d = p[i] - c;
      const double dist = m.planar ? d.head<2>().norm() : d.norm();
      const double lower = dist - m.bound[i] - m.obstacle_bound[k];
      if (lower >= out.min_clearance && lower > m.touching) continue;
      m.body[i]->setTranslation(p[i]);
      m.body[i]->computeAABB();
      const double g = gap(*m.body[i], *m.obstacle[k]);
      if (g < out.min_clearance) {
        out.min_clearance = g;
        out.nearest = {static_cast<int>(i), static_cast<int>(k)};
      }
      if (g <= m.touching) out.contacts.push_back({{static_cast<int>(i), static_cast<int>(k)}, g});
    }
  }
  std::sort(out.contacts.begin(), out.contacts.end());
  return out;
}

std::pair<double, int> ObstacleClearance::gap_of(int i, const Vec3& p_W) {
  Impl& m = *impl_;
  std::pair<double, int> best{std::numeric_limits<double>::infinity(), -1};
  m.body[i]->setTranslation(p_W);
  m.body[i]->computeAABB();
  for (std::size_t k = 0; k < m.obstacle.size(); ++k) {
    const double g = gap(*m.body[i], *m.obstacle[k]);
    if (g < best.first) best = {g, static_cast<int>(k)};
  }
  return best;
}

ClearanceMonitor::~ClearanceMonitor() = default;
ClearanceMonitor::ClearanceMonitor(ClearanceMonitor&&) noexcept = default;
ClearanceMonitor& ClearanceMonitor::operator=(ClearanceMonitor&&) noexcept = default;

ClearanceReading ClearanceMonitor::Impl::measure_uniform(const std::vector<Vec3>& p_W, ClearanceHint& hint) {
  Impl& m = *this;
  m.p = p_W;
  ClearanceReading out;
  out.min_separation = std::numeric_limits<double>::infinity();
  double want = m.min_halo_radius;
  if (hint.nearest) {
    const auto [a, b] = *hint.nearest;
    want = std::max(want, (p_W[a] - p_W[b]).norm() / 2 * (1 + 1e-9) + 1e-12);
  }
  if (want != m.halo_radius) {
    m.halo_radius = want;
    m.halo_shape->radius = want;
    m.halo_shape->computeLocalAABB();
  }
  for (std::size_t i = 0; i < p_W.size(); ++i) {
    m.halo[i].setTranslation(p_W[i]);
    m.halo[i].computeAABB();
  }
  m.halo_tree.update();

  if (!hint.nearest) {
    // First tick: nearest pair by centre distance from FCL's distance query. `dist` is in halo
    // units (sep - 2R) so that the tree's AABB-distance pruning, a lower bound of it, is correct.
    std::tie(out.nearest, out.min_separation) = m.nearest_by_centre(m.halo_radius);
  }

  // Every pair closer than gamma (centre to centre) or touching.
  Impl::HaloData hd{&m, &out};
  m.halo_tree.collide(&hd, [](Obj* o1, Obj* o2, void* data) {
    auto* d = static_cast<Impl::HaloData*>(data);
    const int a = d->m->id(o1), b = d->m->id(o2);
    const RobotPair pr{std::min(a, b), std::max(a, b)};
    const double sep = (d->m->p[a] - d->m->p[b]).norm();
    if (sep < d->out->min_separation) {
      d->out->min_separation = sep;
      d->out->nearest = pr;
    }
    if (sep < d->m->gamma) d->out->below_gamma.push_back(pr);
    if (sep <= 2 * d->m->radius + 2 * d->m->contact_tol) {
      const double c = d->m->clearance(a, b);
      if (c <= d->m->contact_tol) d->out->contacts.push_back({pr, c});
    }
    return false;
  });
  hint.nearest = out.nearest;
  out.min_clearance = m.clearance(out.nearest.first, out.nearest.second);
  out.nearest_surface = out.nearest;
  hint.nearest_surface = out.nearest;
  std::sort(out.below_gamma.begin(), out.below_gamma.end());
  std::sort(out.contacts.begin(), out.contacts.end());
  return out;
}

std::pair<RobotPair, double> ClearanceMonitor::Impl::nearest_by_centre(double halo_min) {
  // `dist` is in halo units (sep - 2 R_min) so that the tree's AABB-distance pruning, a lower
  // bound of every pair's sep - R_a - R_b >= sep - 2 R_min, is correct.
  struct Data {
    const Impl* m;
    double halo_min;
    double best_sep = std::numeric_limits<double>::infinity();
    RobotPair pair{0, 0};
  } nd{this, halo_min};
  halo_tree.distance(&nd, [](Obj* o1, Obj* o2, void* data, double& dist) {
    auto* d = static_cast<Data*>(data);
    const int i = d->m->id(o1), j = d->m->id(o2);
    const double sep = (d->m->p[i] - d->m->p[j]).norm();
    if (sep < d->best_sep) {
      d->best_sep = sep;
      d->pair = {std::min(i, j), std::max(i, j)};
    }
    dist = std::max(d->best_sep - 2 * d->halo_min, 0.0);
    return false;
  });
  return {nd.pair, nd.best_sep};
}

ClearanceReading ClearanceMonitor::Impl::measure_general(const std::vector<Vec3>& p_W, ClearanceHint& hint) {
  p = p_W;
  const std::size_t n = p_W.size();
  for (std::size_t i = 0; i < n; ++i) {
    halo[i].setTranslation(p_W[i]);
    halo[i].computeAABB();
  }
  ClearanceReading out;
  if (!hint.nearest || !hint.nearest_surface) {
    // First tick: bound the search by the nearest pair by centre.
    halo_tree.update();
    double halo_min = std::numeric_limits<double>::infinity();
    for (const auto& hs : halo_shapes) halo_min = std::min(halo_min, hs->radius);
    const auto [pair, sep] = nearest_by_centre(halo_min);
    (void)sep;
    hint.nearest = pair;
    hint.nearest_surface = pair;
  }
  const auto [ca, cb] = *hint.nearest;
  const auto [sa, sb] = *hint.nearest_surface;
  const double s_prev = (p[ca] - p[cb]).norm();
  const double c_prev = clearance(sa, sb);
  for (std::size_t i = 0; i < n; ++i) {
    const double c_search = std::max(c_prev, 2 * own_tol(static_cast<int>(i)));
    const double r = std::max({gamma / 2, s_prev / 2, bound[i] + c_search / 2}) * (1 + 1e-9) + 1e-12;
    if (r != halo_shapes[i]->radius) {
      halo_shapes[i]->radius = r;
      halo_shapes[i]->computeLocalAABB();
      halo[i].computeAABB();
    }
  }
  halo_tree.update();

  struct Data {
    Impl* m;
    ClearanceReading* out;
    double best_c = std::numeric_limits<double>::infinity();
  } hd{this, &out};
  out.min_separation = std::numeric_limits<double>::infinity();
  halo_tree.collide(&hd, [](Obj* o1, Obj* o2, void* data) {
    auto* d = static_cast<Data*>(data);
    Impl& m = *d->m;
    const int a = d->m->id(o1), b = d->m->id(o2);
    const RobotPair pr{std::min(a, b), std::max(a, b)};
    const double sep = (m.p[a] - m.p[b]).norm();
    if (sep < d->out->min_separation) {
      d->out->min_separation = sep;
      d->out->nearest = pr;
    }
    if (sep < m.gamma) d->out->below_gamma.push_back(pr);
    const double tol = m.contact_tol_of(a, b);
    const double lower = sep - m.bound[a] - m.bound[b];
    if (lower <= d->best_c || lower <= tol) {
      const double c = m.clearance(pr.first, pr.second);
      if (c < d->best_c) {
        d->best_c = c;
        d->out->nearest_surface = pr;
      }
      if (c <= tol) d->out->contacts.push_back({pr, c});
    }
    return false;
  });
  out.min_clearance = hd.best_c;
  if (!std::isfinite(out.min_clearance)) {  // a single robot, or no candidate: the hint pair
    out.nearest_surface = {sa, sb};
    out.min_clearance = c_prev;
  }
  if (!std::isfinite(out.min_separation)) {
    out.nearest = {ca, cb};
    out.min_separation = s_prev;
  }
  hint.nearest = out.nearest;
  hint.nearest_surface = out.nearest_surface;
  std::sort(out.below_gamma.begin(), out.below_gamma.end());
  std::sort(out.contacts.begin(), out.contacts.end());
  return out;
}

ClearanceReading ClearanceMonitor::measure(const std::vector<Vec3>& p_W, ClearanceHint& hint) {
  return impl_->uniform ? impl_->measure_uniform(p_W, hint) : impl_->measure_general(p_W, hint);
}

ClearanceReading ClearanceMonitor::measure(const std::vector<Vec3>& p_W) { return measure(p_W, impl_->own_hint); }

}  // namespace bfsim
