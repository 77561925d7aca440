// The physics world: a Bullet (double precision) rigid-body world hosting the robots, each with
// its own shape (sphere, upright cylinder, axis-aligned box, mesh: its convex hull) and body kind (static, kinematic,
// dynamic: scenario/scenario.hpp). d = 2: bodies are confined to the plane z = 0 by Bullet's linear
// factor (no ground, so no friction can eat the command). No gravity; no rotation (angular
// factor 0: the robots are omnidirectional). Bullet types stay inside.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "bfsim/core/vec.hpp"
#include "bfsim/physics/query.hpp"
#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

class World final : public WorldQuery {
 public:
  explicit World(const Scenario& sc);  // bodies at their starts, at rest
  // Bodies at p_W with velocities v_W (a restored simulation State).
  World(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W);
  // With static world geometry: Bullet static bodies that the robots collide with and that block
  // lines of sight. In first_hit() obstacle k is body robots + k (is_obstacle()); robot bodies
  // keep their indices. Without obstacles the world is the one above, bit for bit.
  World(const Scenario& sc, const std::vector<Vec3>& p_W, const std::vector<Vec3>& v_W,
        const std::vector<StaticBody>& obstacles);
  ~World() override;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // Applies `force_W[i]` [N] to each dynamic robot for one step of `dt` [s], then steps Bullet.
  void step(const std::vector<Vec3>& force_W, double dt);
  // The same step, then every robot's position and velocity as motion() gives them (resized to
  // robots()); read within the step's own pass over the bodies where it can be.
  void step(const std::vector<Vec3>& force_W, double dt, std::vector<Vec3>& p_W, std::vector<Vec3>& v_W);

  // Steps with Bullet's own per-body code instead of bfsim's shortcuts for bodies that never
  // rotate (the default): the results are the same bit for bit; tests compare the two.
  void use_reference_stepping(bool on);

  // Moves kinematic body i to p_W [m] by the next step (Bullet gives it the velocity of the
  // displacement over that step, so it pushes what it meets); no effect on other kinds.
  void set_kinematic_position(int i, const Vec3& p_W);

  Vec3 position(int i) const;  // [m] centre, world frame
  Vec3 velocity(int i) const;  // [m/s]
  // Every robot's position and velocity at once (resized to robots()): one pass over the bodies.
  void motion(std::vector<Vec3>& p_W, std::vector<Vec3>& v_W) const;

  // Orientation about z (for d = 2 the only rotation a body may have). Today's robots never turn
  // (angular factor 0: no contact or force turns them), so the yaw stays what it was set to, 0
  // from the start, and the rate 0; a later differential-drive body frees its rotation about z.
  double yaw(int i) const;       // [rad] in (-pi, pi]
  double yaw_rate(int i) const;  // [rad/s] angular velocity about z
  void set_yaw(int i, double yaw);        // turns body i about z to `yaw`, its centre kept
  void set_yaw_rate(int i, double rate);  // Bullet turns the body at `rate` from the next step

  int robots() const;     // robot bodies: 0 .. robots() - 1
  int obstacles() const;  // static bodies: robots() .. robots() + obstacles() - 1 in first_hit()
  bool is_obstacle(int body) const { return body >= robots(); }

  // Line of sight: the first body (robot, or obstacle robots() + k) the segment passes through (Bullet's exact ray test on
  // the bodies a uniform grid of bounding spheres finds along it), ignoring `ignore_a` and
  // `ignore_b`. Positions as of the last step. Obstacles get Bullet's ray test when the
  // segment's box meets theirs.
  std::optional<int> first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a,
                               int ignore_b) const override;
  // Line of sight for occlusion: first_hit(...).has_value(), stopping at the first body found and
  // deciding bodies the segment passes deep inside without Bullet (sensing/sensor.hpp).
  // `lane` 0 or 1: two threads may query at once, each with its own lane, after lanes(2).
  // Under a `memo` key (sensing/sensor.hpp) an answer decided by geometry alone is kept with
  // the room it has: a clear line of sight with how far every other body's reach stays from the
  // segment, a blocked one with how deep the segment stays inside the body that hides it. Until
  // the bodies' motion since (a bound on the farthest any body moved, summed over the ticks) and
  // the ends' own motion use that room up, the answer is the kept one without a grid walk.
  // Answers that involved Bullet's ray test are never kept.
  bool blocked(const Vec3& from_W, const Vec3& to_W, int ignore_a, int ignore_b, bool* symmetric = nullptr,
               int lane = 0, int memo = -1) const override;
  void memo_keys(std::size_t keys) const override;
  // Up to two lanes; builds the line-of-sight grid from the current positions.
  int lanes(int wanted) const override;

  // The line-of-sight memo (on by default); off, every query is the exact one (tests compare).
  void use_line_of_sight_memo(bool on);
  // Queries under a memo key: how many were answered from the memo (of them, how many hidden),
  // how many were tested exactly, how many exact answers were kept.
  struct LineOfSightStats {
    long memo_hits = 0, memo_hits_blocked = 0, exact = 0, kept = 0;
  };
  LineOfSightStats line_of_sight_stats() const;
  // The broadphase's tree of fat boxes (physics/world.cpp): leaves and depth (the longest path
  // from the root to a leaf, the root alone being 1) of its dynamic and its fixed set; and the
  // steps that predicted and updated the AABBs in one pass over the bodies (planar_world.hpp),
  // and in those, the body predictions the step before's integration had made (summed).
  struct BroadphaseStats {
    int leaves = 0, depth = 0;
    long one_pass_steps = 0;
    long predicted_ahead = 0;
  };
  BroadphaseStats broadphase_stats() const;
  // The box the broadphase was last given for body i (its AABB grown by Bullet's contact
  // threshold and joined with its predicted pose's), as (min, max).
  std::pair<Vec3, Vec3> broadphase_box(int i) const;
  // The fat box of body i's leaf in the broadphase's tree (its box plus Bullet's margin, as of
  // the last time the leaf was put back), as (min, max).
  std::pair<Vec3, Vec3> broadphase_leaf(int i) const;

 private:
  void step_io(const std::vector<Vec3>& force_W, double dt, std::vector<Vec3>* p_W, std::vector<Vec3>* v_W);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfsim
