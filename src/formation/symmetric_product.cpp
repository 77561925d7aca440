// The symmetric product's storage (symmetric_product.hpp).
#include "formation/symmetric_product.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace bfsim::detail {

namespace {

// A symmetric A's column j is its row j: the column-major arrays equal the row-major copy's.
bool bitwise_symmetric(const Eigen::SparseMatrix<double>& A,
                       const Eigen::SparseMatrix<double, Eigen::RowMajor>& R) {
  if (A.rows() != A.cols() || !A.isCompressed() || !R.isCompressed() || R.rows() != A.rows() ||
      R.nonZeros() != A.nonZeros()) {
    return false;
  }
  const auto n = static_cast<std::size_t>(A.rows());
  const auto nnz = static_cast<std::size_t>(A.nonZeros());
  return std::memcmp(A.outerIndexPtr(), R.outerIndexPtr(), (n + 1) * sizeof(int)) == 0 &&
         std::memcmp(A.innerIndexPtr(), R.innerIndexPtr(), nnz * sizeof(int)) == 0 &&
         std::memcmp(A.valuePtr(), R.valuePtr(), nnz * sizeof(double)) == 0;
}

// Non-zeros per stored value when R is cut into 2 x 2 blocks (1 when every block is full).
double fill_of_pairs(const Eigen::SparseMatrix<double, Eigen::RowMajor>& R) {
  const int* outer = R.outerIndexPtr();
  const int* inner = R.innerIndexPtr();
  long blocks = 0;
  for (Eigen::Index i = 0; 2 * i < R.rows(); ++i) {
    // The two rows' block columns, merged (each row's columns ascend).
    int a = outer[2 * i], b = outer[2 * i + 1];
    const int a_end = outer[2 * i + 1], b_end = outer[2 * i + 2];
    int last = -1;
    while (a < a_end || b < b_end) {
      const int ca = a < a_end ? inner[a] / 2 : std::numeric_limits<int>::max();
      const int cb = b < b_end ? inner[b] / 2 : std::numeric_limits<int>::max();
      const int c = std::min(ca, cb);
      if (c == ca) ++a; else ++b;
      if (c != last) ++blocks;
      last = c;
    }
  }
  return blocks == 0 ? 0.0 : static_cast<double>(R.nonZeros()) / (4.0 * static_cast<double>(blocks));
}

}  // namespace

SymmetricProduct::SymmetricProduct(const Eigen::SparseMatrix<double>& A,
                                   const Eigen::SparseMatrix<double, Eigen::RowMajor>& R) {
  if (!bitwise_symmetric(A, R)) return;
  // 2 x 2 blocks when they are mostly full (a planar bearing Laplacian's are 0.79 full: an edge
  // along an axis has one entry): their products pair up in SSE2 and one index serves four values.
  const int D = A.rows() % 2 == 0 && A.rows() > 0 && fill_of_pairs(R) >= 0.7 ? 2 : 1;
  const int* outer = R.outerIndexPtr();
  const int* inner = R.innerIndexPtr();
  const double* value = R.valuePtr();
  blocks_ = A.rows() / D;
  diag_.assign(static_cast<std::size_t>(blocks_) * D * D, 0.0);
  outer_.reserve(static_cast<std::size_t>(blocks_) + 1);
  outer_.push_back(0);
  // Slot of block column c in the current block row's run of upper_ (-1: none yet).
  std::vector<int> slot(static_cast<std::size_t>(blocks_), -1);
  for (Eigen::Index i = 0; i < blocks_; ++i) {
    const int first = static_cast<int>(col_.size());
    for (int r = 0; r < D; ++r) {
      for (int k = outer[i * D + r]; k < outer[i * D + r + 1]; ++k) {
        const int c = inner[k] / D;
        if (c <= i || slot[c] >= first) continue;
        slot[c] = static_cast<int>(col_.size());
        col_.push_back(c);
      }
    }
    // Row i * D + r's columns ascend, but the block columns of D rows come merged: sort the run.
    std::sort(col_.begin() + first, col_.end());
    for (int k = first; k < static_cast<int>(col_.size()); ++k) slot[col_[k]] = k;
    upper_.resize(col_.size() * D * D, 0.0);
    for (int r = 0; r < D; ++r) {
      for (int k = outer[i * D + r]; k < outer[i * D + r + 1]; ++k) {
        const int c = inner[k] / D, within = inner[k] % D;
        if (c == i) {
          diag_[static_cast<std::size_t>(i) * D * D + within * D + r] = value[k];
        } else if (c > i) {
          upper_[static_cast<std::size_t>(slot[c]) * D * D + within * D + r] = value[k];
        }
      }
    }
    outer_.push_back(static_cast<int>(col_.size()));
  }
  block_ = D;
}

}  // namespace bfsim::detail
