// Why Assumption 1 fails and how to fix it: the null space of B_ff (the motions of the followers
// that keep every desired bearing, so the targets are not unique, Lemma 1) and a few edges, found
// greedily, that remove it. Used by `bfsim check`.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "bfsim/formation/formation.hpp"

namespace bfsim {

// One follower's part of a unit null vector v of B_ff.
struct FreeMotion {
  int robot = 0;                    // robot index
  Vec3 direction = Vec3::Zero();    // unit: the follower's free direction in this mode (z = 0, d = 2)
  double share = 0;                 // ||v_i||; the squares sum to 1 over the followers
};

// One vector of an orthonormal basis of null(B_ff).
struct NullMode {
  double eigenvalue = 0;            // its Rayleigh quotient (<= the threshold)
  double residual = 0;              // ||B_ff v - eigenvalue v||
  int moves_total = 0;              // followers with share > DiagnoseOptions::move_share
  std::vector<FreeMotion> moves;    // the largest shares first, at most max_moves_listed
};

struct EdgeSuggestion {
  int i = 0, j = 0;                 // robot indices; i is a follower the null space moves
  double length = 0;                // [m] ||p*_i - p*_j||
  int nullity_after = 0;            // null-space dimension left, from the basis (eq. (6) + this edge)
  double lambda_min_after = 0;      // lambda_min(B_ff) with this and the earlier suggestions, by an
                                    // eigensolve (clamped at 0): the verification
};

struct Diagnosis {
  int nullity = 0;                  // dimension of null(B_ff) found
  bool truncated = false;           // more than max_modes: only max_modes are reported
  std::vector<NullMode> modes;      // orthonormal basis, rotated to be as local as possible
  std::vector<int> free_followers;  // robots some mode moves, ascending (at most max_free_listed)
  int free_followers_total = 0;
  double candidate_range = 0;       // [m] candidate edges join a free follower to robots this near
  std::vector<EdgeSuggestion> suggestions;
  bool fixed = false;               // with every suggestion added, lambda_min(B_ff) > threshold
  double threshold = 0;             // the singularity threshold (Uniqueness::threshold)
};

struct DiagnoseOptions {
  int max_modes = 16;          // basis vectors computed (block size of the sparse solver - 4)
  int max_suggestions = 24;    // greedy steps (one edge each)
  int max_free_followers = 64; // candidate edges start from the followers with the largest share
  int nearest = 8;             // per free follower: its nearest non-neighbours within range
  double range_factor = 1.5;   // range = range_factor * the longest edge at the targets
  double move_share = 1e-6;    // a follower "moves" when its share of a unit null vector exceeds this
  int max_moves_listed = 100;  // per mode
  int max_free_listed = 1000;
  int dense_limit = 400;       // dense eigendecomposition up to this size; sparse beyond
};

// Diagnoses f.B_ff (meaningful when Assumption 1 fails; with it holding, nullity is 0 and nothing
// is suggested). Sparse beyond dense_limit: one sparse LDL^T factorisation of B_ff + s I and a
// block inverse iteration of max_modes + 4 vectors per greedy step; memory O(nnz + n max_modes).
Diagnosis diagnose_uniqueness(const Formation& f, const DiagnoseOptions& opt = {});

// An orthonormal basis (columns) of the eigenvectors of the PSD matrix A with eigenvalue <=
// threshold, at most max_modes of them; `truncated` when there are more. Dense up to dense_limit.
struct NullSpace {
  Eigen::MatrixXd V;
  std::vector<double> eigenvalues, residuals;
  bool truncated = false;
};
NullSpace null_space_psd(const Eigen::SparseMatrix<double>& A, double threshold, int max_modes,
                         int dense_limit);

}  // namespace bfsim
