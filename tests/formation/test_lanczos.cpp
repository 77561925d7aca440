// Unrestarted Lanczos (src/formation/lanczos.cpp): the Ritz vector rebuilt by the fused second
// run of the recurrence is the V_j s of the first run's own vectors, and its residual is what the
// estimate said.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/formation/formation.hpp"
#include "formation/lanczos.hpp"

using namespace bfsim;

namespace {

using SpMat = Eigen::SparseMatrix<double>;

SpMat lattice_bff(int robots, int d) {
  GenerateOptions g;
  g.robots = robots;
  g.dimension = d;
  return build_formation(parse_scenario(generate_scenario(g), "lattice.yaml"), {100000}).B_ff;
}

Eigen::VectorXd unit_start(Eigen::Index n) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v.normalized();
}

// The reference: the same recurrence with every Lanczos vector kept, and T_j's top eigenvector by
// the dense solver, so x = V_j s without a second run.
struct Reference {
  double theta = 0;
  Eigen::VectorXd x;
};
Reference keep_all(const SpMat& A, const Eigen::VectorXd& v0, int steps) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R(A);
  std::vector<Eigen::VectorXd> V{v0};
  std::vector<double> alpha, beta;
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(A.rows());
  for (int j = 1; j <= steps; ++j) {
    const Eigen::VectorXd& v = V.back();
    Eigen::VectorXd w = R * v;
    alpha.push_back(v.dot(w));
    w -= alpha.back() * v;
    if (j > 1) w -= beta.back() * prev;
    if (j == steps) break;
    beta.push_back(w.norm());
    prev = v;
    V.push_back(w / beta.back());
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(steps, steps);
  for (int i = 0; i < steps; ++i) {
    T(i, i) = alpha[i];
    if (i + 1 < steps) T(i, i + 1) = T(i + 1, i) = beta[i];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(T);
  const Eigen::VectorXd s = es.eigenvectors().col(steps - 1);
  Reference out{es.eigenvalues()(steps - 1), Eigen::VectorXd::Zero(A.rows())};
  for (int i = 0; i < steps; ++i) out.x += s[i] * V[i];
  return out;
}

}  // namespace

TEST_CASE("unrestarted Lanczos: the rebuilt Ritz vector is V_j s, with the residual estimated",
          "[formation][eigen][lanczos]") {
  for (int d : {2, 3}) {
    const SpMat A = lattice_bff(d == 2 ? 900 : 700, d);
    const Eigen::VectorXd v0 = unit_start(A.rows());
    const double radius = 4.0 * d * 6;  // above Gershgorin's radius: only the exhaustion test uses it
    std::string why;
    const auto got = detail::lanczos_top(A, v0, radius, 1e-7, why);
    INFO("d = " << d << " rows = " << A.rows() << " " << why);
    REQUIRE(got);
    REQUIRE(got->steps > 16);
    REQUIRE(got->steps < A.rows());
    const Reference ref = keep_all(A, v0, got->steps);
    // T_j's top eigenvalue by bisection against the dense solver's.
    CHECK(std::abs(got->theta - ref.theta) <= 1e-13 * ref.theta);
    // Up to the sign of s, the same vector (the rebuilt vectors are the first run's).
    const double sign = got->x.dot(ref.x) < 0 ? -1.0 : 1.0;
    CHECK((got->x - sign * ref.x).norm() <= 1e-10 * ref.x.norm());
    CHECK(std::abs(got->x.norm() - 1.0) <= 1e-6);
    // The true residual is about the stopping estimate (<= 1e-7 theta), far inside 1e-6 max|a_ii|.
    const Eigen::VectorXd x = got->x.normalized();
    const double r = (A * x - got->theta * x).norm();
    CHECK(r <= 2e-7 * got->theta);
    CHECK(r > 0);
  }
}

TEST_CASE("unrestarted Lanczos: a non-finite matrix stops with a reason, not a value",
          "[formation][eigen][lanczos]") {
  SpMat A(600, 600);
  A.setIdentity();
  A.coeffRef(5, 5) = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  const auto got = detail::lanczos_top(A, unit_start(A.rows()), 1.0, 1e-7, why);
  CHECK_FALSE(got);
  CHECK(why.find("no convergence in 1 steps") != std::string::npos);
}
