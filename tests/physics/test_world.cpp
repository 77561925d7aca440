// Bullet world: bodies obey the applied force exactly, stay in the plane for d = 2, leaders do
// not move, and robots collide instead of passing through each other.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bfsim/physics/world.hpp"

using namespace bfsim;

namespace {
Scenario two(int d) {
  Scenario sc;
  sc.dimension = d;
  sc.collision = {0.5, 0.2};
  RobotSpec l, f;
  l.name = "L";
  l.role = Role::leader;
  l.start_W = l.target_W = Vec3(0, 0, 0);
  f.name = "F";
  f.role = Role::follower;
  f.start_W = Vec3(3, 0, 0);
  f.mass = 2.0;
  sc.robots = {l, f};
  return sc;
}

// `count` bodies scattered in a 3-D box [-half, half]^2 x [-z half, z half] (the first three
// leaders), for the line-of-sight tests; `shape(i, r)` gives body i its shape and size.
template <class SetShape>
Scenario scattered(std::mt19937_64& rng, int count, double half, double z, SetShape&& shape) {
  std::uniform_real_distribution<double> u(-half, half);
  Scenario sc;
  sc.dimension = 3;
  sc.collision = {0.1, 0.3};
  for (int i = 0; i < count; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.role = i < 3 ? Role::leader : Role::follower;
    r.start_W = Vec3(u(rng), u(rng), z * u(rng));
    shape(i, r);
    sc.robots.push_back(r);
  }
  return sc;
}

}  // namespace

TEST_CASE("a free follower integrates F = m a with semi-implicit Euler", "[world]") {
  World w(two(3));
  const double dt = 0.005;
  const Vec3 F(1.0, -2.0, 0.5);
  for (int k = 0; k < 100; ++k) w.step({Vec3::Zero(), F}, dt);
  const Vec3 a = F / 2.0;
  CHECK((w.velocity(1) - a * dt * 100).norm() < 1e-12);
  // x_N = x_0 + a dt^2 N (N + 1) / 2
  CHECK((w.position(1) - (Vec3(3, 0, 0) + a * dt * dt * 100 * 101 / 2)).norm() < 1e-12);
}

TEST_CASE("d = 2 bodies stay in the plane; leaders never move", "[world]") {
  World w(two(2));
  for (int k = 0; k < 200; ++k) w.step({Vec3(5, 5, 5), Vec3(0.3, 0.4, 7.0)}, 0.005);
  CHECK(w.position(1).z() == 0.0);
  CHECK(w.velocity(1).z() == 0.0);
  CHECK(w.position(0) == Vec3(0, 0, 0));
  CHECK(w.velocity(0) == Vec3(0, 0, 0));
}

TEST_CASE("a follower driven into a leader is stopped by the contact", "[world]") {
  for (int d : {2, 3}) {
    World w(two(d));
    double min_sep = 1e9;
    for (int k = 0; k < 600; ++k) {
      w.step({Vec3::Zero(), Vec3(-20, 0, 0)}, 0.005);  // pushes F toward L at (0,0)
      min_sep = std::min(min_sep, (w.position(1) - w.position(0)).norm());
    }
    INFO("d = " << d);
    CHECK(w.position(0) == Vec3(0, 0, 0));  // the static leader does not yield
    CHECK(min_sep > 0.4 - 0.02);            // bodies of radius 0.2: penetration stays small
    CHECK(min_sep < 0.4 + 0.01);            // and it did reach the leader
    CHECK(w.position(1).x() > 0);           // it did not pass through
  }
}

TEST_CASE("body kind is separate from role: a dynamic leader is pushed, a kinematic one is not",
          "[world]") {
  for (BodyKind kind : {BodyKind::dynamic, BodyKind::kinematic, BodyKind::static_body}) {
    Scenario sc = two(2);
    sc.robots[0].body = kind;  // the leader
    World w(sc);
    for (int k = 0; k < 600; ++k) w.step({Vec3::Zero(), Vec3(-20, 0, 0)}, 0.005);
    INFO("leader body " << to_string(kind));
    if (kind == BodyKind::dynamic) {
      CHECK(w.position(0).x() < -0.5);  // shoved along by the follower
    } else {
      CHECK(w.position(0) == Vec3(0, 0, 0));
    }
  }
}

TEST_CASE("each robot has its own shape and size in the physics", "[world]") {
  // A follower of radius 0.5 driven into a box leader of 1 x 0.4: it stops at 0.5 + 0.5 from the
  // box centre along x.
  Scenario sc = two(2);
  sc.robots[0].shape = Shape::box;
  sc.robots[0].size = Vec3(1.0, 0.4, 0.4);
  sc.robots[1].radius = 0.5;
  World w(sc);
  double min_x = 1e9;
  for (int k = 0; k < 600; ++k) {
    w.step({Vec3::Zero(), Vec3(-20, 0, 0)}, 0.005);
    min_x = std::min(min_x, w.position(1).x());
  }
  CHECK(min_x == Approx(1.0).margin(0.02));
}

TEST_CASE("line of sight: the segment query finds the body in between and ignores the ends",
          "[world]") {
  for (int d : {2, 3}) {
    Scenario sc;
    sc.dimension = d;
    sc.collision = {0.1, 0.2};
    for (int i = 0; i < 4; ++i) {
      RobotSpec r;
      r.name = "R" + std::to_string(i);
      r.role = i == 0 ? Role::leader : Role::follower;
      r.start_W = Vec3(2.0 * i, 0, 0);  // collinear on the x axis
      sc.robots.push_back(r);
    }
    sc.robots[3].start_W = Vec3(2, 1.0, 0);  // off the line
    World w(sc);
    INFO("d = " << d);
    // R0 -> R2 passes through R1.
    CHECK(w.first_hit(w.position(0), w.position(2), 0, 2) == std::optional<int>(1));
    // R1 -> R2: nothing in between.
    CHECK(w.first_hit(w.position(1), w.position(2), 1, 2) == std::nullopt);
    // R0 -> R3: the segment (0,0)-(2,1) comes nearest to R1's centre (2,0) at (1.6, 0.8),
    // 0.894 m away: R1 (radius 0.2) is missed.
    CHECK(w.first_hit(w.position(0), w.position(3), 0, 3) == std::nullopt);
    // After R1 moves off the line, R0 sees R2.
    for (int k = 0; k < 100; ++k) w.step({Vec3::Zero(), Vec3(0, 50, 0), Vec3::Zero(), Vec3::Zero()}, 0.005);
    REQUIRE(w.position(1).y() > 0.5);
    CHECK(w.first_hit(w.position(0), w.position(2), 0, 2) == std::nullopt);
  }
}

TEST_CASE("line of sight: the grid query agrees with every body tested, for random spheres and segments",
          "[world]") {
  // 400 spheres of two sizes scattered in a 3-D box, 3 000 random segments (short ones among
  // the bodies, long ones across the box and beyond it): the first hit the grid finds must be
  // the nearest sphere the segment truly enters (analytic), and none when none does.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-20, 20);
  const Scenario sc = scattered(rng, 400, 20, 0.25, [](int i, RobotSpec& r) {
    r.shape = Shape::sphere;
    r.radius = i % 2 ? 0.3 : 0.8;
  });
  World w(sc);
  auto entry = [&](const Vec3& a, const Vec3& b, int i) -> std::optional<double> {
    // The segment parameter where it enters sphere i, if it does (by more than 1e-6 m).
    const Vec3 c = sc.robots[i].start_W, ab = b - a;
    const double r = *sc.robots[i].radius;
    const double t = std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double miss = (a + t * ab - c).norm();
    if (std::abs(miss - r) < 1e-6) return -1.0;  // grazing: either answer is right
    // A ray starting or ending inside a sphere: Bullet's ray test reports no entry there.
    if ((a - c).norm() < r + 1e-6 || (b - c).norm() < r + 1e-6) return -1.0;
    if (miss > r) return std::nullopt;
    return t;  // only the order matters
  };
  int hits = 0, checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const int i = static_cast<int>(rng() % 400);
    Vec3 a = sc.robots[i].start_W, b;
    int j = -1;
    if (k % 3 == 0) {
      b = Vec3(2 * u(rng), 2 * u(rng), u(rng));  // long, leaving the box
    } else {
      j = static_cast<int>(rng() % 400);
      b = sc.robots[j].start_W;
    }
    if ((b - a).norm() < 1e-3) continue;
    std::optional<int> want;
    double best = INFINITY;
    bool grazing = false;
    for (int m = 0; m < 400; ++m) {
      if (m == i || m == j) continue;
      const auto t = entry(a, b, m);
      if (!t) continue;
      if (*t < 0) {
        grazing = true;
        continue;
      }
      if (*t < best) best = *t, want = m;
    }
    if (grazing) continue;  // (or an end inside another body)
    const auto got = w.first_hit(a, b, i, j);
    INFO("segment " << k << " from robot " << i);
    CHECK(got.has_value() == want.has_value());
    hits += want.has_value();
    ++checked;
  }
  CHECK(checked > 2500);
  CHECK(hits > 300);  // the case is not trivially empty
}

namespace {
// A crowd that keeps colliding: followers in a tight ring pushed at the centre and at each
// other by changing forces, a kinematic pusher sweeping through them, a static post, bodies of
// every shape. In d = 3 the same with spheres and boxes.
Scenario crowd(int d) {
  Scenario sc;
  sc.dimension = d;
  sc.collision = {0.5, 0.2};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  RobotSpec post;
  post.name = "post";
  post.role = Role::leader;
  post.start_W = post.target_W = Vec3(0, 0, 0);
  RobotSpec pusher = post;
  pusher.name = "pusher";
  pusher.start_W = pusher.target_W = Vec3(-3, 0.1, 0);
  pusher.body = BodyKind::kinematic;
  sc.robots = {post, pusher};
  for (int i = 0; i < 24; ++i) {
    RobotSpec f;
    f.name = "F" + std::to_string(i);
    f.role = Role::follower;
    const double a = 2 * M_PI * i / 24;
    f.start_W = Vec3(1.2 * std::cos(a) + 0.05 * u(rng), 1.2 * std::sin(a) + 0.05 * u(rng), d == 3 ? 0.3 * u(rng) : 0.0);
    f.mass = 1.0 + 0.5 * (i % 3);
    if (i % 6 == 5) {  // a few boxes among the cylinders (spheres in d = 3)
      f.shape = Shape::box;
      f.size = Vec3(0.3, 0.4, 0.35);
    }
    sc.robots.push_back(f);
  }
  return sc;
}

// Bit-for-bit equality of two vectors (distinguishes -0 from +0).
bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
}  // namespace

TEST_CASE("bfsim's stepping shortcuts give Bullet's own trajectory bit for bit, with and without contacts",
          "[world]") {
  for (int d : {2, 3}) {
    const Scenario sc = crowd(d);
    World fast(sc), reference(sc), switched(sc);  // switched: shortcuts off from step 750 on
    reference.use_reference_stepping(true);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> f_W(sc.robots.size(), Vec3::Zero());
    std::vector<Vec3> p_read, v_read;  // fast's motion as its step reads it back
    long differing = 0, differing_read = 0, touching_steps = 0, free_steps = 0;
    for (int k = 0; k < 1500; ++k) {
      // Phases: inward push (contacts), free flight outward (no contacts), random shoving.
      for (std::size_t i = 2; i < sc.robots.size(); ++i) {
        const Vec3 p = fast.position(static_cast<int>(i));
        const Vec3 r(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
        f_W[i] = k < 400 ? Vec3(-30 * p.x(), -30 * p.y(), d == 3 ? -30 * p.z() : 0.0) + 3 * r
                 : k < 700 ? Vec3(6 * p.x(), 6 * p.y(), 0) : 20 * r;
      }
      const double t = 0.005 * k;
      if (k == 750) switched.use_reference_stepping(true);
      for (World* w : {&fast, &reference, &switched}) {
        w->set_kinematic_position(1, Vec3(-3 + 0.8 * t, 0.1, 0));
        if (w == &fast) {
          w->step(f_W, 0.005, p_read, v_read);
        } else {
          w->step(f_W, 0.005);
        }
      }
      double closest = 1e9;
      for (std::size_t i = 0; i < sc.robots.size(); ++i) {
        const int ii = static_cast<int>(i);
        // The read-back (forces applied and motion read inside the step's passes), the static
        // post and the kinematic pusher included.
        if (!same_bits(p_read[i], reference.position(ii)) || !same_bits(v_read[i], reference.velocity(ii))) {
          ++differing_read;
        }
        for (const World* w : {&fast, &switched}) {
          if (!same_bits(w->position(ii), reference.position(ii)) || !same_bits(w->velocity(ii), reference.velocity(ii))) {
            ++differing;
          }
          const auto [lo, hi] = w->broadphase_box(ii);
          const auto [lo_ref, hi_ref] = reference.broadphase_box(ii);
          if (!same_bits(lo, lo_ref) || !same_bits(hi, hi_ref)) ++differing;  // the AABB shortcut
        }
        for (std::size_t j = 0; j < i; ++j) {
          closest = std::min(closest, (fast.position(ii) - fast.position(static_cast<int>(j))).norm());
        }
      }
      (closest < 0.4 + 1e-3 ? touching_steps : free_steps) += 1;
    }
    INFO("d = " << d << ": " << touching_steps << " steps with bodies touching, " << free_steps << " without");
    CHECK(differing == 0);
    CHECK(differing_read == 0);
    CHECK(p_read.size() == sc.robots.size());
    // A step of dt = 0 runs no integration: the motion is read after it, unchanged.
    fast.step(f_W, 0.0, p_read, v_read);
    for (int i = 0; i < sc.n(); ++i) CHECK((same_bits(p_read[i], fast.position(i)) && same_bits(v_read[i], fast.velocity(i))));
    CHECK(touching_steps > 100);  // the contact path (Bullet's solver) was exercised
    CHECK(free_steps > 100);      // and the contact-free one
    CHECK(fast.position(1).x() > -2);  // the pusher did sweep through
  }
}

TEST_CASE("line of sight: blocked() gives Bullet's answer, with its geometric fast path, on 10 000 random segments",
          "[world]") {
  // Spheres, upright cylinders and boxes of several sizes, some overlapping (segment ends inside
  // a third body), in 2-D (segments in the plane, where a cylinder fills its full radius) and
  // 3-D. blocked() stops at the first body and decides bodies the segment passes deep inside
  // without Bullet; it must agree with first_hit(), which asks Bullet's ray test about every
  // body near the segment, every time. When it says its answer holds for the reversed segment,
  // that must be true as well.
  for (int d : {2, 3}) {
    std::mt19937_64 rng(11 + d);
    std::uniform_real_distribution<double> u(-20, 20);
    Scenario sc;
    sc.dimension = d;
    sc.collision = {0.1, 0.3};
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      RobotSpec r;
      r.name = "R" + std::to_string(i);
      r.role = i < 3 ? Role::leader : Role::follower;
      r.start_W = Vec3(u(rng), u(rng), d == 3 ? 0.25 * u(rng) : 0.0);
      if (i >= n - 40) {  // overlapping another body
        r.start_W = sc.robots[static_cast<std::size_t>(i - 200)].start_W + Vec3(0.15, -0.1, d == 3 ? 0.05 : 0.0);
      }
      r.shape = i % 3 == 0 ? Shape::sphere : i % 3 == 1 ? Shape::cylinder : Shape::box;
      r.radius = i % 2 ? 0.3 : 0.8;
      if (i % 3 == 2) r.size = Vec3(0.6 + 0.1 * (i % 5), 0.5, 0.4);
      sc.robots.push_back(r);
    }
    World w(sc);
    int checked = 0, hits = 0, deep = 0, mismatches = 0, reversed_wrong = 0;
    std::ostringstream first_wrong;
    for (int k = 0; k < 10000; ++k) {
      const int i = static_cast<int>(rng() % n);
      const Vec3 a = w.position(i);
      Vec3 b;
      int j = -1;
      if (k % 4 == 0) {
        b = Vec3(2 * u(rng), 2 * u(rng), d == 3 ? u(rng) : 0.0);  // long, leaving the box
      } else if (k % 4 == 1) {
        b = a + Vec3(0.2 * u(rng), 0.2 * u(rng), d == 3 ? 0.2 * u(rng) : 0.0);  // short
      } else {
        j = static_cast<int>(rng() % n);
        b = w.position(j);
      }
      if (j == i) continue;
      bool symmetric = false;
      const bool got = w.blocked(a, b, i, j, &symmetric);
      const bool want = w.first_hit(a, b, i, j).has_value();
      if (got != want && mismatches++ == 0) {
        first_wrong << "first mismatch: segment " << k << " from robot " << i << " to " << j << "; ";
      }
      if (symmetric && w.first_hit(b, a, j, i).has_value() != got && reversed_wrong++ == 0) {
        first_wrong << "first reversed mismatch: segment " << k << " from robot " << i << " to " << j << "; ";
      }
      hits += want;
      deep += got && symmetric;  // a hit decided without Bullet
      ++checked;
    }
    INFO("d = " << d << ": " << checked << " segments, " << hits << " blocked, " << deep << " by the fast path; "
                << first_wrong.str());
    CHECK(mismatches == 0);
    CHECK(reversed_wrong == 0);
    CHECK(checked > 9900);
    CHECK(hits > 1500);  // not trivially empty
    CHECK(deep > 1000);  // the fast path is exercised
    CHECK(hits - deep > 100);  // and so is Bullet
  }
}

TEST_CASE("line of sight: a segment through the rim of an upright cylinder in 3-D hits it", "[world]") {
  // The cylinder (radius 0.5, height 1) reaches 0.71 m from its centre at its rims, further
  // than its radius: a segment passing 0.64 m from the centre, 0.45 m out and 0.45 m up, is
  // inside the body and must be found by the grid (it once kept only the radius).
  Scenario sc;
  sc.dimension = 3;
  sc.collision = {0.1, 0.5};
  for (int i = 0; i < 3; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.role = i == 0 ? Role::leader : Role::follower;
    r.shape = Shape::cylinder;
    r.start_W = Vec3(4.0 * (i - 1), 0.45, 0.45);
    sc.robots.push_back(r);
  }
  sc.robots[1].start_W = Vec3(0, 0, 0);
  World w(sc);
  CHECK(w.first_hit(w.position(0), w.position(2), 0, 2) == std::optional<int>(1));
  CHECK(w.blocked(w.position(0), w.position(2), 0, 2));
  CHECK(w.blocked(w.position(2), w.position(0), 2, 0));
  // 0.1 m further up it passes above the top face.
  const Vec3 up(0, 0, 0.1);
  CHECK(w.first_hit(w.position(0) + up, w.position(2) + up, 0, 2) == std::nullopt);
}

TEST_CASE("line of sight: two lanes queried at once answer as one thread does", "[world][threads]") {
  // 600 spheres, cylinders and boxes scattered in a box, 4 000 random segments: the answers (and
  // whether each holds both ways) of two threads querying at once, each on its own lane, are
  // those of one thread on lane 0.
  std::mt19937_64 rng(11);
  const Scenario sc = scattered(rng, 600, 15, 0.3, [](int i, RobotSpec& r) {
    r.shape = i % 3 == 0 ? Shape::sphere : i % 3 == 1 ? Shape::cylinder : Shape::box;
    if (r.shape == Shape::box) {
      r.size = Vec3(0.6, 0.4, 0.5);
    } else {
      r.radius = 0.35;
    }
  });
  const World w(sc);
  REQUIRE(w.lanes(2) == 2);
  REQUIRE(w.lanes(1) == 1);
  struct Query {
    Vec3 a, b;
    int i, j;
  };
  std::vector<Query> q;
  std::uniform_int_distribution<int> pick(0, 599);
  for (int k = 0; k < 4000; ++k) {
    const int i = pick(rng), j = pick(rng);
    if (i != j) q.push_back({w.position(i), w.position(j), i, j});
  }
  const auto answer = [&](std::size_t k, int lane) {
    bool symmetric = false;
    const bool hit = w.blocked(q[k].a, q[k].b, q[k].i, q[k].j, &symmetric, lane);
    return 2 * hit + symmetric;
  };
  std::vector<int> one(q.size()), two(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) one[k] = answer(k, 0);
  std::thread other([&] {
    for (std::size_t k = 1; k < q.size(); k += 2) two[k] = answer(k, 1);
  });
  for (std::size_t k = 0; k < q.size(); k += 2) two[k] = answer(k, 0);
  other.join();
  CHECK(two == one);
  const long hits = std::count_if(one.begin(), one.end(), [](int a) { return a >= 2; });
  CHECK(hits > 200);                               // many segments blocked
  CHECK(hits < static_cast<long>(q.size()) - 200);  // and many clear
}

TEST_CASE("line of sight: keyed queries of a moving team answer as the exact ones, tick after tick",
          "[world][threads]") {
  // 300 spheres, cylinders and boxes (three static) drift through each other's lines of sight
  // with velocities that change every 40 ticks; 1 500 pairs a few metres apart are asked about
  // at every tick under their own memo keys, the odd keys from a second thread on lane 1. A
  // second world, stepped alike, answers every query exactly (memo off): the answers must agree
  // at every tick, and an answer the memo says holds both ways must hold for the reversed
  // segment. The memo must have answered most queries, hidden and clear ones, while answers
  // switched.
  for (int d : {2, 3}) {
    INFO("d = " << d);
    std::mt19937_64 rng(5 + d);
    const Scenario sc = scattered(rng, 300, 13, d == 3 ? 0.06 : 0.0, [](int i, RobotSpec& r) {
      r.shape = i % 3 == 0 ? Shape::sphere : i % 3 == 1 ? Shape::cylinder : Shape::box;
      if (r.shape == Shape::box) {
        r.size = Vec3(0.6, 0.4, 0.5);
      } else {
        r.radius = 0.25 + 0.05 * (i % 4);
      }
    });
    Scenario planar = sc;
    planar.dimension = d;
    if (d == 2) {
      for (RobotSpec& r : planar.robots) r.start_W.z() = 0;
    }
    World memo(planar), exact(planar);
    exact.use_line_of_sight_memo(false);
    const int n = planar.n();
    struct Pair {
      int i, j;
    };
    std::vector<Pair> pairs;
    std::uniform_int_distribution<int> pick(0, n - 1);
    while (pairs.size() < 1500) {
      const int i = pick(rng), j = pick(rng);
      const double dist = (memo.position(i) - memo.position(j)).norm();
      if (i != j && dist > 1.5 && dist < 6) pairs.push_back({i, j});
    }
    std::vector<Vec3> velocity(static_cast<std::size_t>(n)), force(static_cast<std::size_t>(n));
    std::normal_distribution<double> speed(0, 0.2);  // [m/s]
    const double dt = 0.005;
    std::vector<int> got(pairs.size()), want(pairs.size()), last(pairs.size(), -1);
    long mismatches = 0, reversed_wrong = 0, switches = 0, hidden = 0, seen = 0, differing_p = 0;
    for (int tick = 0; tick < 400; ++tick) {
      if (tick % 40 == 0) {
        for (Vec3& v : velocity) v = Vec3(speed(rng), speed(rng), d == 3 ? 0.2 * speed(rng) : 0.0);
      }
      memo.memo_keys(pairs.size());
      memo.lanes(2);
      const auto ask = [&](std::size_t k, int lane) {
        const Pair& pr = pairs[k];
        bool symmetric = false;
        const bool hit = memo.blocked(memo.position(pr.i), memo.position(pr.j), pr.i, pr.j, &symmetric, lane,
                                      static_cast<int>(k));
        got[k] = 2 * hit + symmetric;
      };
      std::thread other([&] {
        for (std::size_t k = 1; k < pairs.size(); k += 2) ask(k, 1);
      });
      for (std::size_t k = 0; k < pairs.size(); k += 2) ask(k, 0);
      other.join();
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const Pair& pr = pairs[k];
        const Vec3 a = exact.position(pr.i), b = exact.position(pr.j);
        differing_p += a != memo.position(pr.i) || b != memo.position(pr.j);
        const bool hit = exact.blocked(a, b, pr.i, pr.j);
        mismatches += (got[k] >= 2) != hit;
        if (got[k] % 2 == 1) reversed_wrong += exact.blocked(b, a, pr.j, pr.i) != hit;
        switches += last[k] >= 0 && last[k] != static_cast<int>(hit);
        last[k] = hit;
        (hit ? hidden : seen) += 1;
      }
      for (int i = 0; i < n; ++i) {
        // A servo toward each body's velocity, time constant 0.1 s.
        const double mass = planar.robots[static_cast<std::size_t>(i)].mass;
        force[static_cast<std::size_t>(i)] = mass * (velocity[static_cast<std::size_t>(i)] - memo.velocity(i)) / 0.1;
      }
      for (int s = 0; s < 2; ++s) {
        memo.step(force, dt);
        exact.step(force, dt);
      }
    }
    const World::LineOfSightStats st = memo.line_of_sight_stats(), none = exact.line_of_sight_stats();
    INFO(mismatches << " mismatches, " << reversed_wrong << " wrong both ways, " << switches << " switches, " << hidden
                    << " hidden, " << seen << " clear; memo " << st.memo_hits << " hits (" << st.memo_hits_blocked
                    << " hidden), " << st.exact << " exact, " << st.kept << " kept");
    CHECK(differing_p == 0);
    CHECK(mismatches == 0);
    CHECK(reversed_wrong == 0);
    CHECK(switches > 500);                     // lines of sight did open and close
    CHECK(hidden > 50000);
    CHECK(seen > 50000);
    CHECK(st.memo_hits > 80000);                          // of 600 000 queries
    CHECK(st.memo_hits_blocked > 20000);                  // hidden ones
    CHECK(st.memo_hits - st.memo_hits_blocked > 20000);   // and clear ones
    CHECK(st.memo_hits + st.exact == 600000);  // every query under a key was counted once
    CHECK(none.memo_hits == 0);
  }
}

namespace {
StaticBody box_at(const Vec3& size, const Vec3& p_W, double yaw = 0) {
  StaticBody o;
  o.shape.kind = Shape::box;
  o.shape.size = size;
  o.shape.radius = size.x() / 2;
  o.position_W = p_W;
  o.yaw = yaw;
  return o;
}
World with_obstacles(const Scenario& sc, const std::vector<StaticBody>& obstacles) {
  std::vector<Vec3> p, v(sc.robots.size(), Vec3::Zero());
  for (const RobotSpec& r : sc.robots) p.push_back(r.start_W);
  return World(sc, p, v, obstacles);
}
}  // namespace

TEST_CASE("regression: a wall between two robots blocks their line of sight as body robots + 0", "[world][obstacle]") {
  const Scenario sc = two(3);  // spheres r = 0.2 at x = 0 and x = 3
  const Vec3 a(0, 0, 0), b(3, 0, 0);
  World open = with_obstacles(sc, {});
  CHECK(open.obstacles() == 0);
  CHECK_FALSE(open.first_hit(a, b, 0, 1).has_value());
  CHECK_FALSE(open.blocked(a, b, 0, 1));
  World walled = with_obstacles(sc, {box_at(Vec3(0.2, 4, 4), Vec3(1.5, 0, 0))});
  REQUIRE(walled.robots() == 2);
  REQUIRE(walled.obstacles() == 1);
  const auto hit = walled.first_hit(a, b, 0, 1);
  REQUIRE(hit.has_value());
  CHECK(*hit == 2);
  CHECK(walled.is_obstacle(*hit));
  bool symmetric = true;
  CHECK(walled.blocked(a, b, 0, 1, &symmetric));
  CHECK_FALSE(symmetric);  // Bullet's ray test decided it
  // Under a memo key too, tick after tick (the memo keeps robot answers only).
  walled.memo_keys(1);
  for (int k = 0; k < 3; ++k) {
    walled.step({Vec3::Zero(), Vec3::Zero()}, 0.005);
    CHECK(walled.blocked(a, b, 0, 1, nullptr, 0, 0));
  }
  // Above the wall's top (z = 2) the line is clear; the wall is nearer than robot 1 behind it.
  CHECK_FALSE(walled.first_hit(Vec3(0, 0, 2.5), Vec3(3, 0, 2.5), -1, -1).has_value());
  CHECK(walled.first_hit(Vec3(-1, 0, 0), Vec3(4, 0, 0), 0, -1) == std::optional<int>(2));
}

TEST_CASE("regression: a robot driven into a box stops at its face within 1 cm", "[world][obstacle]") {
  for (double yaw : {0.0, std::acos(-1.0) / 2}) {  // a quarter turn leaves the 1 m cube the same
    const Scenario sc = two(3);  // follower: sphere r = 0.2, mass 2, at x = 3
    World w = with_obstacles(sc, {box_at(Vec3(1, 1, 1), Vec3(5, 0, 0), yaw)});  // face at x = 4.5
    double x_max = 0;
    for (int k = 0; k < 600; ++k) {  // 4 N for 3 s: 9 m free, so it reaches the box at speed
      w.step({Vec3::Zero(), Vec3(4, 0, 0)}, 0.005);
      x_max = std::max(x_max, w.position(1).x());
    }
    INFO("yaw " << yaw << ", x " << w.position(1).x() << ", furthest " << x_max);
    CHECK(w.position(1).x() > 4.3 - 0.01);  // resting against the face: 4.5 - r
    CHECK(x_max < 4.3 + 0.01);              // never more than 1 cm inside
    CHECK(std::abs(w.position(1).y()) < 1e-9);
    CHECK(std::abs(w.position(0).x()) < 1e-12);  // the leader did not move
  }
}

TEST_CASE("regression: yaw and yaw rate are reported and accepted, 0 and unchanged by motion", "[world][yaw]") {
  World w(two(2));
  const double dt = 0.005;
  for (int k = 0; k < 20; ++k) w.step({Vec3::Zero(), Vec3(1, 0.5, 0)}, dt);
  CHECK(w.yaw(1) == 0.0);  // a pushed omnidirectional robot does not turn
  CHECK(w.yaw_rate(1) == 0.0);
  w.set_yaw(1, 0.3);
  CHECK(w.yaw(1) == Approx(0.3).margin(1e-12));
  const Vec3 p = w.position(1), v = w.velocity(1);
  w.step({Vec3::Zero(), Vec3(1, 0.5, 0)}, dt);
  CHECK(w.yaw(1) == Approx(0.3).margin(1e-12));  // stays where it was set
  // Its motion is the free F = m a step (semi-implicit Euler), turned or not.
  const Vec3 v1 = v + Vec3(1, 0.5, 0) / 2.0 * dt;
  CHECK((w.velocity(1) - v1).norm() < 1e-12);
  CHECK((w.position(1) - (p + v1 * dt)).norm() < 1e-12);
  w.set_yaw_rate(1, 2.0);
  CHECK(w.yaw_rate(1) == 2.0);
  for (int k = 0; k < 10; ++k) w.step({Vec3::Zero(), Vec3::Zero()}, dt);
  CHECK(w.yaw(1) == Approx(0.3 + 2.0 * 10 * dt).margin(1e-9));
  CHECK(w.position(1).z() == 0.0);  // still in the plane
}

namespace {
// side x side robots 1 m apart, listed row by row as a generated lattice lists them (the first
// three leaders), of the given radius.
Scenario rows(int side, double radius) {
  Scenario sc;
  sc.dimension = 2;
  sc.collision = {radius / 2, radius};
  for (int i = 0; i < side * side; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.role = i < 3 ? Role::leader : Role::follower;
    r.start_W = r.target_W = Vec3(i % side, i / side, 0);
    sc.robots.push_back(r);
  }
  return sc;
}
}  // namespace

TEST_CASE("a big team's broadphase tree is balanced when built and stays so as the team moves", "[world][scale]") {
  // 4 096 robots in rows of 64, 1 m apart, in the order a generated lattice lists them: grown one
  // leaf at a time, Bullet's tree over them had depth 127 (physics/world.cpp balances it).
  constexpr int side = 64, n = side * side;
  const Scenario sc = rows(side, 0.2);
  World w(sc);
  const int balanced = static_cast<int>(std::ceil(std::log2(n))) + 2;  // a perfect tree: log2(n) + 1
  CHECK(w.broadphase_stats().leaves == n);
  CHECK(w.broadphase_stats().depth <= balanced);
  // Every follower pulled toward the lattice's centre for 1 s: most leave their fat boxes and
  // are put back into the tree many times.
  std::vector<Vec3> f_W(n, Vec3::Zero());
  const Vec3 centre(side / 2.0, side / 2.0, 0);
  for (int k = 0; k < 200; ++k) {
    for (int i = 3; i < n; ++i) f_W[i] = 2.0 * (centre - w.position(i)).normalized() - 0.5 * w.velocity(i);
    w.step(f_W, 0.005);
  }
  INFO("depth after moving: " << w.broadphase_stats().depth);
  CHECK(w.broadphase_stats().leaves == n);
  CHECK(w.broadphase_stats().depth <= 2 * balanced);
  CHECK((w.position(n - 1) - Vec3(side - 1, side - 1, 0)).norm() > 0.3);  // the corner robot did move
}

TEST_CASE("a big world's leaves start fat: the first steps of a moving team put none back", "[world][scale]") {
  // Bullet gives a leaf its margin only when the body first leaves its box, which in a run's
  // first steps is every body at once (physics/world.cpp, fatten). Small worlds keep that.
  for (const int side : {64, 16}) {
    const int n = side * side;
    const Scenario sc = rows(side, 0.1);
    World w(sc);
    std::vector<std::pair<Vec3, Vec3>> leaf0(n);
    double least_margin = 1e9;
    for (int i = 0; i < n; ++i) leaf0[i] = w.broadphase_leaf(i);
    for (int i = 3; i < n; ++i) {  // the followers (the three leaders are static)
      const auto [lo, hi] = w.broadphase_box(i);
      least_margin = std::min({least_margin, (lo - leaf0[i].first).minCoeff(), (leaf0[i].second - hi).minCoeff()});
    }
    std::vector<Vec3> f_W(n, Vec3(2, 1, 0));  // 1 kg robots: 2.5 mm in two steps
    for (int k = 0; k < 2; ++k) w.step(f_W, 0.005);
    int put_back = 0;
    for (int i = 3; i < n; ++i) put_back += w.broadphase_leaf(i) != leaf0[i];
    INFO(n << " robots: least margin " << least_margin);
    if (n >= 4096) {
      CHECK(least_margin > 0.049);  // Bullet's 0.05, less the nanometre
      CHECK(put_back == 0);
    } else {
      CHECK(least_margin == 0);
      CHECK(put_back == n - 3);  // every follower, in the second step
    }
  }
}

TEST_CASE("a big team's one-pass prediction and AABB update give Bullet's own trajectory bit for bit",
          "[world][scale]") {
  // 4 096 robots (the size from which PlanarWorld fuses the passes), 1 m apart: random shoves,
  // then a few robots fast enough for CCD sweeps (each such step takes the two passes), then
  // rows pushed into each other (contacts). The forces and the motion go through the step's own
  // passes (World::step with p_W, v_W), and one robot is turned from outside.
  const double radius = 0.1, dt = 0.005;  // CCD sweeps a body moving more than radius / 2 per step
  constexpr int side = 64, n = side * side;
  const Scenario sc = rows(side, radius);
  World fast(sc), reference(sc);
  reference.use_reference_stepping(true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> f_W(n, Vec3::Zero()), p_read, v_read;
  long differing = 0, differing_boxes = 0;
  double fastest = 0;
  bool touched = false;
  constexpr int steps = 240;
  for (int k = 0; k < steps; ++k) {
    for (int i = 3; i < n; ++i) {
      const Vec3 v = fast.velocity(i);
      if (k < 80) {
        f_W[i] = Vec3(u(rng), u(rng), 0) - 0.2 * v;
      } else if (k < 120) {
        // A kick to 15 m/s and back to rest, 0.15 m in all (the neighbours are 0.8 m away).
        const double kick = k == 100 || k == 101 ? 1500.0 : k == 102 || k == 103 ? -1500.0 : 0.0;
        f_W[i] = i % 509 == 0 && kick != 0 ? Vec3(kick, 0, 0) : -2.0 * v;
      } else {
        f_W[i] = Vec3(0, (i / side) % 2 == 0 ? 10.0 : -10.0, 0) - 2.0 * v;  // rows 2k and 2k+1 meet
      }
    }
    if (k == 50) {
      // A body turned from outside between two steps: its next prediction is no longer the
      // upright one the integration made ahead (the boxes below would differ).
      for (World* w : {&fast, &reference}) w->set_yaw_rate(777, 0.3);
    }
    fast.step(f_W, dt, p_read, v_read);
    reference.step(f_W, dt);
    for (int i = 0; i < n; ++i) {
      if (!same_bits(fast.position(i), reference.position(i)) || !same_bits(fast.velocity(i), reference.velocity(i))) {
        ++differing;
      }
      if (!same_bits(p_read[i], reference.position(i)) || !same_bits(v_read[i], reference.velocity(i))) ++differing;
      const auto [lo, hi] = fast.broadphase_box(i);
      const auto [lo_ref, hi_ref] = reference.broadphase_box(i);
      if (!same_bits(lo, lo_ref) || !same_bits(hi, hi_ref)) ++differing_boxes;
      fastest = std::max(fastest, fast.velocity(i).norm());
    }
    if (k == steps - 1) {
      for (int i = 0; i + side < n && !touched; i += 2 * side) {
        touched = (fast.position(i + side) - fast.position(i)).norm() < 2 * radius + 1e-3;
      }
    }
  }
  const long one_pass = fast.broadphase_stats().one_pass_steps;
  const long ahead = fast.broadphase_stats().predicted_ahead;
  INFO(one_pass << " of " << steps << " steps in one pass; fastest " << fastest << " m/s; " << ahead
                << " body predictions made ahead");
  CHECK(differing == 0);
  CHECK(differing_boxes == 0);
  // Two passes in the first step (no motion known yet) and in the one step that sweeps the
  // kicked robots (at 15 m/s, 0.075 m a step); one pass in every other, contacts included.
  CHECK(one_pass == steps - 2);
  // Every follower's prediction in every one-pass step came from the step before's integration,
  // but robot 777's once it turned (steps 51 on: not upright any more).
  CHECK(ahead == one_pass * (n - 3) - (steps - 51));
  CHECK(fastest * dt > radius / 2);  // some robot did move more than its CCD threshold in a step
  CHECK(touched);                   // the rows met
  CHECK(reference.broadphase_stats().one_pass_steps == 0);
}
