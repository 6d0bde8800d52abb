// Sparse Cholesky factorisation (A = P^T L L^T P) of a symmetric positive definite matrix made
// of 6x6 blocks: a pose graph's Gauss-Newton system, one block row and column per free node.
// Working on blocks instead of scalars (Eigen's SimplicialLDLT) leaves the same arithmetic
// but does it in dense 6x6 kernels, with the ordering (AMD on the block graph), the
// elimination tree and the factor's pattern computed over n nodes instead of 6 n unknowns.
//
// Use: analyze() once per pattern (the lower-triangle blocks, diagonal included), then
// factorize() with the blocks' values in the same order (as often as the values change), then
// solve().
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

namespace acslam {

class BlockCholesky {
 public:
  using Block = Eigen::Matrix<double, 6, 6>;
  using Blocks = std::vector<Block, Eigen::aligned_allocator<Block>>;

  // n block rows / columns; blocks: (row, column) with row >= column, every diagonal block
  // (k, k) among them, no duplicates. The values given to factorize() follow this order.
  void analyze(int n, const std::vector<std::pair<int, int>>& blocks);
  // Factorises A + lambda * diag(1 + A_ii) (Levenberg-Marquardt damping of every diagonal entry;
  // lambda = 0: A itself). values[k] is block k of analyze()'s list (row >= column: the lower
  // triangle's block, the upper one is its transpose; a diagonal block is read whole and
  // must be symmetric). False when the matrix is not positive definite.
  bool factorize(const Blocks& values, double lambda = 0.0);
  // x with A x = b (b of size 6 n), after a successful factorize().
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  int size() const { return n_; }
  // blocks of L, diagonal included (the fill the ordering left)
  std::size_t factorBlocks() const { return rows_.size(); }

 private:
  struct Source {
    int row;      // permuted block row (>= the column it is listed under)
    int block;    // index into analyze()'s list
    bool transposed;
  };
  int n_ = 0;
  std::vector<int> new_of_old_, old_of_new_;
  // A's blocks per permuted column
  std::vector<int> a_start_;
  std::vector<Source> a_src_;
  // L's strictly lower blocks per column (rows ascending), and per row the columns that have a
  // block there (in the order the factorisation meets them)
  std::vector<int> col_start_, rows_;
  std::vector<int> row_start_, row_cols_;
  Blocks lower_;     // L's strictly lower blocks, as rows_
  Blocks diag_inv_;  // per column the inverse of L's (lower triangular) diagonal block
  // workspace of factorize()
  Blocks work_;
  std::vector<int> next_;
};

}  // namespace acslam
