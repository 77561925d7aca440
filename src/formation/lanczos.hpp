// lambda_max of a large symmetric matrix by plain (unrestarted) Lanczos, with its Ritz vector for
// the caller's check of the residual. Internal to formation.cpp (and its tests).
#pragma once

#include <Eigen/SparseCore>
#include <optional>
#include <string>

namespace bfsim::detail {

struct LanczosTop {
  double theta = 0;   // the largest Ritz value: what lambda_max reports
  Eigen::VectorXd x;  // its Ritz vector V_j s (not normalised)
  int steps = 0;      // j, the Lanczos steps (matrix products) it took
};

// The recurrence from the unit vector v0 until the Ritz residual estimate is <= tol |theta|.
// x is rebuilt by a second run of the recurrence. `radius` (Gershgorin's, > 0) decides when the Krylov space is exhausted.
// Returns nullopt with `why` set when it does not converge.
std::optional<LanczosTop> lanczos_top(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& v0,
                                      double radius, double tol, std::string& why);

}  // namespace bfsim::detail
