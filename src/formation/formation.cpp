// Formation model: H, g*, B, B_ff and the checks of Lemma 1 and Theorem 1.
#include "bfsim/formation/formation.hpp"
#include "bfsim/core/point_span.hpp"
#include "formation/lanczos.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <atomic>
#include <exception>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include <stdexcept>

namespace bfsim {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Sizes up to which the dense solver is the last resort once every sparse method has failed
// (O(n^3): a few seconds at 4000).
constexpr Eigen::Index kDenseFallbackLimit = 4000;
// Accepted residual ||A v - lambda v||, relative to max|a_ii| (<= ||A|| <= Gershgorin's bound for
// PSD A). Spectra is asked for 1e-12, so a converged answer passes with margin.
constexpr double kResidualTol = 1e-10;
// Spectra's tolerance on the retries: looser than the first attempt's 1e-12 (clustered spectra,
// e.g. long paths and cycles, converge far faster) but still 10x inside kResidualTol.
constexpr double kWideTol = 1e-11;
// lambda_max on the sparse path: the Lanczos stopping tolerance (relative to |theta|; the
// unrestarted Lanczos and Spectra's first attempt) and the accepted residual, relative to
// max|a_ii| as above. lambda_max only scales the singularity threshold (1e-9 lambda_max) and is
// printed; Lanczos' Ritz value is a Rayleigh quotient, <= lambda_max, and its error is of order
// residual^2 / gap: on the generated lattices the value agrees with the 1e-12 solve to ~1e-11
// relative at a third of the restarts (the top of the spectrum is clustered). Residual <= 1e-6
// still puts an eigenvalue within 1e-6 max|a_ii| of the value.
constexpr double kMaxTol = 1e-7;
constexpr double kMaxResidualTol = 1e-6;
// lambda_min on matrices of more rows than this (d = 3 coordinates of 10 000 robots) factors
// A - sigma I with CHOLMOD and runs Spectra with kCholmodKrylov vectors; smaller ones keep
// Eigen's SimplicialLDLT and 20 vectors, and so their values to the last bit.
constexpr Eigen::Index kCholmodRows = 30000;
constexpr int kCholmodKrylov = 10;

double dense_extreme(const SpMat& A, bool smallest) {
  const Eigen::MatrixXd D(A);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(D, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) {
    throw std::runtime_error(std::string(smallest ? "lambda_min" : "lambda_max") +
                             ": dense SelfAdjointEigenSolver failed");
  }
  return smallest ? es.eigenvalues()(0) : es.eigenvalues()(D.rows() - 1);
}

// Gershgorin's discs and the diagonal: for symmetric A every eigenvalue lies in [lo, hi], and
// lambda_min <= min a_ii, lambda_max >= max a_ii (Rayleigh quotients of unit vectors).
struct Bounds {
  double lo = 0, hi = 0;          // Gershgorin
  double diag_min = 0, diag_max = 0;
  double scale = 0;               // max |a_ii| (0 only if the diagonal is zero)
  double radius = 0;              // max over rows of sum |a_ij|
};

Bounds bounds_of(const SpMat& A) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(n), off = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd abs_sum = Eigen::VectorXd::Zero(n);
  for (int col = 0; col < A.outerSize(); ++col) {
    for (SpMat::InnerIterator it(A, col); it; ++it) {
      abs_sum[it.row()] += std::abs(it.value());
      if (it.row() == it.col()) {
        diag[it.row()] += it.value();
      } else {
        off[it.row()] += std::abs(it.value());
      }
    }
  }
  Bounds b;
  b.lo = (diag - off).minCoeff();
  b.hi = (diag + off).maxCoeff();
  b.diag_min = diag.minCoeff();
  b.diag_max = diag.maxCoeff();
  b.scale = diag.cwiseAbs().maxCoeff();
  b.radius = abs_sum.maxCoeff();
  return b;
}

// Accepts (value, v) when v is a unit-ish vector with a small residual and value is inside the
// bounds that the extreme eigenvalue must satisfy. Returns the residual, or an empty optional
// with `why` set.
std::optional<double> verify(const SpMat& A, const Bounds& b, double value, Eigen::VectorXd v,
                             bool smallest, std::string& why, double residual_tol = kResidualTol) {
  std::ostringstream o;
  const double nv = v.norm();
  if (!std::isfinite(value) || !(nv > 0) || !std::isfinite(nv)) {
    o << "non-finite result (" << value << ")";
    why = o.str();
    return std::nullopt;
  }
  v /= nv;
  const double r = (A * v - value * v).norm();
  const double tol = residual_tol * std::max(b.scale, std::numeric_limits<double>::min());
  const double slack = tol + 1e-12 * b.radius;
  if (!(r <= tol)) {
    o << "residual " << r << " > " << tol << " (value " << value << ")";
  } else if (value > b.hi + slack || value < b.lo - slack) {
    o << "value " << value << " outside Gershgorin's [" << b.lo << ", " << b.hi << "]";
  } else if (smallest && value > b.diag_min + slack) {
    o << "value " << value << " above min a_ii = " << b.diag_min << ": not the smallest";
  } else if (!smallest && value < b.diag_max - slack) {
    o << "value " << value << " below max a_ii = " << b.diag_max << ": not the largest";
  } else {
    return r;
  }
  why = o.str();
  return std::nullopt;
}

Eigen::VectorXd start_vector(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// One Spectra run; returns (value, vector) or sets `why`.
template <class Solver>
std::optional<std::pair<double, Eigen::VectorXd>> run_spectra(Solver& eigs, Spectra::SortRule rule,
                                                              int maxit, double tol,
                                                              const Eigen::VectorXd* v0,
                                                              std::string& why) {
  try {
    if (v0) {
      eigs.init(v0->data());
    } else {
      eigs.init();
    }
    eigs.compute(rule, maxit, tol);
    if (eigs.info() != Spectra::CompInfo::Successful) {
      why = "did not converge in " + std::to_string(maxit) + " restarts";
      return std::nullopt;
    }
    return std::make_pair(eigs.eigenvalues()(0), Eigen::VectorXd(eigs.eigenvectors().col(0)));
  } catch (const std::exception& e) {
    why = std::string("threw: ") + e.what();
    return std::nullopt;
  }
}
int krylov_size(Eigen::Index n) { return static_cast<int>(std::min<Eigen::Index>(n, 20)); }
int wide_krylov_size(Eigen::Index n) { return static_cast<int>(std::min<Eigen::Index>(n, 64)); }

// Power iteration on A + s I (s >= 0 makes it PSD) with the Rayleigh quotient of A; stops once
// the residual passes `verify`. Work capped at ~4e9 multiply-adds.
std::optional<EigenEstimate> power_max(const SpMat& A, const Bounds& b, std::string& why) {
  const double s = std::max(0.0, -b.lo);
  const double nnz = std::max<double>(1.0, static_cast<double>(A.nonZeros() + A.rows()));
  const int maxit = static_cast<int>(std::clamp(4e9 / nnz, 200.0, 20000.0));
  Eigen::VectorXd v = start_vector(A.rows(), 7);
  v.normalize();
  Eigen::VectorXd w;
  std::string last;
  for (int it = 0; it < maxit; ++it) {
    w = A * v;
    const double rho = v.dot(w);
    if (it % 8 == 0 || it + 1 == maxit) {
      if (auto r = verify(A, b, rho, v, false, last)) return EigenEstimate{rho, *r, EigenMethod::power};
    }
    w += s * v;
    const double nw = w.norm();
    if (!(nw > 0) || !std::isfinite(nw)) break;
    v = w / nw;
  }
  why = "no verified value in " + std::to_string(maxit) + " iterations (last: " + last + ")";
  return std::nullopt;
}

// Spectra's shift-and-invert operator y = (A - sigma I)^-1 x by a sparse Cholesky (LDL^T)
// factorisation, Eigen's SimplicialLDLT or CHOLMOD's (below): for sigma < 0 and A >= 0,
// A - sigma I is positive definite. Eigen's is cheaper than the
// SparseLU of Spectra's SparseSymShiftSolve (one triangle, no pivoting): 0.17 s against 0.48 s
// of CPU for lambda_min(B_ff) of the 10 000-robot lattice (one run, side by side).
template <class Factor>
class LdltShiftSolve {
 public:
  using Scalar = double;
  // `name` says which factorisation failed, in the trail of a failed solve.
  LdltShiftSolve(const SpMat& A, const char* name) : A_(A), name_(name) {}
  Factor& factor() { return factor_; }
  Eigen::Index rows() const { return A_.rows(); }
  Eigen::Index cols() const { return A_.cols(); }
  void set_shift(double sigma) {
    SpMat I(A_.rows(), A_.cols());
    I.setIdentity();
    const SpMat M = A_ - sigma * I;
    factor_.compute(M);
    if (factor_.info() != Eigen::Success) {
      throw std::runtime_error(std::string(name_) + " of A - sigma I failed (not positive definite?)");
    }
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, A_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, A_.rows());
    y.noalias() = factor_.solve(x);
  }

 private:
  const SpMat& A_;
  const char* name_;
  Factor factor_;
};
using EigenLdlt = Eigen::SimplicialLDLT<SpMat, Eigen::Lower>;

// The same operator by CHOLMOD's simplicial LDL^T (AMD ordering), for large teams: on the
// 200 000-row B_ff of 100 000 robots it factors in 1.8 s of CPU against 2.1 s for Eigen's
// SimplicialLDLT and solves in 29 ms against 48 ms. (Its supernodal factorisation was no faster
// there with Debian's reference BLAS: a planar lattice's supernodes are small.) The numbers
// differ from Eigen's LDL^T in the last digits, so it is used only above kCholmodRows.
using CholmodLdlt = Eigen::CholmodDecomposition<SpMat, Eigen::Lower>;
void configure(cholmod_common& c) {
  c.nmethods = 1;  // AMD only: METIS' ordering saves a fifth of the flops but costs more than that
  c.method[0].ordering = CHOLMOD_AMD;
  c.supernodal = CHOLMOD_SIMPLICIAL;
  c.print = 0;  // failures are reported by info() and our own message, not on stderr
}

// The closest pair of points and its distance, as the x-sweep of build_formation finds it: the
// minimum of (p_b - p_a).norm() over pairs, and of the pairs at that distance the one first in
// the sweep's order (smallest rank in `order`, then the other's smallest rank), returned as
// (lower index, higher index). Points are binned into cubes of side s, an estimate of the typical
// spacing from the bounding box: every pair closer than s lies in neighbouring cubes, so once a
// pair within s is found the minimum is exact. Returns nullopt (the caller sweeps) when no pair
// is within s, when the cubes would be too many for the keys, or when the cubes are so crowded
// that the distance tests exceed 64 per point.
std::optional<std::pair<double, std::pair<int, int>>> closest_pair_binned(
    const std::vector<Vec3>& p, const std::vector<int>& order) {
  const int n = static_cast<int>(p.size());
  if (n < 64) return std::nullopt;  // the sweep is as fast
  const PointSpan box = point_span(p);
  if (!box.finite || box.dims == 0) return std::nullopt;
  const Vec3& lo = box.lo;
  const Vec3 extent = box.hi - box.lo;
  const int dims = box.dims;
  const double volume = box.measure;
  // Side: twice the edge of a cube holding one point on average (a lattice's spacing or so).
  const double s = 2.0 * std::pow(volume / n, 1.0 / dims);
  constexpr double kMaxCells = 1 << 20;
  for (int k = 0; k < 3; ++k) {
    if (!(s > 0) || !(extent[k] / s < kMaxCells - 2)) return std::nullopt;
  }
  auto cell_of = [&](const Vec3& q, int k) {
    return static_cast<std::uint64_t>(std::floor((q[k] - lo[k]) / s)) + 1;
  };
  auto key = [](std::uint64_t x, std::uint64_t y, std::uint64_t z) { return x | (y << 21) | (z << 42); };
  std::vector<std::pair<std::uint64_t, int>> cell(n);
  for (int i = 0; i < n; ++i) cell[i] = {key(cell_of(p[i], 0), cell_of(p[i], 1), cell_of(p[i], 2)), i};
  std::sort(cell.begin(), cell.end());
  std::vector<int> rank(n);
  for (int r = 0; r < n; ++r) rank[order[r]] = r;
  double best = std::numeric_limits<double>::infinity();
  std::pair<int, int> best_rank{n, n};  // (rank of the pair's first point in the sweep, other's)
  long tests = 0;
  const long max_tests = 64L * n;
  const int span[3] = {extent[0] > 0 ? 1 : 0, extent[1] > 0 ? 1 : 0, extent[2] > 0 ? 1 : 0};
  for (int i = 0; i < n; ++i) {
    const std::uint64_t c[3] = {cell_of(p[i], 0), cell_of(p[i], 1), cell_of(p[i], 2)};
    for (int dx = -span[0]; dx <= span[0]; ++dx) {
      for (int dy = -span[1]; dy <= span[1]; ++dy) {
        for (int dz = -span[2]; dz <= span[2]; ++dz) {
          const std::uint64_t want = key(c[0] + dx, c[1] + dy, c[2] + dz);
          auto it = std::lower_bound(cell.begin(), cell.end(), std::make_pair(want, 0));
          for (; it != cell.end() && it->first == want; ++it) {
            const int j = it->second;
            if (rank[j] <= rank[i]) continue;  // each pair once, i first in the sweep's order
            if (++tests > max_tests) return std::nullopt;
            const double dist = (p[j] - p[i]).norm();
            const std::pair<int, int> r{rank[i], rank[j]};
            if (dist < best || (dist == best && r < best_rank)) {
              best = dist;
              best_rank = r;
            }
          }
        }
      }
    }
  }
  // A closer pair may straddle non-neighbouring cubes unless best < s (a margin for the rounding
  // of the cube indices).
  if (!(best < 0.999 * s)) return std::nullopt;
  const int a = order[best_rank.first], b = order[best_rank.second];
  return std::make_pair(best, std::make_pair(std::min(a, b), std::max(a, b)));
}

// B of eq. (5) written column by column: what setFromTriplets made of the triplets (i i +P,
// j j +P, i j -P, j i -P) of each edge k = (i, j) in edge order, each entry's nonzero terms
// summed in that order and rows ascending (tests/formation/test_formation.cpp compares), with
// neither the ~4 million triplets nor their sort (0.28 s at 100 000 robots).
SpMat bearing_laplacian(const Formation& f) {
  const int d = f.d;
  SpMat B(static_cast<Eigen::Index>(f.n) * d, static_cast<Eigen::Index>(f.n) * d);
  B.reserve(static_cast<Eigen::Index>(f.n + 2 * f.m) * d * d);
  std::vector<Mat3> P;        // the projections of robot i's edges, in edge order (f.neighbors)
  std::vector<int> by_robot;  // those edges by neighbour index; a pair's edges in edge order
  std::vector<int> in_order;  // 0, 1, ...: all of them, for the diagonal block
  for (int i = 0; i < f.n; ++i) {
    const std::vector<Neighbor>& nbs = f.neighbors[i];
    P.clear();
    for (const Neighbor& nb : nbs) P.push_back(f.g_star[nb.edge].projection());
    in_order.resize(nbs.size());
    std::iota(in_order.begin(), in_order.end(), 0);
    by_robot = in_order;
    std::stable_sort(by_robot.begin(), by_robot.end(), [&](int a, int b) { return nbs[a].j < nbs[b].j; });
    for (int c = 0; c < d; ++c) {
      const Eigen::Index col = static_cast<Eigen::Index>(i) * d + c;
      B.startVec(col);
      // Robot b's rows of this column from the edges `ks` (sign +1: the diagonal block), each
      // entry the sum of its nonzero terms in order.
      const auto rows = [&](int b, const int* ks, std::size_t count, double sign) {
        for (int r = 0; r < d; ++r) {
          double sum = 0;
          bool any = false;
          for (std::size_t q = 0; q < count; ++q) {
            const double v = P[ks[q]](r, c);
            if (v == 0.0) continue;
            sum = any ? sum + sign * v : sign * v;
            any = true;
          }
          if (any) B.insertBack(static_cast<Eigen::Index>(b) * d + r, col) = sum;
        }
      };
      const auto diagonal = [&] { rows(i, in_order.data(), in_order.size(), 1.0); };
      bool diagonal_done = false;
      for (std::size_t q = 0; q < by_robot.size();) {
        const int b = nbs[by_robot[q]].j;
        std::size_t end = q;
        while (end < by_robot.size() && nbs[by_robot[end]].j == b) ++end;
        if (!diagonal_done && b > i) {
          diagonal();
          diagonal_done = true;
        }
        rows(b, by_robot.data() + q, end - q, -1.0);
        q = end;
      }
      if (!diagonal_done) diagonal();
    }
  }
  B.finalize();
  B.makeCompressed();
  return B;
}

// B_ff as the follower rows and columns of B, for build_formation: the entries of
// follower_block(f, f's edges) bit for bit (each is the same projections summed in edge order
// by setFromTriplets; tests/formation/test_formation.cpp compares the two), without assembling
// and sorting a second set of triplets (0.3 s at 100 000 robots). Followers are in index order,
// so the rows of a column stay sorted.
SpMat follower_part(const SpMat& B, const Formation& f) {
  const int d = f.d;
  const Eigen::Index nf = static_cast<Eigen::Index>(f.followers.size());
  SpMat out(nf * d, nf * d);
  out.reserve(B.nonZeros());
  for (Eigen::Index s = 0; s < nf; ++s) {
    for (int c = 0; c < d; ++c) {
      const Eigen::Index col = s * d + c;
      out.startVec(col);
      for (SpMat::InnerIterator it(B, static_cast<Eigen::Index>(f.followers[s]) * d + c); it; ++it) {
        const int slot = f.follower_slot[it.row() / d];
        if (slot >= 0) out.insertBack(static_cast<Eigen::Index>(slot) * d + it.row() % d, col) = it.value();
      }
    }
  }
  out.finalize();
  out.makeCompressed();
  return out;
}

[[noreturn]] void fail(const char* what, Eigen::Index n, const std::vector<std::string>& trail) {
  std::ostringstream o;
  o << what << ": no method gave a verified eigenvalue for a " << n << "x" << n << " matrix";
  for (const std::string& t : trail) o << "; " << t;
  throw std::runtime_error(o.str());
}

}  // namespace

const char* to_string(EigenMethod m) {
  switch (m) {
    case EigenMethod::trivial: return "trivial";
    case EigenMethod::dense: return "dense";
    case EigenMethod::lanczos: return "lanczos";
    case EigenMethod::lanczos_wide: return "lanczos_wide";
    case EigenMethod::lanczos_plain: return "lanczos_plain";
    case EigenMethod::lanczos_unrestarted: return "lanczos_unrestarted";
    case EigenMethod::power: return "power";
    case EigenMethod::dense_fallback: return "dense_fallback";
    case EigenMethod::gershgorin_bound: return "gershgorin_bound";
  }
  return "?";
}

namespace {

// lambda_max with the failures of every method collected in `trail` (for lambda_max_sym's error).
EigenEstimate lambda_max_impl(const SpMat& A, int dense_limit, std::vector<std::string>& trail) {
  const Eigen::Index n = A.rows();
  if (n == 0) return {0, 0, EigenMethod::trivial};
  if (n <= dense_limit || n < 3) return {dense_extreme(A, false), 0, EigenMethod::dense};
  const Bounds b = bounds_of(A);
  if (b.radius == 0) return {0, 0, EigenMethod::trivial};
  std::string why;
  if (auto got = detail::lanczos_top(A, start_vector(n, 2468).normalized(), b.radius, kMaxTol, why)) {
    if (auto r = verify(A, b, got->theta, got->x, false, why, kMaxResidualTol)) {
      return {got->theta, *r, EigenMethod::lanczos_unrestarted};
    }
  }
  trail.push_back("unrestarted Lanczos: " + why);
  {
    Spectra::SparseSymMatProd<double> op(A);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, 1, krylov_size(n));
    if (auto got = run_spectra(eigs, Spectra::SortRule::LargestAlge, 2000, kMaxTol, nullptr, why)) {
      if (auto r = verify(A, b, got->first, got->second, false, why, kMaxResidualTol)) {
        return {got->first, *r, EigenMethod::lanczos};
      }
    }
    trail.push_back("Spectra (ncv " + std::to_string(krylov_size(n)) + "): " + why);
  }
  {
    Spectra::SparseSymMatProd<double> op(A);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, 1, wide_krylov_size(n));
    const Eigen::VectorXd v0 = start_vector(n, 12345);
    if (auto got = run_spectra(eigs, Spectra::SortRule::LargestAlge, 10000, kWideTol, &v0, why)) {
      if (auto r = verify(A, b, got->first, got->second, false, why)) {
        return {got->first, *r, EigenMethod::lanczos_wide};
      }
    }
    trail.push_back("Spectra (ncv " + std::to_string(wide_krylov_size(n)) + "): " + why);
  }
  if (auto got = power_max(A, b, why)) return *got;
  trail.push_back("power iteration: " + why);
  if (n <= kDenseFallbackLimit) {
    try {
      return {dense_extreme(A, false), 0, EigenMethod::dense_fallback};
    } catch (const std::exception& e) {
      trail.push_back(e.what());
    }
  }
  // Every eigensolver failed: Gershgorin's upper bound, marked as a bound (never an eigenvalue).
  return {b.hi, std::numeric_limits<double>::infinity(), EigenMethod::gershgorin_bound};
}

}  // namespace

EigenEstimate lambda_max_psd_verified(const SpMat& A, int dense_limit) {
  std::vector<std::string> trail;
  return lambda_max_impl(A, dense_limit, trail);
}

double lambda_max_sym(const SpMat& A, int dense_limit) {
  std::vector<std::string> trail;
  const EigenEstimate e = lambda_max_impl(A, dense_limit, trail);
  if (e.is_bound()) {
    trail.push_back("only Gershgorin's upper bound " + std::to_string(e.value) + " is known");
    fail("lambda_max", A.rows(), trail);
  }
  return e.value;
}

EigenEstimate lambda_min_psd_verified(const SpMat& A, int dense_limit) {
  const Eigen::Index n = A.rows();
  if (n == 0) return {0, 0, EigenMethod::trivial};
  if (n <= dense_limit || n < 3) return {dense_extreme(A, true), 0, EigenMethod::dense};
  const Bounds b = bounds_of(A);
  if (b.radius == 0) return {0, 0, EigenMethod::trivial};
  std::vector<std::string> trail;
  std::string why;
  // Shift-invert just below 0: A - sigma I is positive definite even when A is singular, and the
  // eigenvalue nearest sigma is lambda_min because A >= 0. Scale from Gershgorin's bound
  // (>= lambda_max): no second eigensolve.
  const double sigma = -1e-3 * b.radius;
  // The simplicial LDL^T pays on sparse rows (a lattice's 12-30 per row); on dense ones (complete
  // graphs) the supernodal SparseLU below is the faster factorisation.
  const bool sparse_rows = static_cast<double>(A.nonZeros()) <= 64.0 * static_cast<double>(n);
  // The LDL^T path shifts by -1e-8 radius instead: shift-invert separates lambda_1 < lambda_2 by
  // the ratio (lambda_2 - sigma) / (lambda_1 - sigma), and a large team's lambda_min is tiny
  // (5.4e-5 at 10 000 robots, radius ~12), so sigma = -1e-3 radius left a ratio of ~1.001 and
  // Spectra's restarts grew with the team (57 s at 100 000 robots on a loaded VM; 4-6 s with
  // this shift). With -1e-8 radius the ratio is ~ lambda_2 / lambda_1. A - sigma I stays
  // positive definite for a singular A (its smallest eigenvalue 1e-8 radius, far above the
  // rounding of A's entries, ~1e-16 radius), and the answer is verified on A itself as before.
  const double ldlt_sigma = -1e-8 * b.radius;
  // Above three coordinates of 10 000 robots, CHOLMOD's factorisation and 10 Lanczos vectors
  // instead of 20: on the 100 000-robot lattice Spectra converges in one pass either way (the
  // shift-inverted spectrum is well separated), so 11 solves instead of 21; 2.15 s instead of
  // 3.1 s of CPU. The value moves in the last digits (4.2618635466725233e-06 against
  // ...6455995e-06 there) and is verified like every other.
  if (sparse_rows && n > kCholmodRows) {
    try {
      LdltShiftSolve<CholmodLdlt> op(A, "CHOLMOD LDL^T");
      configure(op.factor().cholmod());
      Spectra::SymEigsShiftSolver<LdltShiftSolve<CholmodLdlt>> eigs(op, 1, kCholmodKrylov, ldlt_sigma);
      if (auto got = run_spectra(eigs, Spectra::SortRule::LargestMagn, 2000, 1e-12, nullptr, why)) {
        if (auto r = verify(A, b, got->first, got->second, true, why)) {
          return {got->first, *r, EigenMethod::lanczos};
        }
      }
    } catch (const std::exception& e) {
      why = std::string("threw: ") + e.what();
    }
    trail.push_back("Spectra shift-invert, CHOLMOD LDL^T (ncv " + std::to_string(kCholmodKrylov) + "): " + why);
  }
  if (sparse_rows) {
    try {
      LdltShiftSolve<EigenLdlt> op(A, "SimplicialLDLT");
      Spectra::SymEigsShiftSolver<LdltShiftSolve<EigenLdlt>> eigs(op, 1, krylov_size(n), ldlt_sigma);
      if (auto got = run_spectra(eigs, Spectra::SortRule::LargestMagn, 2000, 1e-12, nullptr, why)) {
        if (auto r = verify(A, b, got->first, got->second, true, why)) {
          return {got->first, *r, EigenMethod::lanczos};
        }
      }
    } catch (const std::exception& e) {
      why = std::string("threw: ") + e.what();
    }
    trail.push_back("Spectra shift-invert, LDL^T (ncv " + std::to_string(krylov_size(n)) + "): " + why);
  }
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int ncv = attempt == 0 ? krylov_size(n) : wide_krylov_size(n);
    try {
      Spectra::SparseSymShiftSolve<double> op(A);
      Spectra::SymEigsShiftSolver<Spectra::SparseSymShiftSolve<double>> eigs(op, 1, ncv, sigma);
      const Eigen::VectorXd v0 = start_vector(n, 54321);
      if (auto got = run_spectra(eigs, Spectra::SortRule::LargestMagn, attempt == 0 ? 2000 : 10000,
                                 attempt == 0 ? 1e-12 : kWideTol, attempt == 0 ? nullptr : &v0,
                                 why)) {
        if (auto r = verify(A, b, got->first, got->second, true, why)) {
          return {got->first, *r, attempt == 0 ? EigenMethod::lanczos : EigenMethod::lanczos_wide};
        }
      }
    } catch (const std::exception& e) {
      why = std::string("threw: ") + e.what();
    }
    trail.push_back("Spectra shift-invert (ncv " + std::to_string(ncv) + "): " + why);
  }
  {
    // Plain Lanczos for the smallest algebraic eigenvalue (slow for clustered small eigenvalues,
    // but needs no factorisation).
    Spectra::SparseSymMatProd<double> op(A);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, 1, wide_krylov_size(n));
    const Eigen::VectorXd v0 = start_vector(n, 999);
    if (auto got = run_spectra(eigs, Spectra::SortRule::SmallestAlge, 20000, kWideTol, &v0, why)) {
      if (auto r = verify(A, b, got->first, got->second, true, why)) {
        return {got->first, *r, EigenMethod::lanczos_plain};
      }
    }
    trail.push_back("Spectra smallest algebraic (ncv " + std::to_string(wide_krylov_size(n)) +
                    "): " + why);
  }
  if (n <= kDenseFallbackLimit) {
    try {
      return {dense_extreme(A, true), 0, EigenMethod::dense_fallback};
    } catch (const std::exception& e) {
      trail.push_back(e.what());
    }
  } else {
    trail.push_back("too large for the dense fallback (> " + std::to_string(kDenseFallbackLimit) + ")");
  }
  fail("lambda_min", n, trail);
}

double lambda_min_psd(const SpMat& A, int dense_limit) {
  return lambda_min_psd_verified(A, dense_limit).value;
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

SpMat follower_block(const Formation& f, const std::vector<std::pair<int, int>>& edges) {
  const int d = f.d;
  const int nf = static_cast<int>(f.followers.size());
  std::vector<Eigen::Triplet<double>> tri;
  tri.reserve(edges.size() * 4 * static_cast<std::size_t>(d * d));
  // Per edge, eq. (5): +P_g* on both diagonal blocks, -P_g* on the two off-diagonal ones; only
  // the follower rows and columns are kept. Contributions to an entry are summed in edge order.
  for (const auto& [i, j] : edges) {
    const auto g = Bearing::between(f.p_star_W[i], f.p_star_W[j]);
    if (!g) continue;
    const Mat3 P = g->projection();
    const int si = f.follower_slot[i], sj = f.follower_slot[j];
    if (si < 0 && sj < 0) continue;
    for (int r = 0; r < d; ++r) {
      for (int c = 0; c < d; ++c) {
        const double v = P(r, c);
        if (v == 0.0) continue;
        if (si >= 0) tri.emplace_back(si * d + r, si * d + c, v);
        if (sj >= 0) tri.emplace_back(sj * d + r, sj * d + c, v);
        if (si >= 0 && sj >= 0) {
          tri.emplace_back(si * d + r, sj * d + c, -v);
          tri.emplace_back(sj * d + r, si * d + c, -v);
        }
      }
    }
  }
  SpMat Bff(nf * d, nf * d);
  Bff.setFromTriplets(tri.begin(), tri.end());
  return Bff;
}

Eigen::SparseMatrix<double> graph_laplacian(const Formation& f) {
  std::vector<Eigen::Triplet<double>> lt;
  std::vector<double> degree(f.n, 0.0);
  for (const Edge& e : f.edges) {
    lt.emplace_back(e.i, e.j, -1.0);
    lt.emplace_back(e.j, e.i, -1.0);
    degree[e.i] += 1;
    degree[e.j] += 1;
  }
  for (int i = 0; i < f.n; ++i) lt.emplace_back(i, i, degree[i]);
  Eigen::SparseMatrix<double> L(f.n, f.n);
  L.setFromTriplets(lt.begin(), lt.end());
  return L;
}

FormationSpectrum formation_spectrum(const SpMat& B_ff, const SpMat& L, int dense_limit) {
  FormationSpectrum out;
  // The three solves, longest first (alone, at 10 000 robots: lambda_max(B_ff) 0.17 s,
  // lambda_min(B_ff) 0.08 s, lambda_max(L) 0.06 s): on the sparse path two workers (this thread
  // and one more) each take the next unstarted solve, so neither idles while one is left. Each
  // solve is single-threaded and deterministic: the results do not depend on which thread ran
  // it. Dense sizes run here in turn.
  const auto solve = [&](int k) {
    if (k == 0) out.bff_max = lambda_max_psd_verified(B_ff, dense_limit);
    if (k == 1) out.bff_min = lambda_min_psd_verified(B_ff, dense_limit);
    if (k == 2) out.l_max = lambda_max_psd_verified(L, dense_limit);
  };
  const bool concurrent = B_ff.rows() > dense_limit && B_ff.rows() >= 3;
  if (!concurrent) {
    for (int k = 0; k < 3; ++k) solve(k);
    return out;
  }
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int k = next++; k < 3; k = next++) solve(k);
  };
  auto other = std::async(std::launch::async, worker);
  std::exception_ptr error;
  try {
    worker();
  } catch (...) {
    error = std::current_exception();
  }
  other.get();  // rethrows the other thread's exception, if any
  if (error) std::rethrow_exception(error);
  return out;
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
  f.B = bearing_laplacian(f);

  // Follower block B_ff, eq. (6), in the order of `followers`: B's follower rows and columns.
  f.B_ff = follower_part(f.B, f);

  // Lemma 1. B depends on bearings only, so it is invariant to the formation's scale; the
  // singularity threshold is relative to ||B_ff|| (= lambda_max), i.e. to the graph's degree.
  Uniqueness& u = f.uniqueness;
  const SpMat L = graph_laplacian(f);
  const FormationSpectrum spec = formation_spectrum(f.B_ff, L, opt.dense_limit);
  u.lambda_max_Bff = spec.bff_max.value;
  u.lambda_max_method = spec.bff_max.method;
  // ||H_bar|| = ||H||: sqrt of the largest eigenvalue of the graph Laplacian L = H^T H.
  f.H_norm = std::sqrt(std::max(0.0, spec.l_max.value));
  f.H_norm_method = spec.l_max.method;
  u.lambda_min_Bff = spec.bff_min.value;
  u.lambda_min_method = spec.bff_min.method;
  u.threshold = 1e-9 * std::max(u.lambda_max_Bff, 1.0);
  u.holds = u.lambda_min_Bff > u.threshold;

  // p~* = p* - 1 (x) centroid.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : f.p_star_W) centroid += p;
  centroid /= f.n;
  double pt2 = 0;
  for (const Vec3& p : f.p_star_W) pt2 += (p - centroid).squaredNorm();
  f.ptilde_norm = std::sqrt(pt2);

  // Closest pair of targets: sweep on x with the best distance as the pruning window. The pair
  // reported is the first in the sweep's order (ranks in `order`) at the minimum distance; the
  // binned search finds the same pair in linear time (the sweep visits a lattice's whole
  // columns: n^1.5) and the sweep remains for what it cannot bin.
  std::vector<int> order(f.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return f.p_star_W[a].x() < f.p_star_W[b].x(); });
  double best = std::numeric_limits<double>::infinity();
  const auto binned = closest_pair_binned(f.p_star_W, order);
  if (binned) {
    best = binned->first;
    f.min_target_pair = binned->second;
  }
  for (int a = 0; a < f.n && !binned; ++a) {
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
