#include "bfsim/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <limits>
#include <optional>

namespace bfsim {

namespace {
using Obj = fcl::CollisionObjectd;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;
}  // namespace

double contact_tolerance(double radius) { return std::max(1e-6, 1e-4 * radius); }

// One broadphase query serves everything: every robot is a bounding sphere ("halo") of radius R
// in FCL's dynamic AABB tree, and one collide() lists the pairs whose halo boxes overlap — a
// superset of the pairs with centre distance < 2R. R = max(gamma, 2r + contact tolerance, s)/2,
// where s is the current separation of the previous tick's nearest pair: the nearest pair now is
// no farther apart than s, so it is among the candidates, and so is every pair closer than gamma
// or touching. Because all separations are >= the minimum, a box of side 2R holds a bounded
// number of centres, so the candidates stay O(n). (The first tick, with no previous pair, uses
// FCL's distance query instead.) All robots share one radius, so the pair with the closest
// centres is the pair with the smallest clearance; FCL's narrowphase on the real shapes then
// measures only that pair and the contacts.
struct ClearanceMonitor::Impl {
  double gamma = 0;
  double radius = 0;
  double contact_tol = 0;
  double halo_radius = 0;      // [m] of the current query
  double min_halo_radius = 0;  // [m] max(gamma, 2r + contact tolerance) / 2
  std::shared_ptr<fcl::Sphered> halo_shape;
  std::optional<RobotPair> last_nearest;
  std::vector<std::unique_ptr<Obj>> body;  // real shapes, outside any manager
  std::vector<std::unique_ptr<Obj>> halo;
  Manager halo_tree;
  std::vector<Vec3> p;  // positions of the current query

  static int id(const Obj* o) { return static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData())); }

  // Surface clearance between robots i and j from their FCL shapes, negative when they overlap.
  // Unsigned distance: FCL then uses its exact primitive routines where it has them; its signed
  // mode goes through GJK/EPA, which is inexact for spheres and can hang on coincident centres
  // (FCL issues #337, #346). Overlap depth comes from collide() with contact information.
  double clearance(int i, int j) const {
    if ((p[i] - p[j]).norm() < 1e-9 * radius) return -2 * radius;  // coincident centres
    for (int k : {i, j}) {
      body[k]->setTranslation(p[k]);
      body[k]->computeAABB();
    }
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(body[i].get(), body[j].get(), req, res);
    if (res.min_distance > 0) return res.min_distance;
    fcl::CollisionRequestd creq(1, /*enable_contact=*/true);
    fcl::CollisionResultd cres;
    fcl::collide(body[i].get(), body[j].get(), creq, cres);
    double depth = 0;
    for (std::size_t k = 0; k < cres.numContacts(); ++k) {
      depth = std::max(depth, cres.getContact(k).penetration_depth);
    }
    return -depth;
  }

  struct NearestData {
    const Impl* m;
    double best_sep = std::numeric_limits<double>::infinity();
    RobotPair pair{0, 0};
  };
  struct HaloData {
    const Impl* m;
    ClearanceReading* out;
  };
};

ClearanceMonitor::ClearanceMonitor(const Scenario& sc) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.gamma = sc.collision.gamma;
  m.radius = sc.collision.radius;
  m.contact_tol = contact_tolerance(sc.collision.radius);
  const double r = sc.collision.radius;
  std::shared_ptr<fcl::CollisionGeometryd> shape;
  if (sc.dimension == 2) {
    const double height = sc.physics.height > 0 ? sc.physics.height : 2 * r;
    shape = std::make_shared<fcl::Cylinderd>(r, height);  // axis along z, like the Bullet body
  } else {
    shape = std::make_shared<fcl::Sphered>(r);
  }
  // A tiny margin keeps pairs exactly at gamma from slipping between AABB tests and the check.
  m.min_halo_radius = std::max(sc.collision.gamma, 2 * r + 2 * m.contact_tol) / 2 * (1 + 1e-9) + 1e-12;
  m.halo_radius = m.min_halo_radius;
  m.halo_shape = std::make_shared<fcl::Sphered>(m.halo_radius);
  const auto& halo_shape = m.halo_shape;
  std::vector<Obj*> h;
  for (int i = 0; i < sc.n(); ++i) {
    m.body.push_back(std::make_unique<Obj>(shape));
    auto obj = std::make_unique<Obj>(halo_shape);
    obj->setTranslation(sc.robots[i].start_W);
    obj->computeAABB();
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
    h.push_back(obj.get());
    m.halo.push_back(std::move(obj));
  }
  m.halo_tree.registerObjects(h);
  m.halo_tree.setup();
}

ClearanceMonitor::~ClearanceMonitor() = default;
ClearanceMonitor::ClearanceMonitor(ClearanceMonitor&&) noexcept = default;
ClearanceMonitor& ClearanceMonitor::operator=(ClearanceMonitor&&) noexcept = default;

ClearanceReading ClearanceMonitor::measure(const std::vector<Vec3>& p_W) {
  Impl& m = *impl_;
  m.p = p_W;
  ClearanceReading out;
  out.min_separation = std::numeric_limits<double>::infinity();
  double radius = m.min_halo_radius;
  if (m.last_nearest) {
    const auto [a, b] = *m.last_nearest;
    radius = std::max(radius, (p_W[a] - p_W[b]).norm() / 2 * (1 + 1e-9) + 1e-12);
  }
  if (radius != m.halo_radius) {
    m.halo_radius = radius;
    m.halo_shape->radius = radius;
    m.halo_shape->computeLocalAABB();
  }
  for (std::size_t i = 0; i < p_W.size(); ++i) {
    m.halo[i]->setTranslation(p_W[i]);
    m.halo[i]->computeAABB();
  }
  m.halo_tree.update();

  if (!m.last_nearest) {
    // First tick: nearest pair by centre distance from FCL's distance query. `dist` is in halo
    // units (sep - 2R) so that the tree's AABB-distance pruning, a lower bound of it, is correct.
    Impl::NearestData nd{&m};
    m.halo_tree.distance(&nd, [](Obj* o1, Obj* o2, void* data, double& dist) {
      auto* d = static_cast<Impl::NearestData*>(data);
      const int i = Impl::id(o1), j = Impl::id(o2);
      const double sep = (d->m->p[i] - d->m->p[j]).norm();
      if (sep < d->best_sep) {
        d->best_sep = sep;
        d->pair = {std::min(i, j), std::max(i, j)};
      }
      dist = std::max(d->best_sep - 2 * d->m->halo_radius, 0.0);
      return false;
    });
    out.nearest = nd.pair;
    out.min_separation = nd.best_sep;
  }

  // Every pair closer than gamma (centre to centre) or touching.
  Impl::HaloData hd{&m, &out};
  m.halo_tree.collide(&hd, [](Obj* o1, Obj* o2, void* data) {
    auto* d = static_cast<Impl::HaloData*>(data);
    const int a = Impl::id(o1), b = Impl::id(o2);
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
  m.last_nearest = out.nearest;
  out.min_clearance = m.clearance(out.nearest.first, out.nearest.second);
  std::sort(out.below_gamma.begin(), out.below_gamma.end());
  std::sort(out.contacts.begin(), out.contacts.end());
  return out;
}

}  // namespace bfsim
