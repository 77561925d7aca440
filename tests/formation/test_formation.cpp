// Formation model: bearing Laplacian properties, uniqueness (Lemma 1) on formations whose answer
// is derived by hand, and conditions (13)/(14) on a case computed by hand.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

#include "bfsim/app/generate.hpp"
#include "bfsim/formation/formation.hpp"
#include "bfsim/scenario/validate.hpp"

using namespace bfsim;

namespace {

RobotSpec robot(const std::string& name, Role role, Vec3 start, Vec3 target) {
  RobotSpec r;
  r.name = name;
  r.role = role;
  r.start_W = start;
  r.target_W = role == Role::leader ? start : target;
  return r;
}

Scenario base(int d) {
  Scenario sc;
  sc.name = "hand";
  sc.dimension = d;
  sc.duration = 10;
  sc.controller = {kFiniteTimeLaw, 1.0, 1.0, 4.0, 10.0, 0.01};
  sc.collision = {0.5, 0.1};
  return sc;
}

void connect(Scenario& sc, std::vector<std::pair<int, int>> edges) {
  for (auto [i, j] : edges) sc.edges.push_back({i, j});
}

Eigen::VectorXd stack(const std::vector<Vec3>& p, int d) {
  Eigen::VectorXd v(p.size() * d);
  for (std::size_t i = 0; i < p.size(); ++i) v.segment(i * d, d) = p[i].head(d);
  return v;
}

// One follower at (0,1) seeing leaders at (0,0) and (1,1): bearings (0,-1) and (1,0), so
// B_ff = P_(0,1) + P_(1,0) = diag(1,0) + diag(0,1) = I and lambda_min = 1.
Scenario hand_case() {
  Scenario sc = base(2);
  sc.robots = {robot("L1", Role::leader, {0, 0, 0}, {}),
               robot("L2", Role::leader, {1, 1, 0}, {}),
               robot("F", Role::follower, {0.1, 1.1, 0}, {0, 1, 0})};
  connect(sc, {{0, 2}, {1, 2}});
  return sc;
}

// Unit square with leaders L1 (0,0), L2 (1,0) and followers F1 (0,1), F2 (1,1).
Scenario square(bool with_diagonal) {
  Scenario sc = base(2);
  sc.robots = {robot("L1", Role::leader, {0, 0, 0}, {}), robot("L2", Role::leader, {1, 0, 0}, {}),
               robot("F1", Role::follower, {0, 1, 0}, {0, 1, 0}),
               robot("F2", Role::follower, {1, 1, 0}, {1, 1, 0})};
  connect(sc, {{0, 2}, {1, 3}, {2, 3}});
  if (with_diagonal) connect(sc, {{0, 3}});
  return sc;
}

}  // namespace

TEST_CASE("bearing Laplacian: B p* = 0, B (1 (x) x) = 0, B symmetric PSD", "[formation]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int d : {2, 3}) {
    Scenario sc = base(d);
    for (int i = 0; i < 8; ++i) {
      const Vec3 p(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
      sc.robots.push_back(robot("R" + std::to_string(i), i < 2 ? Role::leader : Role::follower, p, p));
    }
    for (int i = 0; i < 8; ++i)
      for (int j = i + 1; j < 8; ++j)
        if ((i + j) % 3 != 0) sc.edges.push_back({i, j});
    const Formation f = build_formation(sc);
    const Eigen::MatrixXd B(f.B);
    CHECK(B.rows() == 8 * d);
    CHECK((B - B.transpose()).norm() < 1e-14);
    CHECK((B * stack(f.p_star_W, d)).norm() < 1e-12);
    CHECK((B * Eigen::VectorXd::Ones(8 * d)).norm() < 1e-12);
    Eigen::VectorXd shift(8 * d);
    for (int i = 0; i < 8; ++i) shift.segment(i * d, d) = Eigen::Vector3d(0.3, -2, 1).head(d);
    CHECK((B * shift).norm() < 1e-12);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B);
    CHECK(es.eigenvalues().minCoeff() > -1e-12);
  }
}

TEST_CASE("uniqueness: one follower, two orthogonal bearings gives B_ff = I", "[formation]") {
  const Formation f = build_formation(hand_case());
  const Eigen::MatrixXd Bff(f.B_ff);
  CHECK((Bff - Eigen::Matrix2d::Identity()).norm() < 1e-15);
  CHECK(f.uniqueness.holds);
  CHECK(f.uniqueness.lambda_min_Bff == Approx(1.0));
}

TEST_CASE("uniqueness: a follower collinear with its two leaders can slide", "[formation]") {
  Scenario sc = base(2);
  sc.robots = {robot("L1", Role::leader, {0, 0, 0}, {}), robot("L2", Role::leader, {2, 0, 0}, {}),
               robot("F", Role::follower, {1, 0.5, 0}, {1, 0, 0})};
  connect(sc, {{0, 2}, {1, 2}});
  const Formation f = build_formation(sc);
  // B_ff = 2 diag(0, 1): the x direction is free.
  CHECK_FALSE(f.uniqueness.holds);
  CHECK(std::abs(f.uniqueness.lambda_min_Bff) < 1e-12);
  CHECK(f.uniqueness.lambda_max_Bff == Approx(2.0));
}

TEST_CASE("uniqueness: a subtle non-unique square (every follower sees two directions)",
          "[formation]") {
  // F1 sees L1 below and F2 beside it; F2 sees L2 below and F1 beside it. Yet stretching the
  // square vertically (F1 and F2 both up by s) keeps every bearing: B_ff is singular.
  const Formation loose = build_formation(square(false));
  CHECK_FALSE(loose.uniqueness.holds);
  CHECK(std::abs(loose.uniqueness.lambda_min_Bff) < 1e-12);
  // The null vector is exactly that stretch: delta_F1 = delta_F2 = (0, 1).
  const Eigen::MatrixXd Bff(loose.B_ff);
  CHECK((Bff * Eigen::Vector4d(0, 1, 0, 1)).norm() < 1e-14);
  // Adding the diagonal L1-F2 pins F2, hence F1: unique.
  const Formation pinned = build_formation(square(true));
  CHECK(pinned.uniqueness.holds);
  CHECK(pinned.uniqueness.lambda_min_Bff > 0.1);
}

TEST_CASE("uniqueness: two leaders suffice for a follower in 3-D", "[formation]") {
  Scenario sc = base(3);
  sc.robots = {robot("L1", Role::leader, {0, 0, 0}, {}), robot("L2", Role::leader, {1, 0, 0}, {}),
               robot("F", Role::follower, {0, 1, 1}, {0, 1, 0})};
  connect(sc, {{0, 2}, {1, 2}});
  const Formation f = build_formation(sc);
  CHECK(f.uniqueness.holds);
  // With a single leader the follower slides along the bearing.
  sc.edges.pop_back();
  CHECK_FALSE(build_formation(sc).uniqueness.holds);
}

TEST_CASE("uniqueness does not depend on the formation's scale", "[formation]") {
  for (double s : {1e-3, 1.0, 1e3}) {
    for (bool diag : {false, true}) {
      Scenario sc = square(diag);
      sc.collision.radius = 0.1 * s;
      for (auto& r : sc.robots) {
        r.start_W *= s;
        r.target_W *= s;
      }
      const Formation f = build_formation(sc);
      CHECK(f.uniqueness.holds == diag);
    }
  }
}

TEST_CASE("conditions (13) and (14) on the hand-computed case", "[formation]") {
  // n = 3, min target separation 1, ||delta(0)|| = ||(0.1, 0.1)|| = sqrt(0.02).
  // (13) with gamma = 0.5: bound = (1 - 0.5)/sqrt(3) = 0.288675 >= 0.141421 -> holds;
  //      gamma_max = 1 - sqrt(3) * sqrt(0.02) = 0.755051.
  // H for the path L1-F-L2: L = H^T H has eigenvalues 0, 1, 3 -> ||H|| = sqrt(3).
  // Centroid (1/3, 2/3): ||p~*||^2 = 5/9 + 5/9 + 2/9 = 4/3.
  // (14): rhs = 2 sqrt(3) (sqrt(0.02) + sqrt(4/3)) = 4.489898; lhs = b h lambda_min = b h.
  Scenario sc = hand_case();
  Formation f = build_formation(sc);
  CHECK(f.min_target_separation == Approx(1.0));
  CHECK(f.condition13.delta0 == Approx(std::sqrt(0.02)));
  CHECK(f.condition13.bound == Approx(0.5 / std::sqrt(3.0)));
  CHECK(f.condition13.holds);
  REQUIRE(f.condition13.gamma_max);
  CHECK(*f.condition13.gamma_max == Approx(1 - std::sqrt(3.0) * std::sqrt(0.02)));
  CHECK(f.H_norm == Approx(std::sqrt(3.0)));
  CHECK(f.ptilde_norm == Approx(std::sqrt(4.0 / 3.0)));
  const double rhs = 2 * std::sqrt(3.0) * (std::sqrt(0.02) + std::sqrt(4.0 / 3.0));
  CHECK(f.condition14.rhs == Approx(rhs));
  CHECK(f.condition14.lhs == Approx(4.0));  // b = 1, h = 4
  CHECK_FALSE(f.condition14.holds);         // 4 < 4.4899
  sc.controller.h = 5;
  f = build_formation(sc);
  CHECK(f.condition14.holds);  // 5 > 4.4899
  // (13) fails once gamma exceeds gamma_max, and for gamma >= min separation by definition.
  CHECK_FALSE(condition13_for(f, 0.76).holds);
  CHECK(condition13_for(f, 0.75).holds);
  CHECK_FALSE(condition13_for(f, 0.0).holds);  // gamma must be > 0
}

TEST_CASE("sparse (Spectra) eigenvalues agree with the dense solver", "[formation]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 20);
  for (int d : {2, 3}) {
    Scenario sc = base(d);
    const int n = 60;
    for (int i = 0; i < n; ++i) {
      const Vec3 p(u(rng), u(rng), d == 3 ? u(rng) : 0.0);
      sc.robots.push_back(robot("R" + std::to_string(i), i < 3 ? Role::leader : Role::follower, p, p));
    }
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if ((sc.robots[i].start_W - sc.robots[j].start_W).norm() < 6) sc.edges.push_back({i, j});
    const Formation dense = build_formation(sc, {100000});
    const Formation sparse = build_formation(sc, {10});
    CHECK(sparse.uniqueness.lambda_min_Bff ==
          Approx(dense.uniqueness.lambda_min_Bff).epsilon(1e-6).margin(1e-10));
    CHECK(sparse.uniqueness.lambda_max_Bff == Approx(dense.uniqueness.lambda_max_Bff).epsilon(1e-8));
    CHECK(sparse.H_norm == Approx(dense.H_norm).epsilon(1e-8));
    CHECK(sparse.uniqueness.holds == dense.uniqueness.holds);
  }
}

TEST_CASE("the paper's own example meets neither (13) nor (14)", "[formation][paper]") {
  // Leaders (1,0), (5,0); followers (-1.5,-2) -> (1,-4) and (7.5,-1.5) -> (5,-4), complete graph.
  Scenario sc = base(2);
  sc.controller = {kFiniteTimeLaw, 2, 5, 6, 50, 0.01};
  sc.collision = {0.5, 0.2};
  sc.robots = {robot("L1", Role::leader, {1, 0, 0}, {}), robot("L2", Role::leader, {5, 0, 0}, {}),
               robot("F1", Role::follower, {-1.5, -2, 0}, {1, -4, 0}),
               robot("F2", Role::follower, {7.5, -1.5, 0}, {5, -4, 0})};
  connect(sc, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}});
  const Formation f = build_formation(sc);
  CHECK(f.uniqueness.holds);
  CHECK(f.uniqueness.lambda_min_Bff == Approx(1 - 1 / std::sqrt(2.0)));
  CHECK(f.condition13.delta0 == Approx(std::sqrt(22.75)));  // 6.25 + 4 + 6.25 + 6.25
  CHECK_FALSE(f.condition13.holds);
  CHECK_FALSE(f.condition13.gamma_max);  // 4 - 2 * 4.77 < 0: no gamma works
  CHECK(f.H_norm == Approx(2.0));        // K4: Laplacian eigenvalues 0, 4, 4, 4
  CHECK_FALSE(f.condition14.holds);
  CHECK(f.condition14.lhs == Approx(30 * (1 - 1 / std::sqrt(2.0))));
  CHECK(f.condition14.rhs == Approx(4 * (std::sqrt(22.75) + std::sqrt(32.0))));
}

// ---- start-up at scale (issue #16) ------------------------------------------------------------

namespace {

// The closest-pair sweep build_formation used before its binned search (reference): sorted on x,
// pruned by the best distance so far; the first pair in the sweep's order at the minimum wins.
std::pair<double, std::pair<int, int>> closest_pair_sweep(const std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p[a].x() < p[b].x(); });
  double best = std::numeric_limits<double>::infinity();
  std::pair<int, int> pair{0, 0};
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const Vec3& pa = p[order[a]];
      const Vec3& pb = p[order[b]];
      if (pb.x() - pa.x() >= best) break;
      const double dist = (pb - pa).norm();
      if (dist < best) {
        best = dist;
        pair = {std::min(order[a], order[b]), std::max(order[a], order[b])};
      }
    }
  }
  return {best, pair};
}

Scenario lattice(int robots, int d) {
  GenerateOptions g;
  g.robots = robots;
  g.dimension = d;
  return parse_scenario(generate_scenario(g), "lattice.yaml");
}

}  // namespace

TEST_CASE("sparse eigenvalues of a generated lattice agree with the dense solver to 1e-9",
          "[formation][eigen]") {
  // lambda_min(B_ff) by the LDL^T shift-invert, lambda_max(B_ff) and lambda_max(L) by unrestarted Lanczos
  // to their looser tolerance, lambda_min on its own thread: against the dense solver.
  for (int d : {2, 3}) {
    const Scenario sc = lattice(d == 2 ? 300 : 200, d);
    const Formation dense = build_formation(sc, {100000});
    const Formation sparse = build_formation(sc, {10});
    REQUIRE(sparse.B_ff.rows() > 400);
    CHECK(sparse.uniqueness.lambda_min_method == EigenMethod::lanczos);
    CHECK(sparse.uniqueness.lambda_max_method == EigenMethod::lanczos_unrestarted);
    CHECK(sparse.H_norm_method == EigenMethod::lanczos_unrestarted);
    CHECK(dense.uniqueness.lambda_min_method == EigenMethod::dense);
    const auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
    CHECK(rel(sparse.uniqueness.lambda_min_Bff, dense.uniqueness.lambda_min_Bff) <= 1e-9);
    CHECK(rel(sparse.uniqueness.lambda_max_Bff, dense.uniqueness.lambda_max_Bff) <= 1e-9);
    CHECK(rel(sparse.H_norm, dense.H_norm) <= 1e-9);
    CHECK(sparse.uniqueness.holds == dense.uniqueness.holds);
    CHECK(sparse.uniqueness.holds);
  }
}

TEST_CASE("the closest pair of targets: the binned search finds the sweep's pair, ties included",
          "[formation]") {
  // Integer grid points (every distance and x repeated many times): the pair reported must be the
  // sweep's first at the minimum, not just any pair at that distance.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const int d = trial % 2 ? 3 : 2;
    Scenario sc = base(d);
    std::uniform_int_distribution<int> u(0, d == 2 ? 30 : 9);
    std::set<std::tuple<int, int, int>> used;
    while (static_cast<int>(sc.robots.size()) < 300) {
      const std::tuple<int, int, int> c{u(rng), u(rng), d == 3 ? u(rng) : 0};
      if (!used.insert(c).second) continue;
      // Spacing 1.5 m (or a random scale on odd trials): not a power of two, so norms round.
      const double s = trial < 2 ? 1.5 : 0.37 + 0.1 * trial;
      const Vec3 p(s * std::get<0>(c), s * std::get<1>(c), s * std::get<2>(c));
      const int i = static_cast<int>(sc.robots.size());
      sc.robots.push_back(robot("R" + std::to_string(i), i < 3 ? Role::leader : Role::follower, p, p));
    }
    for (int i = 1; i < 300; ++i) sc.edges.push_back({0, i});
    const Formation f = build_formation(sc, {100000});
    const auto [best, pair] = closest_pair_sweep(f.p_star_W);
    CHECK(f.min_target_separation == best);
    CHECK(f.min_target_pair == pair);
  }
  // The generated lattices (a whole column within the sweep's window).
  for (int d : {2, 3}) {
    const Formation f = build_formation(lattice(1000, d));
    const auto [best, pair] = closest_pair_sweep(f.p_star_W);
    CHECK(f.min_target_separation == best);
    CHECK(f.min_target_pair == pair);
    CHECK(std::abs(best - 2.0) < 1e-5);  // the lattice spacing
  }
}

TEST_CASE("a 5 000-robot generated lattice goes through the sparse path: verified, unique",
          "[formation][eigen]") {
  const Scenario sc = lattice(5000, 2);
  const Formation f = build_formation(sc);
  REQUIRE(f.B_ff.rows() == 2 * 4997);
  CHECK(f.uniqueness.lambda_min_method == EigenMethod::lanczos);
  CHECK(f.uniqueness.lambda_max_method == EigenMethod::lanczos_unrestarted);
  CHECK(f.H_norm_method == EigenMethod::lanczos_unrestarted);
  CHECK(f.uniqueness.holds);
  // lambda_min(B_ff) is a minimum of Rayleigh quotients and lambda_max a maximum: a random
  // vector's quotient lies between them.
  Eigen::VectorXd v = Eigen::VectorXd::Random(f.B_ff.rows());
  const double rho = v.dot(f.B_ff * v) / v.squaredNorm();
  CHECK(f.uniqueness.lambda_min_Bff > 0);
  CHECK(f.uniqueness.lambda_min_Bff < rho);
  CHECK(rho < f.uniqueness.lambda_max_Bff);
  // The triangulated lattice's Laplacian: lambda_max <= 2 max degree = 12, ||H||^2 near 9.
  CHECK(f.H_norm * f.H_norm > 8.5);
  CHECK(f.H_norm * f.H_norm < 12);
  CHECK(std::abs(f.min_target_separation - 2.0) < 1e-5);
}

TEST_CASE("build_formation's B_ff (taken out of B) is follower_block's, bit for bit", "[formation]") {
  for (int d : {2, 3}) {
    const GenerateOptions g{.robots = d == 2 ? 700 : 500, .dimension = d, .leaders = 6};
    Scenario sc = parse_scenario(generate_scenario(g), "lattice.yaml");
    // The two ends of an edge made leaders as well: an edge between leaders adds nothing to B_ff.
    const Edge e0 = sc.edges[0];
    sc.robots[e0.i].role = Role::leader;
    sc.robots[e0.j].role = Role::leader;
    const Formation f = build_formation(sc);
    REQUIRE(f.leaders.size() >= 7);
    std::vector<std::pair<int, int>> pairs;
    for (const Edge& e : f.edges) pairs.emplace_back(e.i, e.j);
    const Eigen::SparseMatrix<double> want = follower_block(f, pairs);
    INFO("d = " << d);
    REQUIRE(f.B_ff.rows() == want.rows());
    REQUIRE(f.B_ff.cols() == want.cols());
    REQUIRE(f.B_ff.isCompressed());
    REQUIRE(f.B_ff.nonZeros() == want.nonZeros());
    const auto n = static_cast<std::size_t>(want.cols()), nnz = static_cast<std::size_t>(want.nonZeros());
    CHECK(std::memcmp(f.B_ff.outerIndexPtr(), want.outerIndexPtr(), (n + 1) * sizeof(int)) == 0);
    CHECK(std::memcmp(f.B_ff.innerIndexPtr(), want.innerIndexPtr(), nnz * sizeof(int)) == 0);
    CHECK(std::memcmp(f.B_ff.valuePtr(), want.valuePtr(), nnz * sizeof(double)) == 0);
  }
}

TEST_CASE("build_formation's B is setFromTriplets' of the edges' projections, bit for bit", "[formation]") {
  // The reference: the triplets of eq. (5), edge by edge, as B was assembled before.
  const auto by_triplets = [](const Formation& f) {
    const int d = f.d;
    std::vector<Eigen::Triplet<double>> tri;
    for (int k = 0; k < f.m; ++k) {
      const Mat3 P = f.g_star[k].projection();
      const int i = f.edges[k].i, j = f.edges[k].j;
      for (int r = 0; r < d; ++r) {
        for (int c = 0; c < d; ++c) {
          const double v = P(r, c);
          if (v == 0.0) continue;
          tri.emplace_back(i * d + r, i * d + c, v);
          tri.emplace_back(j * d + r, j * d + c, v);
          tri.emplace_back(i * d + r, j * d + c, -v);
          tri.emplace_back(j * d + r, i * d + c, -v);
        }
      }
    }
    Eigen::SparseMatrix<double> B(f.n * d, f.n * d);
    B.setFromTriplets(tri.begin(), tri.end());
    return B;
  };
  std::vector<Scenario> cases;
  for (int d : {2, 3}) {
    const GenerateOptions g{.robots = d == 2 ? 400 : 300, .dimension = d, .leaders = 5};
    cases.push_back(parse_scenario(generate_scenario(g), "lattice.yaml"));
  }
  {
    // A complete graph on points in general position in 3-D: every block full, edges listed in
    // a scrambled order and orientation.
    Scenario sc = base(3);
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    for (int i = 0; i < 9; ++i) {
      const Vec3 p(u(rng), u(rng), u(rng));
      sc.robots.push_back(robot("r" + std::to_string(i), i < 2 ? Role::leader : Role::follower, p, p));
    }
    std::vector<std::pair<int, int>> edges;
    for (int i = 0; i < 9; ++i) {
      for (int j = i + 1; j < 9; ++j) edges.emplace_back((i + j) % 2 ? j : i, (i + j) % 2 ? i : j);
    }
    std::shuffle(edges.begin(), edges.end(), rng);
    connect(sc, edges);
    cases.push_back(sc);
  }
  for (const Scenario& sc : cases) {
    const Formation f = build_formation(sc);
    const Eigen::SparseMatrix<double> want = by_triplets(f);
    INFO(sc.n() << " robots, d = " << sc.dimension);
    REQUIRE(f.B.isCompressed());
    REQUIRE(f.B.rows() == want.rows());
    REQUIRE(f.B.nonZeros() == want.nonZeros());
    const auto n = static_cast<std::size_t>(want.cols()), nnz = static_cast<std::size_t>(want.nonZeros());
    CHECK(std::memcmp(f.B.outerIndexPtr(), want.outerIndexPtr(), (n + 1) * sizeof(int)) == 0);
    CHECK(std::memcmp(f.B.innerIndexPtr(), want.innerIndexPtr(), nnz * sizeof(int)) == 0);
    CHECK(std::memcmp(f.B.valuePtr(), want.valuePtr(), nnz * sizeof(double)) == 0);
  }
}
