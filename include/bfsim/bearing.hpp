// Bearings: the only thing a robot senses about its neighbours, eq. (1).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace bfsim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A unit vector g_ij in the world frame W: the direction from robot i to robot j.
// It carries no length, so code that holds only Bearings cannot recover positions or distances.
class Bearing {
 public:
  // g_ij = (p_j - p_i) / ||p_j - p_i||, eq. (1); nullopt when the points (nearly) coincide.
  static std::optional<Bearing> between(const Vec3& p_i_W, const Vec3& p_j_W);

  const Vec3& g() const { return g_; }          // unit, 3 x 1 (z = 0 when d = 2)
  Bearing reversed() const { return Bearing(-g_); }  // g_ji = -g_ij

  // P_g = I - g g^T, eq. (2): orthogonal projection onto the plane normal to g.
  Mat3 projection() const { return Mat3::Identity() - g_ * g_.transpose(); }

 private:
  explicit Bearing(const Vec3& unit) : g_(unit) {}
  Vec3 g_;
};

}  // namespace bfsim

#include <vector>

namespace bfsim {

struct Formation;

// The bearing sensor: turns the physics state into g_ij for every follower and neighbour, in
// N_i order. When two robots coincide the bearing is undefined; the sensor then holds its last
// valid reading (at t = 0 starts are validated >= 2 radius apart, so one always exists).
class BearingSensor {
 public:
  explicit BearingSensor(const Formation& f);
  // Refreshes `readings()` from positions; returns how many bearings were undefined and held.
  int sense(const std::vector<Vec3>& p_W);
  // readings()[slot] are the bearings of follower `slot`.
  const std::vector<std::vector<Bearing>>& readings() const { return readings_; }
  // (follower robot, neighbour robot) of each undefined bearing in the last sense().
  const std::vector<std::pair<int, int>>& undefined() const { return undefined_; }

 private:
  const Formation& f_;
  std::vector<std::vector<Bearing>> readings_;
  std::vector<std::pair<int, int>> undefined_;
};

}  // namespace bfsim
