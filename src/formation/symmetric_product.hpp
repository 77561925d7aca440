// y = A x for a symmetric sparse matrix stored once: the diagonal blocks and the blocks above
// them, each block's product added to its row and, transposed, to its column. Internal to the
// unrestarted Lanczos (lanczos.cpp) and its tests.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace bfsim::detail {

// A bitwise-symmetric A in blocks of D x D (D = 2 when A's rows pair up into mostly filled 2 x 2
// blocks, as the bearing Laplacian of a planar team does; else D = 1). Half the matrix is read
// per product, and the sums come out bit for bit as Eigen's row-major product: each row's terms
// are added in the order of their columns (the blocks left of the diagonal reach the row as the
// earlier block rows are swept, in order) and a zero of a block's fill adds +-0 to a finite sum.
class SymmetricProduct {
 public:
  // Empty (usable() false) when A is not square or not bitwise symmetric: A's column-major arrays
  // then differ from those of its row-major copy R, which the caller passes (it has it anyway).
  SymmetricProduct(const Eigen::SparseMatrix<double>& A,
                   const Eigen::SparseMatrix<double, Eigen::RowMajor>& R);
  bool usable() const { return block_ > 0; }
  int block() const { return block_; }

  // The sweep: for each block row i in order, t = (A x) of its D rows, then finish(i, t). The
  // scratch `acc` (n values, zero on entry) collects the terms of the rows still to come and is
  // zero again on return.
  template <class Finish>
  void sweep(const double* x, double* acc, Finish&& finish) const;

 private:
  int block_ = 0;
  Eigen::Index blocks_ = 0;       // block rows
  std::vector<int> outer_, col_;  // the blocks right of the diagonal, per block row
  std::vector<double> diag_;      // D x D per block row, column-major
  std::vector<double> upper_;     // D x D per block of col_, column-major
};

}  // namespace bfsim::detail

#include "formation/symmetric_product_impl.hpp"
