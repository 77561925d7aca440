// The formation model of the paper, Sections II-III, built once from a Scenario and never
// changed during a run: graph, incidence matrix, desired bearings, bearing Laplacian and the
// sufficient conditions of Theorem 1.
#pragma once

#include <Eigen/SparseCore>
#include <optional>
#include <vector>

#include "bfsim/core/bearing.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// How an extreme eigenvalue was obtained. Every method but `gershgorin_bound` yields an eigenvalue
// verified by its residual; `gershgorin_bound` is only a safe upper bound on lambda_max, used when
// every solver failed, and must be reported as such.
enum class EigenMethod {
  trivial,           // zero matrix (Gershgorin radius 0): every eigenvalue is 0
  dense,             // dense SelfAdjointEigenSolver (size <= dense_limit, or as a fallback)
  lanczos,           // Spectra, default Krylov size
  lanczos_wide,      // Spectra again: wider Krylov space, more restarts, another start vector
  lanczos_plain,     // lambda_min only: Spectra on A itself (no shift-invert), smallest algebraic
  lanczos_unrestarted,  // lambda_max only: plain Lanczos, no restarts (the first sparse method)
  power,             // lambda_max only: power iteration with Rayleigh quotient
  dense_fallback,    // dense solver beyond dense_limit because every sparse method failed
  gershgorin_bound,  // lambda_max only: an upper bound, NOT an eigenvalue
};
const char* to_string(EigenMethod m);

struct EigenEstimate {
  double value = 0;
  // ||A v - value v|| for the unit vector v returned with it (0 for dense / trivial): some
  // eigenvalue of A lies within `residual` of `value`.
  double residual = 0;
  EigenMethod method = EigenMethod::dense;
  bool is_bound() const { return method == EigenMethod::gershgorin_bound; }
};

struct Neighbor {
  int j = 0;     // neighbour's robot index
  int edge = 0;  // oriented edge k with e_k = p_head - p_tail
};

// Assumption 1 / Lemma 1: p* is unique iff B_ff is non-singular.
struct Uniqueness {
  bool holds = false;
  double lambda_min_Bff = 0;  // smallest eigenvalue of B_ff (B_ff >= 0)
  double lambda_max_Bff = 0;
  EigenMethod lambda_min_method = EigenMethod::dense;
  EigenMethod lambda_max_method = EigenMethod::dense;  // gershgorin_bound: lambda_max_Bff is a bound
  double threshold = 0;       // lambda_min <= threshold counts as singular (relative to lambda_max)
};

// Condition (13): ||delta(0)|| <= (min_ij ||p*_i - p*_j|| - gamma) / sqrt(n), gamma in (0, min sep).
struct Condition13 {
  bool holds = false;
  double delta0 = 0;                 // [m] ||p(0) - p*||
  double bound = 0;                  // [m] right-hand side for the scenario's gamma
  double gamma = 0;                  // [m]
  std::optional<double> gamma_max;   // [m] largest gamma for which (13) holds, if any
};

// Condition (14): b h lambda_min(B_ff) > 2 ||H_bar|| (||delta(0)|| + ||p~*||).
struct Condition14 {
  bool holds = false;
  double lhs = 0;
  double rhs = 0;
};

struct Formation {
  int n = 0;  // robots
  int d = 0;  // dimension
  int m = 0;  // undirected edges
  std::vector<int> leaders, followers;  // robot indices
  std::vector<int> follower_slot;       // robot index -> position in `followers`, or -1
  std::vector<Edge> edges;              // oriented edge k: tail i -> head j
  std::vector<std::vector<Neighbor>> neighbors;  // N_i for every robot, in edge order

  std::vector<Vec3> p_star_W;  // [m] targets
  std::vector<Vec3> p0_W;      // [m] starts
  std::vector<Bearing> g_star;  // desired bearing of oriented edge k, g*_k = g*_ij

  Eigen::SparseMatrix<double> B;     // bearing Laplacian, dn x dn, eq. (5)
  Eigen::SparseMatrix<double> B_ff;  // follower block, d n_f x d n_f, eq. (6)

  double H_norm = 0;       // ||H_bar|| = ||H|| (spectral), = sqrt(lambda_max(H^T H))
  // gershgorin_bound: H_norm is an upper bound only (conservative for (14), a_bar, b_bar).
  EigenMethod H_norm_method = EigenMethod::dense;
  double ptilde_norm = 0;  // [m] ||p* - 1 (x) centroid||
  double min_target_separation = 0;  // [m] min over pairs ||p*_i - p*_j||
  std::pair<int, int> min_target_pair{0, 0};

  Uniqueness uniqueness;
  Condition13 condition13;
  Condition14 condition14;
  // Rates of the Lyapunov inequality (20): V_dot <= -a_bar V - b_bar (mu_dot/mu) V.
  double a_bar = 0, b_bar = 0;

  // Desired bearing from robot i to neighbour nb.j, oriented for i.
  Bearing g_star_from(int i, const Neighbor& nb) const {
    return edges[nb.edge].i == i ? g_star[nb.edge] : g_star[nb.edge].reversed();
  }
};

struct FormationOptions {
  // Dense eigen-solvers up to this matrix size; sparse (Spectra) beyond it.
  int dense_limit = 400;
};

// B_ff of eq. (6) for the graph with these undirected edges (robot index pairs, orientation
// irrelevant): the follower block of that graph's bearing Laplacian at the targets p*, rows and
// columns in the order of f.followers (d per follower). Edges between two leaders add nothing;
// an edge whose targets coincide is skipped. The one assembly of B_ff: the camera's sensed graph
// and the check diagnostics use it, and build_formation takes the same entries, bit for bit, out
// of the B it has built anyway (tests/formation/test_formation.cpp compares the two).
// The graph Laplacian L = H^T H of f's graph (n x n; ||H|| = sqrt(lambda_max(L))).
Eigen::SparseMatrix<double> graph_laplacian(const Formation& f);

Eigen::SparseMatrix<double> follower_block(const Formation& f,
                                           const std::vector<std::pair<int, int>>& edges);

// Throws InputError when two targets coincide (a desired bearing would be undefined).
Formation build_formation(const Scenario& sc, const FormationOptions& opt = {});

// Smallest / largest eigenvalue of a symmetric PSD sparse matrix (both triangles stored): dense
// up to dense_limit, Spectra beyond. Every sparse result is verified (Spectra's status, the
// residual ||A v - lambda v|| <= 1e-10 * max|a_ii|, Gershgorin's bounds); on failure the next
// method is tried (see EigenMethod). Throws std::runtime_error naming what failed when no method
// yields a verified eigenvalue; the _verified lambda_max instead returns Gershgorin's upper bound
// marked `gershgorin_bound`.
EigenEstimate lambda_min_psd_verified(const Eigen::SparseMatrix<double>& A, int dense_limit);
EigenEstimate lambda_max_psd_verified(const Eigen::SparseMatrix<double>& A, int dense_limit);
double lambda_min_psd(const Eigen::SparseMatrix<double>& A, int dense_limit);
double lambda_max_sym(const Eigen::SparseMatrix<double>& A, int dense_limit);  // throws on bound

// The eigen-checks of build_formation: lambda_min(B_ff), lambda_max(B_ff) and lambda_max(L) for
// the graph Laplacian L, as lambda_*_psd_verified give them; beyond dense_limit on two threads.
struct FormationSpectrum {
  EigenEstimate bff_min, bff_max, l_max;
};
FormationSpectrum formation_spectrum(const Eigen::SparseMatrix<double>& B_ff,
                                     const Eigen::SparseMatrix<double>& L, int dense_limit);

// Condition (13) for a given gamma (used for the scenario's gamma and by tools).
Condition13 condition13_for(const Formation& f, double gamma);

}  // namespace bfsim
