// Benchmark harness: bfsim's simulation loop against a bare loop of the same bodies (Bullet
// stepping plus the same FCL queries, no bfsim layers) and against Bullet stepping alone,
// alternating in one run, per case: robots, simulated seconds, wall seconds, real-time factor,
// time per robot-step, peak memory, the ratio bfsim / bare, and the ceiling columns. 200 Hz
// physics, 100 Hz control, clearance every tick, no rendering. Each case runs in its own process
// so peak memory is its own.
//
// The ceiling columns (every case but occlusion): "bullet" is the bare loop without FCL — the
// same bodies and the same servo forces, Bullet's stepSimulation only, Bullet's default world —
// and "world" is the same loop on bfsim's physics::World (bfsim's Bullet configuration). bfsim
// cannot run faster than its own World stepping alone.
//
// The recording cases ("N-bin": record.format binary every tick, "N-csv10": CSV every 10 control
// ticks, "N-csv": CSV every tick, the default recording) run bfsim through run_scenario(...) into
// a fresh temporary folder, as `bfsim run` does; their wall time is the whole call (recorder
// set-up, every tick, summary, commit).
//
// The last column, "x1000", is the case's time per robot-step over the "1000" case's of the same
// invocation (1.0: a flat cost per robot; "-" when the 1000 case did not run before it).
//
// The occlusion cases ("occl-N") compare bfsim with `sensing: {occlusion: true}` against bfsim on
// the same team without it: there the "bare" columns are bfsim without occlusion, and the ratio
// is the cost of occlusion (line-of-sight queries for every graph edge at every tick).
//
// Usage: build/bench_sim [--smoke] [--markdown]
//          [--cases paper,100,1000,10000,100000,3d,10000-bin,10000-csv10,10000-csv,occl-1000,occl-10000]
//          [--only bfsim|bare|bullet|world]   (one loop, once per case: for perf record)
#include <btBulletDynamicsCommon.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/app/run.hpp"
#include "bfsim/physics/world.hpp"
#include "bfsim/sim/simulate.hpp"
#include "bench_team.hpp"

using namespace bfsim;
using Clock = std::chrono::steady_clock;

namespace {

enum class Record { none, binary_every_tick, csv_every_10, csv_every_tick };

struct Case {
  std::string label;
  int robots = 0;      // 0: the paper scenario
  int dimension = 2;
  double seconds = 1;  // simulated
  bool occlusion = false;  // bfsim with occlusion against bfsim without (instead of the bare loop)
  Record record = Record::none;  // bfsim through run_scenario into a temporary run folder
};

long peak_rss_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}
long rss_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

// The same bodies as bfsim, written directly against Bullet (its default world): a proportional
// velocity servo toward each target, Bullet stepped at the physics rate.
struct BareBullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btCollisionShape> shape;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<btVector3> target;  // [m]
  double dt = 0, motor_tau = 0;   // [s]

  explicit BareBullet(const Scenario& sc) : dt(sc.physics.step), motor_tau(sc.physics.motor_tau) {
    world.setGravity(btVector3(0, 0, 0));
    const double r = sc.collision.radius;
    const bool planar = sc.dimension == 2;
    if (planar) {
      shape = std::make_unique<btCylinderShapeZ>(btVector3(r, r, r));
    } else {
      shape = std::make_unique<btSphereShape>(r);
    }
    for (const RobotSpec& s : sc.robots) {
      const double mass = s.role == Role::follower ? 1.0 : 0.0;
      btVector3 inertia(0, 0, 0);
      if (mass > 0) shape->calculateLocalInertia(mass, inertia);
      btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape.get(), inertia);
      info.m_startWorldTransform.setIdentity();
      info.m_startWorldTransform.setOrigin(btVector3(s.start_W.x(), s.start_W.y(), s.start_W.z()));
      auto b = std::make_unique<btRigidBody>(info);
      if (mass > 0) {
        b->setActivationState(DISABLE_DEACTIVATION);
        b->setLinearFactor(planar ? btVector3(1, 1, 0) : btVector3(1, 1, 1));
        b->setAngularFactor(btVector3(0, 0, 0));
        b->setFlags(b->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
      }
      world.addRigidBody(b.get());
      bodies.push_back(std::move(b));
      target.emplace_back(s.target_W.x(), s.target_W.y(), s.target_W.z());
    }
  }
  ~BareBullet() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
  BareBullet(const BareBullet&) = delete;
  BareBullet& operator=(const BareBullet&) = delete;

  // The servo's forces, then one Bullet step.
  void step() {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      btRigidBody& b = *bodies[i];
      if (b.getInvMass() == 0) continue;
      const btVector3 v_cmd = (target[i] - b.getWorldTransform().getOrigin()) * 0.5;
      b.applyCentralForce((v_cmd - b.getLinearVelocity()) / motor_tau);
    }
    world.stepSimulation(dt, 0);
  }
};

// Bullet stepping alone: the bare loop without FCL (the ceiling of any loop over these bodies on
// Bullet's default world).
double bullet_loop(const Scenario& sc, long ticks, long steps_per_tick) {
  BareBullet bb(sc);
  const auto t0 = Clock::now();
  for (long k = 0; k < ticks; ++k) {
    for (int s = 0; s < steps_per_tick; ++s) bb.step();
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The same servo on bfsim's physics::World (bfsim's Bullet configuration), nothing else.
double world_loop(const Scenario& sc, long ticks, long steps_per_tick) {
  World world(sc);
  const int n = sc.n();
  std::vector<Vec3> force_W(n, Vec3::Zero()), p_W, v_W;
  world.motion(p_W, v_W);
  std::vector<bool> dynamic(n);
  for (int i = 0; i < n; ++i) dynamic[i] = sc.body_of(i) == BodyKind::dynamic;
  const auto t0 = Clock::now();
  for (long k = 0; k < ticks; ++k) {
    for (int s = 0; s < steps_per_tick; ++s) {
      for (int i = 0; i < n; ++i) {
        if (!dynamic[i]) continue;
        const Vec3 v_cmd = (sc.robots[i].target_W - p_W[i]) * 0.5;
        force_W[i] = sc.robots[i].mass * (v_cmd - v_W[i]) / sc.physics.motor_tau;
      }
      world.step(force_W, sc.physics.step, p_W, v_W);  // and the motion read back, as bfsim steps
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The bare loop: Bullet stepping as above, and at every control tick the FCL tree updated, a
// nearest-pair query and a halo collide.
double bare_loop(const Scenario& sc, long ticks, long steps_per_tick) {
  BareBullet bb(sc);
  const double r = sc.collision.radius;
  const bool planar = sc.dimension == 2;
  auto& bodies = bb.bodies;
  // The same queries as bfsim's monitor: one tree of bounding spheres, a nearest-pair query and a
  // collide per tick, and FCL's narrowphase on the real shapes for the nearest pair.
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  if (planar) {
    geom = std::make_shared<fcl::Cylinderd>(r, 2 * r);
  } else {
    geom = std::make_shared<fcl::Sphered>(r);
  }
  const double halo_r = std::max(sc.collision.gamma, 2 * r) / 2;
  auto halo = std::make_shared<fcl::Sphered>(halo_r);
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> halos;
  std::vector<fcl::CollisionObjectd*> hp;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    halos.push_back(std::make_unique<fcl::CollisionObjectd>(halo));
    halos.back()->setUserData(reinterpret_cast<void*>(i));
    hp.push_back(halos.back().get());
  }
  fcl::CollisionObjectd body_a(geom), body_b(geom);
  fcl::DynamicAABBTreeCollisionManagerd halo_tree;
  halo_tree.registerObjects(hp);
  halo_tree.setup();
  std::vector<Eigen::Vector3d> p(bodies.size());
  struct Near {
    const std::vector<Eigen::Vector3d>* p;
    double halo_r, best;
    std::size_t a, b;
  };
  const auto t0 = Clock::now();
  for (long k = 0; k <= ticks; ++k) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const btVector3& o = bodies[i]->getWorldTransform().getOrigin();
      p[i] = {o.x(), o.y(), o.z()};
      halos[i]->setTranslation(p[i]);
      halos[i]->computeAABB();
    }
    halo_tree.update();
    Near nd{&p, halo_r, std::numeric_limits<double>::infinity(), 0, 0};
    halo_tree.distance(&nd, [](fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
      auto* d = static_cast<Near*>(data);
      const auto i = reinterpret_cast<std::size_t>(a->getUserData());
      const auto j = reinterpret_cast<std::size_t>(b->getUserData());
      const double sep = ((*d->p)[i] - (*d->p)[j]).norm();
      if (sep < d->best) d->best = sep, d->a = i, d->b = j;
      dist = std::max(d->best - 2 * d->halo_r, 0.0);
      return false;
    });
    int close = 0;
    halo_tree.collide(&close, [](fcl::CollisionObjectd*, fcl::CollisionObjectd*, void* data) {
      ++*static_cast<int*>(data);
      return false;
    });
    body_a.setTranslation(p[nd.a]);
    body_b.setTranslation(p[nd.b]);
    body_a.computeAABB();
    body_b.computeAABB();
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(&body_a, &body_b, req, res);
    if (k == ticks) break;
    for (int s = 0; s < steps_per_tick; ++s) bb.step();
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Result {
  int robots = 0;
  double sim = 0, bfsim_wall = 0, bare_wall = 0;
  double bullet_wall = 0, world_wall = 0;  // 0: not measured (occlusion cases)
  long peak_kb = 0, growth_kb = 0;
  // bfsim from the end of its first control tick to the end of its last: the stepping alone,
  // without the first tick, which builds the Bullet world and the FCL trees (start-up work that a
  // short case spreads over few steps: bench_startup times it).
  double steady_wall = 0, steady_steps = 0;
};

double keep_best(int rep, double best, double now) { return rep == 0 ? now : std::min(best, now); }

Result run_case(const Case& c) {
  Scenario sc = bench::team(c.robots, c.dimension, 2);
  sc.duration = c.seconds;
  if (c.record != Record::none) {
    sc.record_binary = c.record == Record::binary_every_tick;
    sc.record_every = c.record == Record::csv_every_10 ? 10 : 1;
  }
  const Model m = make_model(sc);
  Result res;
  res.robots = m.formation.n;
  res.sim = m.tick_time(m.ticks);
  Model occluded;
  if (c.occlusion) {
    Scenario so = sc;
    so.sensing.present = true;
    so.sensing.occlusion = true;
    occluded = make_model(so);
  }
  for (int rep = 0; rep < 2; ++rep) {  // alternate bfsim, bare, Bullet alone, World alone; keep each one's best
    long rss_quarter = 0, rss_end = 0;
    Clock::time_point first_tick{}, last_tick{};
    const auto observe = [&](const Model& mm, const State& s) {
      if (s.tick == 1) first_tick = Clock::now();
      if (s.tick == mm.ticks / 4 + 1) rss_quarter = rss_kb();  // s.tick counts the tick just taken
      if (s.tick == mm.ticks + 1) {
        rss_end = rss_kb();
        last_tick = Clock::now();
      }
    };
    double wall = 0;
    if (c.record != Record::none) {
      // As `bfsim run` does: the library's run pipeline writing a fresh run folder.
      char tmpl[] = "/tmp/bench_sim.XXXXXX";
      if (!mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
      RunOptions ro;
      ro.out = std::filesystem::path(tmpl) / "run";
      const auto t0 = Clock::now();
      run_scenario(m, ro, observe);
      wall = std::chrono::duration<double>(Clock::now() - t0).count();
      std::filesystem::remove_all(tmpl);
    } else {
      RunControl ctl;
      ctl.on_tick = observe;
      wall = simulate(c.occlusion ? occluded : m, ctl).wall_seconds;
    }
    res.bfsim_wall = keep_best(rep, res.bfsim_wall, wall);
    res.steady_wall = keep_best(rep, res.steady_wall, std::chrono::duration<double>(last_tick - first_tick).count());
    res.steady_steps = static_cast<double>(m.ticks) * static_cast<double>(m.steps_per_tick);
    res.growth_kb = rep == 0 ? rss_end - rss_quarter : std::min(res.growth_kb, rss_end - rss_quarter);
    const double bare = c.occlusion ? simulate(m).wall_seconds : bare_loop(m.scenario, m.ticks, m.steps_per_tick);
    res.bare_wall = keep_best(rep, res.bare_wall, bare);
    if (!c.occlusion) {
      res.bullet_wall = keep_best(rep, res.bullet_wall, bullet_loop(m.scenario, m.ticks, m.steps_per_tick));
      res.world_wall = keep_best(rep, res.world_wall, world_loop(m.scenario, m.ticks, m.steps_per_tick));
    }
  }
  res.peak_kb = peak_rss_kb();
  return res;
}

// One loop alone, once (for profiling): its wall time [s].
double run_one_loop(const Case& c, const std::string& loop) {
  Scenario sc = bench::team(c.robots, c.dimension, 2);
  sc.duration = c.seconds;
  const Model m = make_model(sc);
  if (loop == "bare") return bare_loop(m.scenario, m.ticks, m.steps_per_tick);
  if (loop == "bullet") return bullet_loop(m.scenario, m.ticks, m.steps_per_tick);
  if (loop == "world") return world_loop(m.scenario, m.ticks, m.steps_per_tick);
  return simulate(m).wall_seconds;
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false, markdown = false;
  std::string only, loop;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--smoke")) smoke = true;
    if (!std::strcmp(argv[k], "--markdown")) markdown = true;
    if (!std::strcmp(argv[k], "--cases") && k + 1 < argc) only = argv[++k];
    if (!std::strcmp(argv[k], "--only") && k + 1 < argc) loop = argv[++k];
  }
  const Record bin = Record::binary_every_tick, csv10 = Record::csv_every_10, csv = Record::csv_every_tick;
  std::vector<Case> cases = {{"paper", 0, 2, 60},
                             {"100", 100, 2, 20},
                             {"1000", 1000, 2, 5},
                             {"10000", 10000, 2, 2},
                             {"100000", 100000, 2, 0.5},
                             {"3d", 1000, 3, 5},
                             {"10000-bin", 10000, 2, 2, false, bin},
                             {"10000-csv10", 10000, 2, 2, false, csv10},
                             {"10000-csv", 10000, 2, 1, false, csv},
                             {"occl-1000", 1000, 2, 5, true},
                             {"occl-10000", 10000, 2, 2, true}};
  if (smoke) {
    cases = {{"paper", 0, 2, 2},        {"100", 100, 2, 0.5},       {"3d", 64, 3, 0.5},
             {"100-bin", 100, 2, 0.5, false, bin}, {"100-csv10", 100, 2, 0.5, false, csv10},
             {"occl-100", 100, 2, 0.5, true}};
  }
  if (!loop.empty()) {
    for (const Case& c : cases) {
      if (!only.empty() && ("," + only + ",").find("," + c.label + ",") == std::string::npos) continue;
      const double wall = run_one_loop(c, loop);
      std::printf("%-11s %s %.3f s, %.2fx real time\n", c.label.c_str(), loop.c_str(), wall, c.seconds / wall);
    }
    return 0;
  }
  // Columns 1-10 as before (tools/bench-compare.sh reads wall_s and bare_s by position); the
  // ceiling columns follow: Bullet's default world alone, bfsim's World alone; then x1000; then
  // the stepping alone after the first tick (steady_us) and its own ratio to 1000 robots'.
  std::printf(markdown ? "| case | robots | sim s | wall s | real-time | us per robot-step | peak MB | RSS growth MB | bare wall s | bfsim / bare | Bullet-only wall s | Bullet-only real-time | World-only wall s | World-only real-time | per robot-step / 1000 robots' | us per robot-step after the first tick | that / 1000 robots' |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
                       : "%-11s %7s %7s %9s %10s %12s %8s %9s %10s %8s %9s %10s %9s %10s %7s %10s %7s\n",
              "case", "robots", "sim_s", "wall_s", "realtime", "us/robot-st", "peak_MB", "growth_MB", "bare_s", "ratio",
              "bullet_s", "bullet_rt", "world_s", "world_rt", "x1000", "steady_us", "x1000s");
  double us_1000 = 0, steady_1000 = 0;  // the "1000" case's times per robot-step, once it ran
  for (const Case& c : cases) {
    if (!only.empty() && ("," + only + ",").find("," + c.label + ",") == std::string::npos) continue;
    int fds[2];
    if (pipe(fds) != 0) return 1;
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      const Result r = run_case(c);
      (void)!write(fds[1], &r, sizeof r);
      _exit(0);
    }
    close(fds[1]);
    Result r;
    const bool ok = read(fds[0], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
    close(fds[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    if (!ok) {
      std::printf("%-11s failed\n", c.label.c_str());
      return 1;
    }
    const double steps = r.sim / 0.005;
    const double us = r.bfsim_wall / (steps * r.robots) * 1e6;
    const std::string label = c.label == "3d" ? "3d-1000" : c.label;
    std::printf(markdown ? "| %s | %d | %g | %.3f | %.2fx | %.3f | %.1f | %.1f | %.3f | %.2f |"
                         : "%-11s %7d %7g %9.3f %9.2fx %12.3f %8.1f %9.1f %10.3f %8.2f",
                label.c_str(), r.robots, r.sim, r.bfsim_wall, r.sim / r.bfsim_wall, us, static_cast<double>(r.peak_kb) / 1024.0,
                static_cast<double>(r.growth_kb) / 1024.0, r.bare_wall, r.bfsim_wall / r.bare_wall);
    if (r.bullet_wall > 0) {
      std::printf(markdown ? " %.3f | %.2fx | %.3f | %.2fx |" : " %9.3f %9.2fx %9.3f %9.2fx", r.bullet_wall,
                  r.sim / r.bullet_wall, r.world_wall, r.sim / r.world_wall);
    } else {
      std::printf(markdown ? " - | - | - | - |" : " %9s %10s %9s %10s", "-", "-", "-", "-");
    }
    const double steady = r.steady_steps > 0 ? r.steady_wall / (r.steady_steps * r.robots) * 1e6 : 0;
    if (c.label == "1000") {
      us_1000 = us;
      steady_1000 = steady;
    }
    if (us_1000 > 0) {
      std::printf(markdown ? " %.2f |" : " %7.2f", us / us_1000);
    } else {
      std::printf(markdown ? " - |" : " %7s", "-");
    }
    std::printf(markdown ? " %.3f |" : " %10.3f", steady);
    if (steady_1000 > 0) {
      std::printf(markdown ? " %.2f |\n" : " %7.2f\n", steady / steady_1000);
    } else {
      std::printf(markdown ? " - |\n" : " %7s\n", "-");
    }
  }
  return 0;
}
