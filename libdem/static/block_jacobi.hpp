// A block-Jacobi preconditioner for Eigen's ConjugateGradient: the inverse of each diagonal
// block of a symmetric matrix given by its lower triangle (the blocks: each element's free
// degrees of freedom, contiguous; set_blocks() before compute()).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <vector>

namespace dem {

class BlockJacobi {
 public:
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };

  BlockJacobi() = default;
  // The first index of each block, ascending (the last block runs to the end).
  void set_blocks(std::vector<int> start) { start_ = std::move(start); }

  template <class M>
  BlockJacobi& analyzePattern(const M&) { return *this; }
  template <class M>
  BlockJacobi& factorize(const M& K) { return compute(K); }
  template <class M>
  BlockJacobi& compute(const M& K) {
    n_ = static_cast<int>(K.rows());
    inverse_.clear();
    for (std::size_t b = 0; b < start_.size(); ++b) {
      const int s = start_[b], e = b + 1 < start_.size() ? start_[b + 1] : n_;
      Eigen::MatrixXd B = Eigen::MatrixXd::Zero(e - s, e - s);
      for (int c = s; c < e; ++c)
        for (typename M::InnerIterator it(K, c); it; ++it)
          if (it.row() < e) B(it.row() - s, c - s) = B(c - s, it.row() - s) = it.value();
      inverse_.push_back(B.inverse());
    }
    return *this;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const {
    Eigen::VectorXd z(r.size());
    for (std::size_t b = 0; b < start_.size(); ++b) {
      const int s = start_[b], m = static_cast<int>(inverse_[b].rows());
      z.segment(s, m) = inverse_[b] * r.segment(s, m);
    }
    return z;
  }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }

 private:
  std::vector<int> start_;
  std::vector<Eigen::MatrixXd> inverse_;
  int n_ = 0;
};

}  // namespace dem
