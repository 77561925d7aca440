// Extreme eigenvalues (issue #10): lambda_max / lambda_min of graph Laplacians and of B_ff against
// closed forms, below and above the dense limit (400), so that both the dense solver and the
// sparse (Spectra) path with its verification and fallbacks are exercised. Complete graphs make
// Lanczos meet a hugely repeated eigenvalue (L = n I - 1 1^T); before the fix the sparse path
// returned garbage for them.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/formation/formation.hpp"

using namespace bfsim;

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using EdgeList = std::vector<std::pair<int, int>>;

const double kPi = std::acos(-1.0);

SpMat laplacian(int n, const EdgeList& edges) {
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> deg(n, 0.0);
  for (auto [i, j] : edges) {
    t.emplace_back(i, j, -1.0);
    t.emplace_back(j, i, -1.0);
    deg[i] += 1;
    deg[j] += 1;
  }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, deg[i]);
  SpMat L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

EdgeList complete(int n) {
  EdgeList e;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
  return e;
}
EdgeList cycle(int n) {
  EdgeList e;
  for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
  return e;
}
EdgeList path(int n) {
  EdgeList e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return e;
}
EdgeList star(int n) {
  EdgeList e;
  for (int i = 1; i < n; ++i) e.emplace_back(0, i);
  return e;
}

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

// 2 - 2 cos(x) without cancellation.
double one_minus_cos2(double x) { return 4 * std::sin(x / 2) * std::sin(x / 2); }

struct Family {
  std::string name;
  EdgeList (*edges)(int);
  double (*lambda_max)(int);
};

const std::vector<Family>& families() {
  static const std::vector<Family> f = {
      {"complete", complete, [](int n) { return double(n); }},
      {"cycle", cycle, [](int n) { return one_minus_cos2(2 * kPi * (n / 2) / n); }},
      {"path", path, [](int n) { return 2 + 2 * std::cos(kPi / n); }},
      {"star", star, [](int n) { return double(n); }},
  };
  return f;
}

constexpr int kDenseLimit = 400;  // FormationOptions' default

}  // namespace

TEST_CASE("lambda_max of graph Laplacians matches the closed forms, dense and sparse",
          "[formation][eigen]") {
  for (const Family& fam : families()) {
    for (int n : {50, 51, 600, 1001}) {
      if (fam.name == "complete" && n > 600) continue;  // K_1001 is covered below in build_formation
      const SpMat L = laplacian(n, fam.edges(n));
      const double want = fam.lambda_max(n);
      // The default path (dense up to 400, sparse beyond) and the sparse path forced.
      for (int limit : {kDenseLimit, 10}) {
        INFO(fam.name << " n = " << n << " dense_limit = " << limit);
        const double got = lambda_max_sym(L, limit);
        CHECK(rel_err(got, want) <= 1e-9);
        const EigenEstimate e = lambda_max_psd_verified(L, limit);
        CHECK(e.method != EigenMethod::gershgorin_bound);
        CHECK(rel_err(e.value, want) <= 1e-9);
      }
    }
  }
}

TEST_CASE("lambda_min of a connected graph Laplacian is 0, dense and sparse", "[formation][eigen]") {
  for (const Family& fam : families()) {
    for (int n : {50, 600}) {
      const SpMat L = laplacian(n, fam.edges(n));
      for (int limit : {kDenseLimit, 10}) {
        INFO(fam.name << " n = " << n << " dense_limit = " << limit);
        CHECK(std::abs(lambda_min_psd(L, limit)) <= 1e-9 * fam.lambda_max(n));
      }
    }
  }
}

TEST_CASE("lambda_min of the Dirichlet path Laplacian tridiag(-1, 2, -1)", "[formation][eigen]") {
  // Eigenvalues 2 - 2 cos(k pi / (n + 1)), k = 1..n: small, well separated from 0 only by ~1/n^2.
  for (int n : {50, 600, 1000}) {
    SpMat T = laplacian(n, path(n));
    T.coeffRef(0, 0) += 1;
    T.coeffRef(n - 1, n - 1) += 1;
    for (int limit : {kDenseLimit, 10}) {
      INFO("n = " << n << " dense_limit = " << limit);
      CHECK(rel_err(lambda_min_psd(T, limit), one_minus_cos2(kPi / (n + 1))) <= 1e-9);
      CHECK(rel_err(lambda_max_sym(T, limit), 2 + 2 * std::cos(kPi / (n + 1))) <= 1e-9);
    }
  }
}

TEST_CASE("a zero matrix and a multiple of the identity (all eigenvalues repeated)",
          "[formation][eigen]") {
  for (int n : {50, 700}) {
    SpMat I(n, n);
    I.setIdentity();
    I *= 3.5;
    CHECK(rel_err(lambda_max_sym(I, 10), 3.5) <= 1e-12);
    CHECK(rel_err(lambda_min_psd(I, 10), 3.5) <= 1e-12);
    SpMat Z(n, n);
    CHECK(lambda_max_sym(Z, 10) == 0.0);
    CHECK(lambda_min_psd(Z, 10) == 0.0);
  }
}

namespace {

RobotSpec robot(std::string name, Role role, Vec3 p) {
  RobotSpec r;
  r.name = std::move(name);
  r.role = role;
  r.start_W = p;
  r.target_W = p;
  return r;
}

Scenario plane() {
  Scenario sc;
  sc.name = "eigen";
  sc.dimension = 2;
  sc.duration = 10;
  sc.controller = {kFiniteTimeLaw, 1.0, 1.0, 4.0, 10.0, 0.01};
  sc.collision = {0.1, 0.05};
  return sc;
}

}  // namespace

TEST_CASE("||H|| of a complete graph is sqrt(n), below and above the dense limit",
          "[formation][eigen]") {
  for (int n : {50, 600, 1001}) {
    Scenario sc = plane();
    // Robots on a circle of circumference ~ n (neighbours ~1 m apart); two leaders.
    const double r = n / (2 * kPi);
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      sc.robots.push_back(robot("R" + std::to_string(i), i < 2 ? Role::leader : Role::follower,
                                {r * std::cos(a), r * std::sin(a), 0}));
    }
    for (auto [i, j] : complete(n)) sc.edges.push_back({i, j});
    const Formation f = build_formation(sc);
    INFO("n = " << n);
    CHECK(rel_err(f.H_norm, std::sqrt(double(n))) <= 1e-9);
    CHECK(f.H_norm_method != EigenMethod::gershgorin_bound);
  }
}

TEST_CASE("lambda_min(B_ff) of a follower chain between two leaders, pinned sideways",
          "[formation][eigen]") {
  // Followers F_k at (k, 0), k = 1..N, on the chain L_0 - F_1 - ... - F_N - L_{N+1} along x, and
  // each F_k tied to a leader straight above it at (k, 1). Horizontal bearings project onto y,
  // vertical ones onto x, so B_ff = blockdiag over followers of
  //   x: 1 (each follower's vertical edge),  y: the Dirichlet path Laplacian tridiag(-1, 2, -1),
  // i.e. spectrum {1 (N times)} u {2 - 2 cos(k pi / (N + 1))}: lambda_min = 2 - 2 cos(pi/(N+1)),
  // lambda_max = 2 + 2 cos(pi/(N+1)).
  for (int N : {50, 600}) {
    Scenario sc = plane();
    sc.robots.push_back(robot("L0", Role::leader, {0, 0, 0}));
    for (int k = 1; k <= N; ++k) sc.robots.push_back(robot("F" + std::to_string(k), Role::follower, {double(k), 0, 0}));
    sc.robots.push_back(robot("LE", Role::leader, {double(N + 1), 0, 0}));
    for (int k = 1; k <= N; ++k) sc.robots.push_back(robot("U" + std::to_string(k), Role::leader, {double(k), 1, 0}));
    for (int k = 0; k <= N; ++k) sc.edges.push_back({k, k + 1});
    for (int k = 1; k <= N; ++k) sc.edges.push_back({k, N + 1 + k});
    for (int limit : {kDenseLimit, 10}) {
      const Formation f = build_formation(sc, {limit});
      INFO("N = " << N << " dense_limit = " << limit);
      REQUIRE(f.B_ff.rows() == 2 * N);
      CHECK(rel_err(f.uniqueness.lambda_min_Bff, one_minus_cos2(kPi / (N + 1))) <= 1e-9);
      CHECK(rel_err(f.uniqueness.lambda_max_Bff, 2 + 2 * std::cos(kPi / (N + 1))) <= 1e-9);
      CHECK(f.uniqueness.holds);
    }
  }
}

namespace {

Formation generated_lattice(int robots, int d, int dense_limit) {
  GenerateOptions g;
  g.robots = robots;
  g.dimension = d;
  return build_formation(parse_scenario(generate_scenario(g), "lattice.yaml"), {dense_limit});
}

double max_diagonal(const SpMat& A) { return A.diagonal().cwiseAbs().maxCoeff(); }

// The n x n identity with a NaN at (k, k): no method can give a verified eigenvalue.
SpMat identity_with_nan(int n, int k) {
  SpMat A(n, n);
  A.setIdentity();
  A.coeffRef(k, k) = std::nan("");
  return A;
}

}  // namespace

TEST_CASE("unrestarted Lanczos: lambda_max of a generated lattice's B_ff and L against the dense solver",
          "[formation][eigen]") {
  // The lattices' top spectrum is clustered (the case unrestarted Lanczos is there for): the
  // value to 1e-9 of the dense solver's, the method named, and the residual it reports is the
  // true ||A v - lambda v|| bound (<= 1e-6 max|a_ii|, kMaxResidualTol).
  for (int d : {2, 3}) {
    const Formation f = generated_lattice(d == 2 ? 700 : 600, d, 100000);
    const SpMat L = graph_laplacian(f);
    for (const SpMat* A : {&f.B_ff, &L}) {
      INFO("d = " << d << " rows = " << A->rows());
      REQUIRE(A->rows() > 400);
      const EigenEstimate sparse = lambda_max_psd_verified(*A, 10);
      const EigenEstimate dense = lambda_max_psd_verified(*A, 100000);
      CHECK(sparse.method == EigenMethod::lanczos_unrestarted);
      CHECK(std::string(to_string(sparse.method)) == "lanczos_unrestarted");
      CHECK(dense.method == EigenMethod::dense);
      CHECK(rel_err(sparse.value, dense.value) <= 1e-9);
      // A Rayleigh quotient: never above the largest eigenvalue (up to rounding).
      CHECK(sparse.value <= dense.value * (1 + 1e-14));
      CHECK(sparse.residual > 0);
      CHECK(sparse.residual <= 1e-6 * max_diagonal(*A));
      CHECK(std::abs(sparse.value - dense.value) <= sparse.residual);
    }
  }
}

TEST_CASE("formation_spectrum on two threads gives each solve's own result, bit for bit",
          "[formation][eigen]") {
  const Formation f = generated_lattice(1500, 2, 400);
  const SpMat L = graph_laplacian(f);
  REQUIRE(f.B_ff.rows() > 400);
  const EigenEstimate bff_min = lambda_min_psd_verified(f.B_ff, 400);
  const EigenEstimate bff_max = lambda_max_psd_verified(f.B_ff, 400);
  const EigenEstimate l_max = lambda_max_psd_verified(L, 400);
  for (int run = 0; run < 3; ++run) {
    const FormationSpectrum s = formation_spectrum(f.B_ff, L, 400);
    CHECK(s.bff_min.value == bff_min.value);
    CHECK(s.bff_max.value == bff_max.value);
    CHECK(s.l_max.value == l_max.value);
    CHECK(s.bff_max.method == EigenMethod::lanczos_unrestarted);
    CHECK(s.l_max.method == EigenMethod::lanczos_unrestarted);
    CHECK(s.bff_min.method == EigenMethod::lanczos);
  }
  // And build_formation reports the same figures.
  CHECK(f.uniqueness.lambda_min_Bff == bff_min.value);
  CHECK(f.uniqueness.lambda_max_Bff == bff_max.value);
  CHECK(f.H_norm == std::sqrt(l_max.value));
}

TEST_CASE("unrestarted Lanczos stops on an invariant subspace: two distinct eigenvalues",
          "[formation][eigen]") {
  // diag(1, ..., 1, 5, 1, ...): the Krylov space of any start vector is 2-dimensional, so the
  // recurrence ends (beta = 0) at step 2 with the exact lambda_max.
  const int n = 900;
  SpMat A(n, n);
  A.setIdentity();
  A.coeffRef(417, 417) = 5;
  const EigenEstimate e = lambda_max_psd_verified(A, 10);
  CHECK(e.method == EigenMethod::lanczos_unrestarted);
  CHECK(rel_err(e.value, 5.0) <= 1e-12);
}

TEST_CASE("a non-finite entry: unrestarted Lanczos fails first, every fallback runs, a bound is reported",
          "[formation][eigen]") {
  const SpMat A = identity_with_nan(500, 7);
  const EigenEstimate e = lambda_max_psd_verified(A, 10);
  CHECK(e.is_bound());
  std::string what;
  try {
    (void)lambda_max_sym(A, 10);
  } catch (const std::runtime_error& x) {
    what = x.what();
  }
  // The trail names each method in the order tried: the new one first, Spectra's after it.
  const auto at = [&](const char* s) { return what.find(s); };
  REQUIRE(at("unrestarted Lanczos: ") != std::string::npos);
  REQUIRE(at("Spectra (ncv 20)") != std::string::npos);
  CHECK(at("unrestarted Lanczos: ") < at("Spectra (ncv 20)"));
  CHECK(at("power iteration") != std::string::npos);
  CHECK(at("Gershgorin's upper bound") != std::string::npos);
}

namespace {

// The Dirichlet Laplacian of an m x m grid (a planar lattice's fill pattern): eigenvalues
// 4 sin^2(pi a / (2 (m + 1))) + 4 sin^2(pi b / (2 (m + 1))), a, b = 1..m.
SpMat grid_laplacian(int m) {
  std::vector<Eigen::Triplet<double>> t;
  const auto at = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      t.emplace_back(at(i, j), at(i, j), 4.0);
      if (i + 1 < m) {
        t.emplace_back(at(i, j), at(i + 1, j), -1.0);
        t.emplace_back(at(i + 1, j), at(i, j), -1.0);
      }
      if (j + 1 < m) {
        t.emplace_back(at(i, j), at(i, j + 1), -1.0);
        t.emplace_back(at(i, j + 1), at(i, j), -1.0);
      }
    }
  }
  SpMat A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

}  // namespace

TEST_CASE("lambda_min of a grid Laplacian on either side of 30 000 rows (CHOLMOD above)",
          "[formation][eigen]") {
  // 170^2 = 28 900 rows: Eigen's SimplicialLDLT; 180^2 = 32 400: CHOLMOD's LDL^T, 10 vectors.
  for (int m : {170, 180}) {
    const SpMat A = grid_laplacian(m);
    const double exact = 2 * one_minus_cos2(kPi / (m + 1));
    const EigenEstimate e = lambda_min_psd_verified(A, 400);
    INFO("m = " << m << " rows = " << A.rows());
    CHECK(e.method == EigenMethod::lanczos);
    CHECK(rel_err(e.value, exact) <= 1e-9);
    CHECK(e.residual <= 1e-10 * 4.0);
    CHECK(std::abs(e.value - exact) <= e.residual + 1e-15);
  }
}

TEST_CASE("lambda_min above 30 000 rows: a matrix no method can solve names CHOLMOD's attempt first",
          "[formation][eigen]") {
  // A non-finite entry: every factorisation's answer fails verify (or the factorisation fails),
  // and lambda_min throws, its trail naming CHOLMOD first and Eigen's LDL^T after it.
  const SpMat A = identity_with_nan(30001, 17);
  std::string what;
  try {
    (void)lambda_min_psd_verified(A, 400);
  } catch (const std::runtime_error& x) {
    what = x.what();
  }
  INFO(what);
  const auto at = [&](const char* s) { return what.find(s); };
  REQUIRE(at("CHOLMOD LDL^T (ncv 10)") != std::string::npos);
  REQUIRE(at("Spectra shift-invert, LDL^T (ncv 20)") != std::string::npos);
  CHECK(at("CHOLMOD LDL^T (ncv 10)") < at("Spectra shift-invert, LDL^T (ncv 20)"));
  CHECK(at("too large for the dense fallback") != std::string::npos);
}
