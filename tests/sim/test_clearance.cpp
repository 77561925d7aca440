// Clearance monitor (FCL): distances against the analytic values for the shapes bfsim uses.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "bfsim/sim/clearance.hpp"
#include "bfsim/sim/obstacle_clearance.hpp"

using namespace bfsim;

namespace {
Scenario team(int d, int n, double radius, double gamma) {
  Scenario sc;
  sc.dimension = d;
  sc.collision = {gamma, radius};
  for (int i = 0; i < n; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.start_W = Vec3(3.0 * i, 0, 0);
    r.target_W = r.start_W;
    sc.robots.push_back(r);
  }
  return sc;
}
}  // namespace

TEST_CASE("clearance of two robots matches separation - 2 radius", "[clearance]") {
  for (int d : {2, 3}) {
    ClearanceMonitor mon(team(d, 2, 0.2, 0.5));
    for (double sep : {2.0, 1.0, 0.6, 0.45, 0.41, 0.40, 0.39, 0.3}) {
      const Vec3 dir = d == 2 ? Vec3(0.6, 0.8, 0) : Vec3(0.48, 0.6, 0.64);
      const auto r = mon.measure({Vec3(1, 2, 0), Vec3(1, 2, 0) + sep * dir});
      INFO("d = " << d << ", separation " << sep);
      CHECK(r.min_separation == Approx(sep).epsilon(1e-12));
      if (sep > 0.4) CHECK(r.min_clearance == Approx(sep - 0.4).margin(1e-6));
      if (sep <= 0.4) CHECK(r.min_clearance <= 1e-6);  // GJK tolerance at touching
      if (sep < 0.4) CHECK(r.min_clearance == Approx(sep - 0.4).margin(1e-6));
      CHECK(r.below_gamma.size() == (sep < 0.5 ? 1u : 0u));
      CHECK(r.contacts.size() == (sep <= 0.4 ? 1u : 0u));  // touching counts
    }
  }
}

TEST_CASE("the broadphase finds the nearest pair and every pair below gamma", "[clearance]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 12);
  for (int d : {2, 3}) {
    const int n = 80;
    ClearanceMonitor mon(team(d, n, 0.1, 0.9));
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<Vec3> p;
      for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
      const auto r = mon.measure(p);
      // Brute force reference.
      double best = 1e300;
      std::vector<RobotPair> below;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          const double s = (p[i] - p[j]).norm();
          best = std::min(best, s);
          if (s < 0.9) below.push_back({i, j});
        }
      CHECK(r.min_separation == Approx(best).epsilon(1e-9));
      CHECK(r.min_clearance == Approx(best - 0.2).margin(1e-6));
      CHECK(r.below_gamma == below);
    }
  }
}

namespace {

// Analytic surface clearance of two bodies that do not rotate: spheres, upright cylinders at
// the same height (d = 2, in-plane discs) and axis-aligned boxes.
double box_gap(const Vec3& d, const Vec3& half_sum) {
  return (d.cwiseAbs() - half_sum).cwiseMax(0.0).norm();
}
double analytic_clearance(const Scenario& sc, int i, int j, const std::vector<Vec3>& p) {
  const Vec3 d = p[j] - p[i];
  const bool bi = sc.shape_of(i) == Shape::box, bj = sc.shape_of(j) == Shape::box;
  auto planar = [&](Vec3 v) {
    if (sc.dimension == 2) v.z() = 0;
    return v;
  };
  if (!bi && !bj) return planar(d).norm() - sc.radius_of(i) - sc.radius_of(j);
  if (bi && bj) return box_gap(d, (sc.box_size_of(i) + sc.box_size_of(j)) / 2);
  const int box = bi ? i : j, round = bi ? j : i;
  Vec3 rel = p[round] - p[box];
  const Vec3 half = sc.box_size_of(box) / 2;
  if (sc.dimension == 2) rel.z() = 0;
  return box_gap(rel, half) - sc.radius_of(round);
}

Scenario mixed(int d, int n, double gamma, std::mt19937& rng) {
  std::uniform_real_distribution<double> r(0.05, 0.6), e(0.1, 1.0);
  Scenario sc;
  sc.dimension = d;
  sc.collision = {gamma, 0.2};
  for (int i = 0; i < n; ++i) {
    RobotSpec rb;
    rb.name = "R" + std::to_string(i);
    if (i % 3 == 2) {
      rb.shape = Shape::box;
      rb.size = Vec3(e(rng), e(rng), d == 2 ? 0.4 : e(rng));
    } else {
      rb.shape = d == 2 ? Shape::cylinder : Shape::sphere;
      rb.radius = r(rng);
    }
    sc.robots.push_back(rb);
  }
  return sc;
}

}  // namespace

TEST_CASE("mixed bodies: the nearest pair by surface, every contact and gamma pair, exactly",
          "[clearance]") {
  std::mt19937 rng(11);
  for (int d : {2, 3}) {
    const int n = 60;
    const Scenario sc = mixed(d, n, 1.0, rng);
    REQUIRE_FALSE(sc.uniform_bodies());
    std::uniform_real_distribution<double> u(0, 9);
    std::vector<Vec3> p0;
    for (int i = 0; i < n; ++i) p0.emplace_back(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
    ClearanceMonitor mon(sc, p0);
    for (int trial = 0; trial < 8; ++trial) {
      std::vector<Vec3> p;
      for (int i = 0; i < n; ++i) p.push_back(p0[i] + 0.3 * trial * Vec3(std::sin(i + trial), std::cos(3.0 * i), d == 3 ? std::sin(2.0 * i) : 0.0));
      const auto r = mon.measure(p);
      double best_c = 1e300, best_s = 1e300;
      RobotPair pair_c{0, 0};
      std::vector<RobotPair> below, touching;
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          const double c = analytic_clearance(sc, i, j, p);
          const double s = (p[i] - p[j]).norm();
          if (c < best_c) {
            best_c = c;
            pair_c = {i, j};
          }
          best_s = std::min(best_s, s);
          if (s < 1.0) below.push_back({i, j});
          if (c < -1e-4) touching.push_back({i, j});  // clearly overlapping
        }
      }
      INFO("d = " << d << ", trial " << trial);
      CHECK(r.min_separation == Approx(best_s).epsilon(1e-12));
      if (best_c > 0) CHECK(r.min_clearance == Approx(best_c).margin(2e-6));  // GJK for cylinders/boxes
      if (best_c <= 0) CHECK(r.min_clearance <= 1e-6);
      if (best_c > 1e-4) CHECK(r.nearest_surface == pair_c);
      CHECK(r.below_gamma == below);
      for (const RobotPair& t : touching) {
        CHECK(std::any_of(r.contacts.begin(), r.contacts.end(), [&](const auto& c) { return c.first == t; }));
      }
    }
  }
}

TEST_CASE("a big and a small robot: the nearest pair by surface is not the nearest by centre",
          "[clearance]") {
  Scenario sc;
  sc.dimension = 3;
  sc.collision = {0.1, 0.1};
  for (const auto& [name, radius] : std::vector<std::pair<std::string, double>>{{"big", 2.0}, {"a", 0.1}, {"b", 0.1}}) {
    RobotSpec r;
    r.name = name;
    r.radius = radius;
    sc.robots.push_back(r);
  }
  // a-b are 1 m apart centre to centre (clearance 0.8); big-a 2.5 m (clearance 0.4).
  const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(2.5, 0, 0), Vec3(3.5, 0, 0)};
  ClearanceMonitor mon(sc, p);
  for (int tick = 0; tick < 2; ++tick) {  // first tick and a tick with hints
    const auto r = mon.measure(p);
    CHECK(r.nearest == RobotPair{1, 2});
    CHECK(r.min_separation == Approx(1.0));
    CHECK(r.nearest_surface == RobotPair{0, 1});
    CHECK(r.min_clearance == Approx(0.4).margin(1e-9));
  }
}

// ---- meshes: the monitor's clearance against FCL's own distance, computed here -------------

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include "bfsim/scenario/mesh.hpp"
#include "support.hpp"

namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Brute force: distance from a point to the mesh surface placed at `at`.
double point_to_mesh(const Vec3& p, const TriangleMesh& m, const Vec3& at) {
  double best = 1e300;
  for (const auto& t : m.triangles) {
    const Vec3 q = closest_on_triangle(p, m.vertices[t[0]] + at, m.vertices[t[1]] + at, m.vertices[t[2]] + at);
    best = std::min(best, (q - p).norm());
  }
  return best;
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh(const TriangleMesh& m) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  for (const auto& t : m.triangles) tris.emplace_back(t[0], t[1], t[2]);
  model->beginModel();
  model->addSubModel(m.vertices, tris);
  model->endModel();
  return model;
}

double fcl_distance(const std::shared_ptr<fcl::CollisionGeometryd>& a, const Vec3& pa,
                    const std::shared_ptr<fcl::CollisionGeometryd>& b, const Vec3& pb) {
  fcl::CollisionObjectd oa(a), ob(b);
  oa.setTranslation(pa);
  ob.setTranslation(pb);
  oa.computeAABB();
  ob.computeAABB();
  fcl::DistanceRequestd req;
  fcl::DistanceResultd res;
  fcl::distance(&oa, &ob, req, res);
  return res.min_distance;
}

}  // namespace

TEST_CASE("mesh robots: clearance is FCL's surface distance, separation centre to centre", "[clearance][mesh]") {
  const std::string quad_path = test::source_path("assets/meshes/quadrotor.obj");
  const std::string rover_path = test::source_path("assets/meshes/ground_robot.obj");
  const TriangleMesh quad = load_mesh(quad_path), rover = load_mesh(rover_path);
  Scenario sc = team(3, 3, 0.15, 0.3);
  sc.robots[0].shape = Shape::mesh;
  sc.robots[0].mesh = quad_path;
  sc.robots[1].shape = Shape::mesh;
  sc.robots[1].mesh = rover_path;
  // robot 2: a sphere of radius 0.15
  ClearanceMonitor mon(sc);
  const auto q = bvh(quad), r = bvh(rover);
  const auto ball = std::make_shared<fcl::Sphered>(0.15);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Quadrotor at the origin, the rover and the sphere scattered around it, not overlapping.
    const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(0.55 + u(rng), u(rng), 0.3 * u(rng)),
                              Vec3(u(rng), 0.5 + u(rng), 0.2 + 0.4 * u(rng))};
    const double qr = fcl_distance(q, p[0], r, p[1]);
    const double qs = fcl_distance(q, p[0], ball, p[2]);
    const double rs = fcl_distance(r, p[1], ball, p[2]);
    if (std::min({qr, qs, rs}) <= 1e-3) continue;  // overlap: not this test's question
    ++checked;
    // The sphere against the meshes, by brute force over the triangles (independent of FCL).
    CHECK(qs == Approx(point_to_mesh(p[2], quad, p[0]) - 0.15).margin(1e-9));
    CHECK(rs == Approx(point_to_mesh(p[2], rover, p[1]) - 0.15).margin(1e-9));
    ClearanceHint fresh;  // every trial measured from scratch
    const ClearanceReading got = mon.measure(p, fresh);
    INFO("trial " << trial << ": qr " << qr << " qs " << qs << " rs " << rs);
    CHECK(got.min_clearance == Approx(std::min({qr, qs, rs})).margin(1e-9));
    const double s01 = (p[0] - p[1]).norm(), s02 = (p[0] - p[2]).norm(), s12 = (p[1] - p[2]).norm();
    CHECK(got.min_separation == Approx(std::min({s01, s02, s12})).margin(1e-12));
    const RobotPair by_surface = qr <= std::min(qs, rs) ? RobotPair{0, 1} : qs <= rs ? RobotPair{0, 2} : RobotPair{1, 2};
    CHECK(got.nearest_surface == by_surface);
    CHECK(got.contacts.empty());
  }
  CHECK(checked >= 20);
}

TEST_CASE("two flat quadrotors: stacked they are nearer by surface than side by side", "[clearance][mesh]") {
  const std::string quad_path = test::source_path("assets/meshes/quadrotor.obj");
  Scenario sc = team(3, 4, 0.2, 0.0);
  for (int i = 0; i < 4; ++i) {
    sc.robots[i].shape = Shape::mesh;
    sc.robots[i].mesh = quad_path;
  }
  ClearanceMonitor mon(sc);
  // 0-1 side by side 0.45 m apart; 2-3 stacked 0.08 m apart.
  const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(0.45, 0, 0), Vec3(5, 5, 0), Vec3(5, 5, 0.08)};
  const auto got = mon.measure(p);
  CHECK(got.nearest == RobotPair{2, 3});
  CHECK(got.min_separation == Approx(0.08));
  CHECK(got.nearest_surface == RobotPair{2, 3});
  // The nearest features: the lower one's rotor rim (top z = 0.035, 0.09 m from the axis on the
  // diagonal) and the upper one's hub rim (bottom z = 0.08 - 0.025, 0.07 m from the axis):
  // 0.02 m apart vertically and 0.02 m horizontally.
  CHECK(got.min_clearance == Approx(std::hypot(0.02, 0.02)).margin(1e-6));
  // Side by side the gap is between rotor discs (radius 0.08 at 0.17 m on the diagonals).
  const std::vector<Vec3> side{Vec3(0, 0, 0), Vec3(0.45, 0, 0), Vec3(5, 5, 0), Vec3(5, 5, 0.4)};
  const auto s2 = mon.measure(side);
  CHECK(s2.nearest == RobotPair{2, 3});          // nearest centres: 0.40 m
  CHECK(s2.nearest_surface == RobotPair{0, 1});  // nearest surfaces: rotor tips 0.0496 m apart
  CHECK(s2.min_separation == Approx(0.4));
  // Rotor discs (16-gons of radius 0.08 centred 0.17 m out on the diagonals) reach
  // x = 0.17 cos 45 deg + 0.08 from each centre.
  CHECK(s2.min_clearance == Approx(0.45 - 2 * (0.17 * std::cos(std::numbers::pi / 4) + 0.08)).margin(1e-6));
  // Overlapping stacked quadrotors are a contact with a negative clearance.
  const std::vector<Vec3> hit{Vec3(0, 0, 0), Vec3(0.45, 0, 0), Vec3(5, 5, 0), Vec3(5, 5, 0.04)};  // hubs overlap
  const auto s3 = mon.measure(hit);
  REQUIRE(s3.contacts.size() == 1);
  CHECK(s3.contacts[0].first == RobotPair{2, 3});
  CHECK(s3.min_clearance <= 0);
}

TEST_CASE("regression: robot-obstacle clearance equals the hand-computed gap, apart from the robot minimum",
          "[clearance][obstacle]") {
  const Scenario sc = team(3, 2, 0.5, 0.5);  // spheres r = 0.5 at x = 0 and x = 3
  StaticBody box;  // unit cube at x = 6, turned 45 degrees: its vertical edge nearest, at x = 6 - sqrt(2)/2
  box.shape.kind = Shape::box;
  box.shape.size = Vec3(1, 1, 1);
  box.shape.radius = 0.5;
  box.position_W = Vec3(6, 0, 0);
  box.yaw = std::numbers::pi / 4;
  StaticBody post;  // upright cylinder r = 0.3, h = 1 at y = -2
  post.shape.kind = Shape::cylinder;
  post.shape.radius = 0.3;
  post.shape.height = 1;
  post.position_W = Vec3(0, -2, 0);
  const std::vector<Vec3> p0 = {Vec3(0, 0, 0), Vec3(3, 0, 0)};
  ClearanceMonitor mon(sc, p0);
  CHECK(mon.measure(p0).min_clearance == Approx(2.0).margin(1e-9));  // robot-robot, apart
  ObstacleClearance obs(sc, {box, post});
  auto r = obs.measure(p0);
  CHECK(r.min_clearance == Approx(2 - 0.3 - 0.5).margin(1e-9));
  CHECK(r.nearest == std::pair<int, int>(0, 1));
  r = obs.measure({Vec3(0, 10, 0), Vec3(3, 0, 0)});  // robot 0 far away: robot 1 to the box
  CHECK(r.min_clearance == Approx(6 - std::sqrt(0.5) - 3 - 0.5).margin(1e-9));
  CHECK(r.nearest == std::pair<int, int>(1, 0));
  r = obs.measure({Vec3(0, 10, 0), Vec3(5.0, 0, 0)});  // robot 1 into the box: overlapping
  CHECK(r.min_clearance == Approx(6 - std::sqrt(0.5) - 5 - 0.5).margin(1e-6));
  CHECK(std::isinf(ObstacleClearance(sc, {}).measure(p0).min_clearance));
}
