// Bearing math of eqs. (1)-(3).
#include <catch2/catch.hpp>
#include <random>

#include "bfsim/core/bearing.hpp"

using namespace bfsim;

TEST_CASE("bearings are unit vectors, antisymmetric, and their projections behave", "[bearing]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p_i(u(rng), u(rng), trial % 2 ? u(rng) : 0.0);
    const Vec3 p_j(u(rng), u(rng), trial % 2 ? u(rng) : 0.0);
    const auto g_ij = Bearing::between(p_i, p_j);
    const auto g_ji = Bearing::between(p_j, p_i);
    REQUIRE(g_ij);
    REQUIRE(g_ji);
    CHECK(g_ij->g().norm() == Approx(1.0).epsilon(1e-14));
    CHECK((g_ij->g() + g_ji->g()).norm() < 1e-14);                   // g_ij = -g_ji
    CHECK((g_ij->reversed().g() - g_ji->g()).norm() < 1e-14);
    const Mat3 P = g_ij->projection();
    CHECK((P * P - P).norm() < 1e-13);                               // idempotent
    CHECK((P * g_ij->g()).norm() < 1e-14);                           // P_g g = 0
    CHECK((P - P.transpose()).norm() == 0.0);                        // symmetric
    CHECK((P - g_ji->projection()).norm() < 1e-13);                  // P_gij = P_gji
  }
}

TEST_CASE("a bearing between coincident points is undefined", "[bearing]") {
  CHECK_FALSE(Bearing::between(Vec3(1, 2, 0), Vec3(1, 2, 0)));
  CHECK_FALSE(Bearing::between(Vec3(1e6, 0, 0), Vec3(1e6 + 1e-9, 0, 0)));  // below rounding
  CHECK(Bearing::between(Vec3(0, 0, 0), Vec3(1e-6, 0, 0)));
}

TEST_CASE("the bearing rate matches eq. (3): g_dot = P_g e_dot / ||e||", "[bearing]") {
  const Vec3 p_i(0.3, -1.2, 0.4), p_j(2.0, 0.5, -0.7);
  const Vec3 v_i(0.1, 0.7, -0.2), v_j(-0.5, 0.2, 0.3);
  const double dt = 1e-6;
  const Vec3 g0 = Bearing::between(p_i, p_j)->g();
  const Vec3 g1 = Bearing::between(p_i + dt * v_i, p_j + dt * v_j)->g();
  const Vec3 e = p_j - p_i, e_dot = v_j - v_i;
  const Vec3 predicted = Bearing::between(p_i, p_j)->projection() * e_dot / e.norm();
  CHECK(((g1 - g0) / dt - predicted).norm() < 1e-5);
  CHECK(std::abs(e.dot(predicted)) < 1e-12);  // e^T g_dot = 0
}
