// Bearings: the only thing a robot senses about its neighbours, eq. (1).
#pragma once

#include <optional>

#include "bfsim/core/vec.hpp"

namespace bfsim {

// A unit vector g_ij in the world frame W: the direction from robot i to robot j.
// It carries no length, so code that holds only Bearings cannot recover positions or distances.
class Bearing {
 public:
  // g_ij = (p_j - p_i) / ||p_j - p_i||, eq. (1); nullopt when the points (nearly) coincide.
  static std::optional<Bearing> between(const Vec3& p_i_W, const Vec3& p_j_W);
  // The same, bit for bit, given dist = (p_j_W - p_i_W).norm() [m] (one square root fewer for
  // a caller that has it).
  static std::optional<Bearing> between(const Vec3& p_i_W, const Vec3& p_j_W, double dist);

  // A bearing from a vector that is already a unit direction (a sensor's stored reading);
  // nullopt unless its norm is within 1e-9 of 1.
  static std::optional<Bearing> from_unit(const Vec3& unit_W);

  const Vec3& g() const { return g_; }          // unit, 3 x 1 (z = 0 when d = 2)
  Bearing reversed() const { return Bearing(-g_); }  // g_ji = -g_ij
  bool operator==(const Bearing& o) const { return g_ == o.g_; }

  // P_g = I - g g^T, eq. (2): orthogonal projection onto the plane normal to g.
  Mat3 projection() const { return Mat3::Identity() - g_ * g_.transpose(); }

 private:
  explicit Bearing(const Vec3& unit) : g_(unit) {}
  Vec3 g_;
};

}  // namespace bfsim
