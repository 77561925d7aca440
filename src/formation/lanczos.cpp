// Unrestarted Lanczos for lambda_max (see lanczos.hpp).
#include "formation/lanczos.hpp"
#include "formation/symmetric_product.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

namespace bfsim::detail {

namespace {

// lambda_max (and its eigenvector) of the symmetric tridiagonal T_j = tridiag(beta, alpha, beta)
// of the first j Lanczos steps. The value by bisection on Sturm counts (O(j) per halving, to a
// few ulps), the vector by inverse iteration with the shift just above it: T - sigma I is then
// negative definite and the pivots of its LDL^T, without pivoting, all negative (stable).
double tridiagonal_top(const std::vector<double>& alpha, const std::vector<double>& beta, int j,
                       Eigen::VectorXd& s) {
  double lo = alpha[0], hi = alpha[0];
  for (int i = 0; i < j; ++i) {
    const double r = (i > 0 ? std::abs(beta[i - 1]) : 0.0) + (i + 1 < j ? std::abs(beta[i]) : 0.0);
    lo = std::min(lo, alpha[i] - r);
    hi = std::max(hi, alpha[i] + r);
  }
  // Number of eigenvalues of T_j below x (Sturm: the negative pivots of T - x I).
  auto below = [&](double x) {
    int count = 0;
    double q = 1;
    for (int i = 0; i < j; ++i) {
      const double b2 = i > 0 ? beta[i - 1] * beta[i - 1] : 0.0;
      q = alpha[i] - x - (i > 0 ? b2 / q : 0.0);
      if (q == 0) q = -std::numeric_limits<double>::epsilon() * (std::abs(x) + 1e-300);
      if (q < 0) ++count;
    }
    return count;
  };
  // The top eigenvalue: the smallest x with j eigenvalues below it.
  for (int it = 0; it < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(lo), std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (below(mid) == j ? hi : lo) = mid;
  }
  const double theta = hi;
  const double sigma = theta + 1e-13 * std::max({std::abs(theta), hi - lo, 1e-300});
  s = Eigen::VectorXd::Ones(j);
  Eigen::VectorXd piv(j), x(j);
  for (int pass = 0; pass < 3; ++pass) {
    piv[0] = alpha[0] - sigma;
    x[0] = s[0];
    for (int i = 1; i < j; ++i) {
      const double m = beta[i - 1] / piv[i - 1];
      piv[i] = alpha[i] - sigma - m * beta[i - 1];
      x[i] = s[i] - m * x[i - 1];
    }
    x[j - 1] /= piv[j - 1];
    for (int i = j - 2; i >= 0; --i) x[i] = (x[i] - beta[i] * x[i + 1]) / piv[i];
    const double nx = x.norm();
    if (!(nx > 0) || !std::isfinite(nx)) break;
    s = x / nx;
  }
  return theta;
}


// The products of A: by the symmetric half (SymmetricProduct) when A is bitwise symmetric, else
// by a row-major copy (each row a gather and a dot product). Both give Eigen's row-major sums.
class Products {
 public:
  explicit Products(const Eigen::SparseMatrix<double>& A) : R_(A), S_(A, R_), acc_(Eigen::VectorXd::Zero(A.rows())) {
    if (S_.usable()) R_ = {};  // not needed: half the memory
  }

  // w = A v.
  void product(const Eigen::VectorXd& v, Eigen::VectorXd& w) {
    if (!S_.usable()) {
      w.noalias() = R_ * v;
      return;
    }
    const int D = S_.block();
    double* out = w.data();
    S_.sweep(v.data(), acc_.data(), [&](Eigen::Index i, const double* t) {
      for (int r = 0; r < D; ++r) out[i * D + r] = t[r];
    });
  }

  // One step of the recurrence fused into the rows of the product: next = ((A v - a v) - b prev)
  // / beta, row by row (the same operations, in the same order, as the separate vector operations
  // of the first pass, so the same vectors), written over prev; x += s next.
  void rebuild_step(const Eigen::VectorXd& v, Eigen::VectorXd& prev, double a, double b, double beta,
                    double s, Eigen::VectorXd& x) {
    const double* vv = v.data();
    double* pv = prev.data();
    double* xv = x.data();
    const auto row = [&](Eigen::Index r, double t) {
      const double next = ((t - a * vv[r]) - b * pv[r]) / beta;
      pv[r] = next;
      xv[r] += s * next;
    };
    if (S_.usable()) {
      const int D = S_.block();
      S_.sweep(vv, acc_.data(), [&](Eigen::Index i, const double* t) {
        for (int r = 0; r < D; ++r) row(i * D + r, t[r]);
      });
      return;
    }
    const int* outer = R_.outerIndexPtr();
    const int* inner = R_.innerIndexPtr();
    const double* value = R_.valuePtr();
    for (Eigen::Index r = 0; r < R_.rows(); ++r) {
      double t = 0;
      for (int k = outer[r]; k < outer[r + 1]; ++k) t += value[k] * vv[inner[k]];
      row(r, t);
    }
  }

 private:
  Eigen::SparseMatrix<double, Eigen::RowMajor> R_;
  SymmetricProduct S_;
  Eigen::VectorXd acc_;  // the symmetric sweep's scratch
};

}  // namespace

// The three-term recurrence from v0, the largest eigenvalue of the tridiagonal T_j every 8 steps
// and the residual estimate beta_j |s_j| of its Ritz pair; stops once that estimate is <= tol
// |theta| (Spectra's criterion). Unlike Spectra's restarted Lanczos (ncv 20), the Krylov space
// keeps growing: on a lattice, whose top spectrum is clustered, the 10 000-robot B_ff needs ~680
// products either way, but a step costs one product and a few vector operations instead of the
// restarts' n ncv^2 work (and restarts that grow with the team: 42 s at 100 000 robots).
// No reorthogonalisation: it stops at a residual of ~1e-7 |theta|, where the loss of
// orthogonality against the converging Ritz vector is ~ eps ||A|| / residual ~ 1e-9 (Paige), so
// no ghost copy has formed. The caller's `verify` recomputes the true residual ||A x - theta x||
// of the Ritz vector x = V_j s: the accepted bound is that an eigenvalue lies within it of theta,
// and theta, a Rayleigh quotient, is <= lambda_max (it need not be the top of a tight cluster: at
// 100 000 robots two start vectors gave values 1.6e-9 relative apart). On the generated lattices
// the steps grow with the team as the top gap shrinks: B_ff 680 at 10 000 robots, 1 264 at
// 100 000.
//
// The products read only the symmetric half of A (Products, SymmetricProduct), with the sums of
// Eigen's row-major product: 0.49 ms against 1.0 ms per product of the 100 000-robot B_ff.
//
// x needs every column of V_j, but s is known only at the end: x comes from a second run of the
// recurrence, each step one pass over the rows (the product fused with the recurrence and the
// sum into x), 13 % faster than the first run's separate vector operations at 100 000 robots.
// Keeping V_j instead was slower: in double (109 MB at 10 000 robots) and even as float (54 MB,
// which moves the residual by only ~||A|| 6e-8): 0.21 s against 0.15 s for pass and rebuild
// at 10 000 robots, the page faults of fresh memory cost more than the products they save
// (~10 us each on this VM); at 100 000 robots V_j would be 1 GB even as float.
std::optional<LanczosTop> lanczos_top(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& v0,
                                      double radius, double tol, std::string& why) {
  const Eigen::Index n = A.rows();
  const double nnz = static_cast<double>(A.nonZeros() + n);
  // Steps: at most n (the Krylov space is then all of R^n) and ~2e10 multiply-adds.
  const int max_steps = static_cast<int>(std::min<double>(static_cast<double>(n), std::max(200.0, 2e10 / nnz)));
  Products products(A);
  std::vector<double> alpha, beta;
  Eigen::VectorXd v_prev = Eigen::VectorXd::Zero(n), v = v0, w(n), s;
  double theta = 0, est = 0;
  bool converged = false;
  int j = 0;
  for (j = 1; j <= max_steps; ++j) {
    products.product(v, w);
    const double a = v.dot(w);
    if (j > 1) {
      w = (w - a * v) - beta.back() * v_prev;  // one pass, each entry rounded as in two
    } else {
      w -= a * v;
    }
    alpha.push_back(a);
    const double b = w.norm();
    if (!std::isfinite(b)) break;
    // An invariant subspace (b ~ 0): T_j's eigenvalues are eigenvalues of A.
    const bool exhausted = b <= 1e-13 * radius || j == n;
    if (j % 8 == 0 || exhausted || j == max_steps) {
      theta = tridiagonal_top(alpha, beta, j, s);
      est = b * std::abs(s[j - 1]);
      if (est <= tol * std::abs(theta) || exhausted) {
        converged = true;
        break;
      }
    }
    beta.push_back(b);
    v_prev.swap(v);
    v = w / b;
  }
  if (!converged) {
    std::ostringstream o;
    o << "no convergence in " << std::min(j, max_steps) << " steps (residual estimate " << est << ")";
    why = o.str();
    return std::nullopt;
  }
  LanczosTop out;
  out.theta = theta;
  out.steps = j;
  // x = sum_i s_i v_i by the recurrence again from v0 (the same operations, so the same vectors).
  Eigen::VectorXd& x = out.x;
  v_prev.setZero();
  v = v0;
  x = s[0] * v;
  for (int i = 1; i < j; ++i) {
    // v_{i+1} from v_i and v_{i-1}: alpha_i = alpha[i-1], beta_{i-1} = beta[i-2], beta_i = beta[i-1].
    products.rebuild_step(v, v_prev, alpha[i - 1], i > 1 ? beta[i - 2] : 0.0, beta[i - 1], s[i], x);
    v_prev.swap(v);
  }
  return out;
}

}  // namespace bfsim::detail
