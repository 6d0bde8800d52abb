#include "acslam/slam/block_cholesky.h"

#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

namespace acslam {

void BlockCholesky::analyze(int n, const std::vector<std::pair<int, int>>& blocks) {
  n_ = n;
  for (const auto& [r, c] : blocks)
    if (r < c || c < 0 || r >= n)
      throw std::invalid_argument("BlockCholesky::analyze: block (" + std::to_string(r) + ", " + std::to_string(c) +
                                  ") is not in the lower triangle of " + std::to_string(n) + " blocks");
  // Fill-reducing ordering: AMD on the block graph (Eigen's, which returns the old index of
  // each new one, as SimplicialLDLT uses it).
  {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(blocks.size());
    for (const auto& [r, c] : blocks) trip.emplace_back(r, c, 1.0);
    Eigen::SparseMatrix<double> pattern(n, n);
    pattern.setFromTriplets(trip.begin(), trip.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
    Eigen::AMDOrdering<int>()(pattern, perm);
    old_of_new_.assign(perm.indices().data(), perm.indices().data() + n);
    new_of_old_.assign(static_cast<std::size_t>(n), 0);
    for (int k = 0; k < n; ++k) new_of_old_[static_cast<std::size_t>(old_of_new_[static_cast<std::size_t>(k)])] = k;
  }
  // A's blocks per permuted column (lower triangle), and per permuted row its columns left of
  // the diagonal (for the elimination tree)
  std::vector<int> count(static_cast<std::size_t>(n) + 1, 0), row_count(static_cast<std::size_t>(n) + 1, 0);
  std::vector<Source> src;
  src.reserve(blocks.size());
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const int r = new_of_old_[static_cast<std::size_t>(blocks[k].first)];
    const int c = new_of_old_[static_cast<std::size_t>(blocks[k].second)];
    Source s{std::max(r, c), static_cast<int>(k), r < c};
    src.push_back(s);
    ++count[static_cast<std::size_t>(std::min(r, c)) + 1];
    if (r != c) ++row_count[static_cast<std::size_t>(std::max(r, c)) + 1];
  }
  for (int k = 0; k < n; ++k) {
    count[static_cast<std::size_t>(k) + 1] += count[static_cast<std::size_t>(k)];
    row_count[static_cast<std::size_t>(k) + 1] += row_count[static_cast<std::size_t>(k)];
  }
  a_start_ = count;
  a_src_.assign(src.size(), Source{0, 0, false});
  std::vector<int> row_adj(static_cast<std::size_t>(row_count.back()));
  {
    std::vector<int> fill(count.begin(), count.end() - 1), rfill(row_count.begin(), row_count.end() - 1);
    for (const Source& s : src) {
      const int r = new_of_old_[static_cast<std::size_t>(blocks[static_cast<std::size_t>(s.block)].first)];
      const int c = new_of_old_[static_cast<std::size_t>(blocks[static_cast<std::size_t>(s.block)].second)];
      const int col = std::min(r, c);
      a_src_[static_cast<std::size_t>(fill[static_cast<std::size_t>(col)]++)] = s;
      if (r != c) row_adj[static_cast<std::size_t>(rfill[static_cast<std::size_t>(s.row)]++)] = col;
    }
  }
  // Elimination tree and the pattern of L, row by row: row k of L has a block in every column
  // on the tree paths from A's columns in row k up to k (Liu's row subtrees).
  std::vector<int> parent(static_cast<std::size_t>(n), -1), flag(static_cast<std::size_t>(n), -1);
  std::vector<std::pair<int, int>> entries;  // (column, row), rows ascending per column
  entries.reserve(blocks.size() * 2);
  row_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  row_cols_.clear();
  for (int k = 0; k < n; ++k) {
    flag[static_cast<std::size_t>(k)] = k;
    for (int p = row_count[static_cast<std::size_t>(k)]; p < row_count[static_cast<std::size_t>(k) + 1]; ++p) {
      for (int i = row_adj[static_cast<std::size_t>(p)]; flag[static_cast<std::size_t>(i)] != k;
           i = parent[static_cast<std::size_t>(i)]) {
        if (parent[static_cast<std::size_t>(i)] == -1) parent[static_cast<std::size_t>(i)] = k;
        flag[static_cast<std::size_t>(i)] = k;
        entries.emplace_back(i, k);
        row_cols_.push_back(i);
      }
    }
    row_start_[static_cast<std::size_t>(k) + 1] = static_cast<int>(row_cols_.size());
  }
  col_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& e : entries) ++col_start_[static_cast<std::size_t>(e.first) + 1];
  for (int k = 0; k < n; ++k) col_start_[static_cast<std::size_t>(k) + 1] += col_start_[static_cast<std::size_t>(k)];
  rows_.assign(entries.size(), 0);
  {
    std::vector<int> fill(col_start_.begin(), col_start_.end() - 1);
    for (const auto& e : entries) rows_[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.first)]++)] = e.second;
  }
  lower_.assign(rows_.size(), Block::Zero());
  diag_inv_.assign(static_cast<std::size_t>(n), Block::Zero());
  work_.assign(static_cast<std::size_t>(n), Block::Zero());
  next_.assign(static_cast<std::size_t>(n), 0);
}

bool BlockCholesky::factorize(const Blocks& values, double lambda) {
  std::fill(next_.begin(), next_.end(), 0);
  for (int j = 0; j < n_; ++j) {
    const std::size_t uj = static_cast<std::size_t>(j);
    // column j of A, scattered over the rows of L's column j
    work_[uj].setZero();
    for (int p = col_start_[uj]; p < col_start_[uj + 1]; ++p) work_[static_cast<std::size_t>(rows_[static_cast<std::size_t>(p)])].setZero();
    for (int p = a_start_[uj]; p < a_start_[uj + 1]; ++p) {
      const Source& s = a_src_[static_cast<std::size_t>(p)];
      const Block& v = values[static_cast<std::size_t>(s.block)];
      Block& w = work_[static_cast<std::size_t>(s.row)];
      if (s.row == j) {
        w += v;
        for (int d = 0; d < 6; ++d) w(d, d) += lambda * (1.0 + v(d, d));
      } else if (s.transposed) {
        w += v.transpose();
      } else {
        w += v;
      }
    }
    // minus the columns to the left that have a block in row j (left-looking)
    for (int q = row_start_[uj]; q < row_start_[uj + 1]; ++q) {
      const std::size_t k = static_cast<std::size_t>(row_cols_[static_cast<std::size_t>(q)]);
      const int p = col_start_[k] + next_[k]++;  // row j's block in column k
      const Block& ljk = lower_[static_cast<std::size_t>(p)];
      work_[uj].noalias() -= ljk * ljk.transpose();
      for (int r = p + 1; r < col_start_[k + 1]; ++r)
        work_[static_cast<std::size_t>(rows_[static_cast<std::size_t>(r)])].noalias() -= lower_[static_cast<std::size_t>(r)] * ljk.transpose();
    }
    const Eigen::LLT<Block> llt(work_[uj]);
    if (llt.info() != Eigen::Success) return false;
    diag_inv_[uj] = llt.matrixL().solve(Block::Identity());
    const Block inv_t = diag_inv_[uj].transpose();
    for (int p = col_start_[uj]; p < col_start_[uj + 1]; ++p)
      lower_[static_cast<std::size_t>(p)].noalias() = work_[static_cast<std::size_t>(rows_[static_cast<std::size_t>(p)])] * inv_t;
  }
  return true;
}

Eigen::VectorXd BlockCholesky::solve(const Eigen::VectorXd& b) const {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Eigen::VectorXd y(6 * n_);
  for (int k = 0; k < n_; ++k) y.segment<6>(6 * k) = b.segment<6>(6 * old_of_new_[static_cast<std::size_t>(k)]);
  // L z = P b
  for (int j = 0; j < n_; ++j) {
    const Vec6 zj = diag_inv_[static_cast<std::size_t>(j)] * y.segment<6>(6 * j);
    y.segment<6>(6 * j) = zj;
    for (int p = col_start_[static_cast<std::size_t>(j)]; p < col_start_[static_cast<std::size_t>(j) + 1]; ++p)
      y.segment<6>(6 * rows_[static_cast<std::size_t>(p)]).noalias() -= lower_[static_cast<std::size_t>(p)] * zj;
  }
  // L^T x = z
  for (int j = n_ - 1; j >= 0; --j) {
    Vec6 v = y.segment<6>(6 * j);
    for (int p = col_start_[static_cast<std::size_t>(j)]; p < col_start_[static_cast<std::size_t>(j) + 1]; ++p)
      v.noalias() -= lower_[static_cast<std::size_t>(p)].transpose() * y.segment<6>(6 * rows_[static_cast<std::size_t>(p)]);
    y.segment<6>(6 * j) = diag_inv_[static_cast<std::size_t>(j)].transpose() * v;
  }
  Eigen::VectorXd x(6 * n_);
  for (int k = 0; k < n_; ++k) x.segment<6>(6 * old_of_new_[static_cast<std::size_t>(k)]) = y.segment<6>(6 * k);
  return x;
}

}  // namespace acslam
