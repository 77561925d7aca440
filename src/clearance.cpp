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

namespace bfsim {

namespace {
using Obj = fcl::CollisionObjectd;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;
}  // namespace

struct ClearanceMonitor::Impl {
  double gamma = 0;
  double radius = 0;
  double contact_tolerance = 0;
  // Real collision geometry (for clearance) and bounding spheres of radius R = max(gamma, 2r)/2
  // whose AABB overlaps are a superset of the pairs closer than gamma or touching.
  std::vector<std::unique_ptr<Obj>> body, halo;
  Manager body_tree, halo_tree;
  std::vector<Vec3> p;  // positions of the current query

  static int id(const Obj* o) { return static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData())); }

  // Surface clearance between robots i and j from their FCL shapes, negative when they overlap.
  // Unsigned distance: FCL then uses its exact primitive routines where it has them; its signed
  // mode goes through GJK/EPA, which is inexact for spheres and can hang on coincident centres
  // (FCL issues #337, #346). Overlap depth comes from collide() with contact information.
  double clearance(int i, int j) const {
    if ((p[i] - p[j]).norm() < 1e-9 * radius) return -2 * radius;  // coincident centres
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
    double best = std::numeric_limits<double>::infinity();
    RobotPair pair{0, 0};
  };
  struct HaloData {
    const Impl* m;
    ClearanceReading* out;
    double best_sep = std::numeric_limits<double>::infinity();
    RobotPair pair{0, 0};
  };
};

ClearanceMonitor::ClearanceMonitor(const Scenario& sc) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.gamma = sc.collision.gamma;
  m.radius = sc.collision.radius;
  m.contact_tolerance = contact_tolerance(sc.collision.radius);
  const double r = sc.collision.radius;
  std::shared_ptr<fcl::CollisionGeometryd> shape;
  if (sc.dimension == 2) {
    const double height = sc.physics.height > 0 ? sc.physics.height : 2 * r;
    shape = std::make_shared<fcl::Cylinderd>(r, height);  // axis along z, like the Bullet body
  } else {
    shape = std::make_shared<fcl::Sphered>(r);
  }
  // A tiny margin keeps pairs exactly at gamma from slipping between AABB tests and the check.
  const double halo_r = std::max(sc.collision.gamma, 2 * r + 2 * m.contact_tolerance) / 2 * (1 + 1e-9) + 1e-12;
  auto halo_shape = std::make_shared<fcl::Sphered>(halo_r);
  for (int i = 0; i < sc.n(); ++i) {
    for (auto* set : {&m.body, &m.halo}) {
      auto obj = std::make_unique<Obj>(set == &m.body ? shape : halo_shape);
      obj->setTranslation(sc.robots[i].start_W);
      obj->computeAABB();
      obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
      set->push_back(std::move(obj));
    }
  }
  std::vector<Obj*> b, h;
  for (auto& o : m.body) b.push_back(o.get());
  for (auto& o : m.halo) h.push_back(o.get());
  m.body_tree.registerObjects(b);
  m.halo_tree.registerObjects(h);
  m.body_tree.setup();
  m.halo_tree.setup();
}

double contact_tolerance(double radius) { return std::max(1e-6, 1e-4 * radius); }

ClearanceMonitor::~ClearanceMonitor() = default;
ClearanceMonitor::ClearanceMonitor(ClearanceMonitor&&) noexcept = default;
ClearanceMonitor& ClearanceMonitor::operator=(ClearanceMonitor&&) noexcept = default;

ClearanceReading ClearanceMonitor::measure(const std::vector<Vec3>& p_W) {
  Impl& m = *impl_;
  m.p = p_W;
  for (std::size_t i = 0; i < p_W.size(); ++i) {
    m.body[i]->setTranslation(p_W[i]);
    m.body[i]->computeAABB();
    m.halo[i]->setTranslation(p_W[i]);
    m.halo[i]->computeAABB();
  }
  m.body_tree.update();
  m.halo_tree.update();

  ClearanceReading out;
  // Nearest pair by surface clearance; the broadphase prunes with the best distance so far.
  Impl::NearestData nd{&m};
  m.body_tree.distance(&nd, [](Obj* o1, Obj* o2, void* data, double& dist) {
    auto* d = static_cast<Impl::NearestData*>(data);
    const int i = Impl::id(o1), j = Impl::id(o2);
    const double c = d->m->clearance(i, j);
    if (c < d->best) {
      d->best = c;
      d->pair = {std::min(i, j), std::max(i, j)};
    }
    dist = std::max(d->best, 0.0);
    return false;
  });
  out.nearest = nd.pair;
  out.min_clearance = nd.best;
  out.min_separation = (p_W[nd.pair.first] - p_W[nd.pair.second]).norm();

  // Every pair closer than gamma (centre to centre) or touching.
  Impl::HaloData hd{&m, &out};
  m.halo_tree.collide(&hd, [](Obj* o1, Obj* o2, void* data) {
    auto* d = static_cast<Impl::HaloData*>(data);
    const int a = Impl::id(o1), b = Impl::id(o2);
    const RobotPair pr{std::min(a, b), std::max(a, b)};
    const double sep = (d->m->p[a] - d->m->p[b]).norm();
    if (sep < d->best_sep) {
      d->best_sep = sep;
      d->pair = pr;
    }
    if (sep < d->m->gamma) d->out->below_gamma.push_back(pr);
    if (sep <= 2 * d->m->radius + 2 * d->m->contact_tolerance) {
      const double c = d->m->clearance(a, b);
      if (c <= d->m->contact_tolerance) d->out->contacts.push_back({pr, c});
    }
    return false;
  });
  // Overlapping pairs stop the distance query at 0, so it may miss the deepest one; every pair
  // closer than 2r is a halo candidate, and with one radius for all the closest centres are the
  // deepest overlap.
  if (hd.best_sep < out.min_separation) {
    out.nearest = hd.pair;
    out.min_separation = hd.best_sep;
    out.min_clearance = m.clearance(hd.pair.first, hd.pair.second);
  }
  std::sort(out.below_gamma.begin(), out.below_gamma.end());
  std::sort(out.contacts.begin(), out.contacts.end());
  return out;
}

}  // namespace bfsim

