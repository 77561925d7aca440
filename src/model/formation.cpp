// Formation model: H, g*, B, B_ff and the checks of Lemma 1 and Theorem 1.
#include "bfsim/model/formation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace bfsim {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

double dense_extreme(const SpMat& A, bool smallest) {
  const Eigen::MatrixXd D(A);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(D, Eigen::EigenvaluesOnly);
  return smallest ? es.eigenvalues()(0) : es.eigenvalues()(D.rows() - 1);
}

int krylov_size(Eigen::Index n) { return static_cast<int>(std::min<Eigen::Index>(n, 20)); }

}  // namespace

double lambda_max_sym(const SpMat& A, int dense_limit) {
  if (A.rows() == 0) return 0;
  if (A.rows() <= dense_limit || A.rows() < 3) return dense_extreme(A, false);
  Spectra::SparseSymMatProd<double> op(A);
  Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, 1, krylov_size(A.rows()));
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 2000, 1e-12);
  if (eigs.info() != Spectra::CompInfo::Successful) {
    throw std::runtime_error("lambda_max: Spectra did not converge");
  }
  return eigs.eigenvalues()(0);
}

double lambda_min_psd(const SpMat& A, int dense_limit) {
  if (A.rows() == 0) return 0;
  if (A.rows() <= dense_limit || A.rows() < 3) return dense_extreme(A, true);
  // Shift-invert just below 0: A - sigma I is positive definite even when A is singular, and the
  // eigenvalue nearest sigma is lambda_min because A >= 0.
  // Scale from Gershgorin's bound (max absolute row sum >= lambda_max): no second eigensolve.
  Eigen::VectorXd row_sum = Eigen::VectorXd::Zero(A.rows());
  for (int col = 0; col < A.outerSize(); ++col) {
    for (SpMat::InnerIterator it(A, col); it; ++it) row_sum[it.row()] += std::abs(it.value());
  }
  const double scale = row_sum.maxCoeff();
  const double sigma = -1e-3 * std::max(scale, 1e-300);
  Spectra::SparseSymShiftSolve<double> op(A);
  Spectra::SymEigsShiftSolver<Spectra::SparseSymShiftSolve<double>> eigs(
      op, 1, krylov_size(A.rows()), sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12);
  if (eigs.info() != Spectra::CompInfo::Successful) {
    throw std::runtime_error("lambda_min: Spectra did not converge");
  }
  return eigs.eigenvalues()(0);
}

Condition13 condition13_for(const Formation& f, double gamma) {
  Condition13 c;
  c.gamma = gamma;
  c.delta0 = 0;
  for (int i = 0; i < f.n; ++i) c.delta0 += (f.p0_W[i] - f.p_star_W[i]).squaredNorm();
  c.delta0 = std::sqrt(c.delta0);
  const double sqrt_n = std::sqrt(static_cast<double>(f.n));
  c.bound = (f.min_target_separation - gamma) / sqrt_n;
  c.holds = gamma > 0 && gamma < f.min_target_separation && c.delta0 <= c.bound;
  const double g_max = f.min_target_separation - sqrt_n * c.delta0;
  if (g_max > 0) c.gamma_max = g_max;
  return c;
}

Formation build_formation(const Scenario& sc, const FormationOptions& opt) {
  Formation f;
  f.n = sc.n();
  f.d = sc.dimension;
  f.m = static_cast<int>(sc.edges.size());
  f.edges = sc.edges;
  f.follower_slot.assign(f.n, -1);
  for (int i = 0; i < f.n; ++i) {
    const RobotSpec& r = sc.robots[i];
    f.p_star_W.push_back(r.target_W);
    f.p0_W.push_back(r.start_W);
    if (r.role == Role::leader) {
      f.leaders.push_back(i);
    } else {
      f.follower_slot[i] = static_cast<int>(f.followers.size());
      f.followers.push_back(i);
    }
  }

  // Desired bearings and neighbour lists. Targets are >= 2 radius apart (validated), so every
  // g*_k is defined.
  f.neighbors.assign(f.n, {});
  for (int k = 0; k < f.m; ++k) {
    const Edge& e = f.edges[k];
    auto g = Bearing::between(f.p_star_W[e.i], f.p_star_W[e.j]);
    if (!g) throw std::logic_error("coincident targets passed validation");
    f.g_star.push_back(*g);
    f.neighbors[e.i].push_back({e.j, k});
    f.neighbors[e.j].push_back({e.i, k});
  }

  // Bearing Laplacian, eq. (5): diagonal blocks sum P_g*, off-diagonal blocks -P_g*.
  const int d = f.d;
  std::vector<Eigen::Triplet<double>> tri;
  tri.reserve(static_cast<std::size_t>(f.m) * 4 * d * d);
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
  f.B.resize(f.n * d, f.n * d);
  f.B.setFromTriplets(tri.begin(), tri.end());

  // Follower block B_ff, eq. (6), in the order of `followers`.
  std::vector<Eigen::Triplet<double>> ff;
  for (int col = 0; col < f.B.outerSize(); ++col) {
    for (SpMat::InnerIterator it(f.B, col); it; ++it) {
      const int si = f.follower_slot[it.row() / d], sj = f.follower_slot[it.col() / d];
      if (si < 0 || sj < 0) continue;
      ff.emplace_back(si * d + static_cast<int>(it.row() % d), sj * d + static_cast<int>(it.col() % d),
                      it.value());
    }
  }
  const int nf = static_cast<int>(f.followers.size());
  f.B_ff.resize(nf * d, nf * d);
  f.B_ff.setFromTriplets(ff.begin(), ff.end());

  // Lemma 1. B depends on bearings only, so it is invariant to the formation's scale; the
  // singularity threshold is relative to ||B_ff|| (= lambda_max), i.e. to the graph's degree.
  Uniqueness& u = f.uniqueness;
  u.lambda_max_Bff = lambda_max_sym(f.B_ff, opt.dense_limit);
  u.lambda_min_Bff = lambda_min_psd(f.B_ff, opt.dense_limit);
  u.threshold = 1e-9 * std::max(u.lambda_max_Bff, 1.0);
  u.holds = u.lambda_min_Bff > u.threshold;

  // ||H_bar|| = ||H||: sqrt of the largest eigenvalue of the graph Laplacian L = H^T H.
  std::vector<Eigen::Triplet<double>> lt;
  std::vector<double> degree(f.n, 0.0);
  for (const Edge& e : f.edges) {
    lt.emplace_back(e.i, e.j, -1.0);
    lt.emplace_back(e.j, e.i, -1.0);
    degree[e.i] += 1;
    degree[e.j] += 1;
  }
  for (int i = 0; i < f.n; ++i) lt.emplace_back(i, i, degree[i]);
  SpMat L(f.n, f.n);
  L.setFromTriplets(lt.begin(), lt.end());
  f.H_norm = std::sqrt(std::max(0.0, lambda_max_sym(L, opt.dense_limit)));

  // p~* = p* - 1 (x) centroid.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : f.p_star_W) centroid += p;
  centroid /= f.n;
  double pt2 = 0;
  for (const Vec3& p : f.p_star_W) pt2 += (p - centroid).squaredNorm();
  f.ptilde_norm = std::sqrt(pt2);

  // Closest pair of targets: sweep on x with the best distance as the pruning window.
  std::vector<int> order(f.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return f.p_star_W[a].x() < f.p_star_W[b].x(); });
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < f.n; ++a) {
    for (int b = a + 1; b < f.n; ++b) {
      const Vec3& pa = f.p_star_W[order[a]];
      const Vec3& pb = f.p_star_W[order[b]];
      if (pb.x() - pa.x() >= best) break;
      const double dist = (pb - pa).norm();
      if (dist < best) {
        best = dist;
        f.min_target_pair = {std::min(order[a], order[b]), std::max(order[a], order[b])};
      }
    }
  }
  f.min_target_separation = best;

  f.condition13 = condition13_for(f, sc.collision.gamma);

  // Condition (14) and the rates of (20).
  const double radius_term = f.H_norm * (f.condition13.delta0 + f.ptilde_norm);
  Condition14& c14 = f.condition14;
  c14.lhs = sc.controller.b * sc.controller.h * u.lambda_min_Bff;
  c14.rhs = 2.0 * radius_term;
  c14.holds = c14.lhs > c14.rhs;
  if (radius_term > 0) {
    f.a_bar = sc.controller.a * u.lambda_min_Bff / radius_term;
    f.b_bar = sc.controller.b * u.lambda_min_Bff / radius_term;
  }
  return f;
}

}  // namespace bfsim
