// Moving leaders: the paths of robots[].motion and of the team maneuver, and the followers'
// target p*_f(t) = -B_ff^-1 B_fl p_l(t) that the leaders' positions define at every tick.
#pragma once

#include <memory>
#include <vector>

#include "bfsim/formation/formation.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// [m] leader i's position at time t [s] (its start when it does not move). Exact: the physics
// sets a kinematic leader to this position at every step.
Vec3 leader_position(const Scenario& sc, int i, double t);
// Every leader's position at t into p_W[i] (p_W resized to n; followers' entries untouched):
// the maneuver's centroid computed once, not once per leader.
void leader_positions(const Scenario& sc, double t, std::vector<Vec3>& p_W);

// The rotation of the desired bearings at time t: g*_ij(t) = R(t) g*_ij(0). Identity unless a
// maneuver rotates (about z). Translation and scaling leave every bearing unchanged.
Mat3 g_star_rotation(const Scenario& sc, double t);
bool g_star_rotates(const Scenario& sc);  // a maneuver with rotate_deg_s != 0

// p*(t) of every robot for a team with moving leaders: the leaders' positions, and for the
// followers the solution of B_ff(t) p_f = -B_fl(t) p_l(t), eq. (6), with B(t) built from g*(t).
// B_ff is factored once (sparse Cholesky, at t = 0): rotation turns B(t) = R B(0) R^T blockwise,
// so p*_f(t) = R x with B_ff(0) x = -B_fl(0) R^T p_l(t); translation and scaling leave B alone.
class MovingTargets {
 public:
  MovingTargets(const Scenario& sc, const Formation& f);  // f must satisfy Assumption 1
  // p_star_W[i] for every robot at time t [s] (resized to n).
  void targets_at(const Scenario& sc, double t, std::vector<Vec3>& p_star_W) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// lambda_min of B_ff(g*(t)) sampled at `samples` times evenly over [0, duration] (check: does
// the leaders' motion ever make B_ff singular?). The smallest value and the time it occurs.
struct MotionUniqueness {
  int samples = 0;
  double lambda_min_Bff_min = 0;
  double at_t = 0;  // [s]
  bool singular = false;  // some sample is <= the formation's threshold
};
MotionUniqueness motion_uniqueness(const Scenario& sc, const Formation& f, int samples);

}  // namespace bfsim
