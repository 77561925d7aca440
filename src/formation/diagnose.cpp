// Null space of B_ff and greedy edge suggestions (see diagnose.hpp).
#include "bfsim/formation/diagnose.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <unordered_set>

namespace bfsim {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

double max_abs_diag(const SpMat& A) {
  double s = 0;
  for (int k = 0; k < A.outerSize(); ++k) {
    for (SpMat::InnerIterator it(A, k); it; ++it) {
      if (it.row() == it.col()) s = std::max(s, std::abs(it.value()));
    }
  }
  return s;
}

// Rayleigh-Ritz on the orthonormal columns Q: eigenpairs of Q^T A Q lifted back, ascending.
void ritz(const SpMat& A, const Eigen::MatrixXd& Q, Eigen::MatrixXd& U, Eigen::VectorXd& theta,
          Eigen::VectorXd& resid) {
  const Eigen::MatrixXd AQ = A * Q;
  const Eigen::MatrixXd H = Q.transpose() * AQ;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H + H.transpose()));
  theta = es.eigenvalues();
  U = Q * es.eigenvectors();
  const Eigen::MatrixXd AU = AQ * es.eigenvectors();
  resid.resize(theta.size());
  for (Eigen::Index c = 0; c < theta.size(); ++c) resid[c] = (AU.col(c) - theta[c] * U.col(c)).norm();
}

Eigen::MatrixXd orthonormal(const Eigen::MatrixXd& X) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
  return qr.householderQ() * Eigen::MatrixXd::Identity(X.rows(), X.cols());
}

std::uint64_t key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

}  // namespace

NullSpace null_space_psd(const SpMat& A, double threshold, int max_modes, int dense_limit) {
  NullSpace ns;
  const Eigen::Index n = A.rows();
  if (n == 0) return ns;
  Eigen::MatrixXd U;
  Eigen::VectorXd theta, resid;
  if (n <= dense_limit || n <= max_modes + 4) {
    const Eigen::MatrixXd D(A);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(D);
    theta = es.eigenvalues();
    U = es.eigenvectors();
    resid = (D * U - U * theta.asDiagonal()).colwise().norm().transpose();
  } else {
    // Block inverse iteration on (A + s I)^-1: a null vector's eigenvalue 1/s dominates the next,
    // 1/(lambda + s), by lambda / s, so a few iterations suffice for any lambda >> s.
    const double scale = std::max(max_abs_diag(A), std::numeric_limits<double>::min());
    const double s = 1e-7 * scale;
    SpMat As = A;
    for (Eigen::Index i = 0; i < n; ++i) As.coeffRef(i, i) += s;
    Eigen::SimplicialLDLT<SpMat> ldlt(As);
    if (ldlt.info() != Eigen::Success) return ns;  // cannot happen for A >= 0; nothing found
    const Eigen::Index k = std::min<Eigen::Index>(n, max_modes + 4);
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::MatrixXd X(n, k);
    for (Eigen::Index c = 0; c < k; ++c) {
      for (Eigen::Index r = 0; r < n; ++r) X(r, c) = u(rng);
    }
    Eigen::MatrixXd Q = orthonormal(X);
    const double tol = 1e-10 * scale;
    for (int it = 1; it <= 60; ++it) {
      Q = orthonormal(ldlt.solve(Q));
      if (it < 3) continue;
      ritz(A, Q, U, theta, resid);
      bool done = true;
      for (Eigen::Index c = 0; c < k; ++c) {
        if (theta[c] <= threshold && resid[c] > tol) done = false;
      }
      if (done) break;
    }
  }
  int count = 0;
  while (count < theta.size() && theta[count] <= threshold) ++count;
  ns.truncated = count > max_modes || (count == theta.size() && count < n);
  count = std::min(count, max_modes);
  ns.V = U.leftCols(count);
  for (int c = 0; c < count; ++c) {
    ns.eigenvalues.push_back(theta[c]);
    ns.residuals.push_back(resid[c]);
  }
  if (count > 1) {
    // Rotate the basis to be local: with V^T P = Q R (pivoted QR), the columns of V Q vanish on
    // the pivot rows of the columns before them, so followers that slide independently get one
    // mode each instead of mixtures.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(ns.V.transpose());
    const Eigen::MatrixXd R = qr.householderQ();
    ns.V = ns.V * R;
  }
  // Sign: the entry of largest magnitude is positive (deterministic output).
  for (Eigen::Index c = 0; c < ns.V.cols(); ++c) {
    Eigen::Index at = 0;
    ns.V.col(c).cwiseAbs().maxCoeff(&at);
    if (ns.V(at, c) < 0) ns.V.col(c) *= -1;
  }
  return ns;
}

Diagnosis diagnose_uniqueness(const Formation& f, const DiagnoseOptions& opt) {
  Diagnosis dg;
  const int d = f.d;
  dg.threshold = f.uniqueness.threshold;
  std::vector<std::pair<int, int>> graph;
  std::unordered_set<std::uint64_t> present;
  double longest = 0;
  for (const Edge& e : f.edges) {
    graph.emplace_back(e.i, e.j);
    present.insert(key(e.i, e.j));
    longest = std::max(longest, (f.p_star_W[e.i] - f.p_star_W[e.j]).norm());
  }
  if (longest == 0) longest = f.min_target_separation;
  dg.candidate_range = opt.range_factor * longest;

  SpMat Bff = f.B_ff;
  // Free followers of a basis V: (robot, squared share summed over the modes), largest first.
  auto free_of = [&](const Eigen::MatrixXd& V) {
    std::vector<std::pair<double, int>> out;
    for (std::size_t s = 0; s < f.followers.size(); ++s) {
      const double w = V.middleRows(static_cast<Eigen::Index>(s) * d, d).squaredNorm();
      if (std::sqrt(w) > opt.move_share) out.emplace_back(w, f.followers[s]);
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    return out;
  };

  NullSpace ns = null_space_psd(Bff, dg.threshold, opt.max_modes, opt.dense_limit);
  dg.nullity = static_cast<int>(ns.V.cols());
  dg.truncated = ns.truncated;
  for (Eigen::Index c = 0; c < ns.V.cols(); ++c) {
    NullMode m;
    m.eigenvalue = ns.eigenvalues[c];
    m.residual = ns.residuals[c];
    std::vector<FreeMotion> all;
    for (std::size_t s = 0; s < f.followers.size(); ++s) {
      Vec3 v = Vec3::Zero();
      for (int a = 0; a < d; ++a) v[a] = ns.V(static_cast<Eigen::Index>(s) * d + a, c);
      const double share = v.norm();
      if (share > opt.move_share) all.push_back({f.followers[s], v / share, share});
    }
    std::stable_sort(all.begin(), all.end(), [](const FreeMotion& a, const FreeMotion& b) { return a.share > b.share; });
    m.moves_total = static_cast<int>(all.size());
    if (static_cast<int>(all.size()) > opt.max_moves_listed) all.resize(opt.max_moves_listed);
    m.moves = std::move(all);
    dg.modes.push_back(std::move(m));
  }
  {
    std::vector<std::pair<double, int>> fr = free_of(ns.V);
    dg.free_followers_total = static_cast<int>(fr.size());
    for (const auto& [w, r] : fr) dg.free_followers.push_back(r);
    std::sort(dg.free_followers.begin(), dg.free_followers.end());
    if (static_cast<int>(dg.free_followers.size()) > opt.max_free_listed) dg.free_followers.resize(opt.max_free_listed);
  }

  // Greedy: each step takes the current null basis V, scores every candidate edge (i, j) by the
  // null space it leaves, V^T dB V = W^T P W with W = V_i - V_j (exact: B_ff + dB is singular iff
  // that matrix is, as both terms are PSD), adds the best and verifies lambda_min by an eigensolve.
  for (int step = 0; step < opt.max_suggestions && ns.V.cols() > 0; ++step) {
    const Eigen::MatrixXd& V = ns.V;
    const Eigen::Index k = V.cols();
    const std::vector<std::pair<double, int>> fr = free_of(V);
    struct Scored {
      int nullity;
      double lam;  // smallest eigenvalue of V^T dB V above the threshold (an upper bound on the new lambda_min when nullity is 0)
      double length;
      int i, j;
    };
    std::optional<Scored> best;
    const int n_free = std::min<int>(static_cast<int>(fr.size()), opt.max_free_followers);
    for (int q = 0; q < n_free; ++q) {
      const int i = fr[q].second;
      std::vector<std::pair<double, int>> near;
      for (int j = 0; j < f.n; ++j) {
        if (j == i || present.count(key(i, j))) continue;
        const double dist = (f.p_star_W[j] - f.p_star_W[i]).norm();
        if (dist <= dg.candidate_range) near.emplace_back(dist, j);
      }
      std::sort(near.begin(), near.end());
      if (static_cast<int>(near.size()) > opt.nearest) near.resize(opt.nearest);
      const int si = f.follower_slot[i];
      for (const auto& [dist, j] : near) {
        const auto g = Bearing::between(f.p_star_W[i], f.p_star_W[j]);
        if (!g) continue;
        const Eigen::MatrixXd P = g->projection().topLeftCorner(d, d);
        Eigen::MatrixXd W = V.middleRows(static_cast<Eigen::Index>(si) * d, d);
        const int sj = f.follower_slot[j];
        if (sj >= 0) W -= V.middleRows(static_cast<Eigen::Index>(sj) * d, d);
        const Eigen::MatrixXd M = W.transpose() * P * W;
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M, Eigen::EigenvaluesOnly);
        int nullity = 0;
        while (nullity < k && es.eigenvalues()[nullity] <= dg.threshold) ++nullity;
        const double lam = nullity < k ? es.eigenvalues()[nullity] : 0.0;
        const Scored sc{nullity, lam, dist, i, j};
        if (!best || sc.nullity < best->nullity ||
            (sc.nullity == best->nullity && (sc.lam > best->lam * (1 + 1e-9) ||
                                             (sc.lam >= best->lam * (1 - 1e-9) && sc.length < best->length)))) {
          best = sc;
        }
      }
    }
    if (!best || best->nullity == k) break;  // no candidate removes any free motion
    graph.emplace_back(best->i, best->j);
    present.insert(key(best->i, best->j));
    Bff = follower_block(f, graph);
    EdgeSuggestion s;
    s.i = best->i;
    s.j = best->j;
    s.length = best->length;
    s.lambda_min_after = std::max(0.0, lambda_min_psd_verified(Bff, opt.dense_limit).value);
    ns = null_space_psd(Bff, dg.threshold, opt.max_modes, opt.dense_limit);
    s.nullity_after = static_cast<int>(ns.V.cols());
    dg.suggestions.push_back(s);
    if (s.lambda_min_after > dg.threshold) {
      dg.fixed = true;
      break;
    }
  }
  return dg;
}

}  // namespace bfsim
