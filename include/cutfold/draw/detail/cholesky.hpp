// The sparse Cholesky factorization both optimizers make at every step
// (optimize.cpp, untangle.cpp): CHOLMOD's, through Eigen, and with two
// threads its refactorizations split over the elimination tree.
//
// Not a public header (detail/ is not installed): draw/'s optimizers are
// its users, and the tests of the factorization.
#pragma once

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <cstddef>
#include <memory>
#include <vector>

namespace cutfold::detail {

// CHOLMOD's simplicial LL^T below `supernodal_unknowns` unknowns (set by
// ordered_face_pattern), its supernodal one from there on. Measured with
// SLIM on a 300k-face mesh (301k unknowns, 19 factorizations): simplicial
// 74 s; supernodal 70 s with Debian's reference BLAS, 33 s with OpenBLAS
// (libopenblas0-serial), 27 s with its two-thread build. On armadillo.off
// (52k unknowns) supernodal is 1.6x slower even with OpenBLAS (its
// supernodes are small), hence simplicial below. Since the two-thread
// split below, simplicial also beats supernodal on Debian's threaded
// OpenBLAS (libopenblas0-pthread, which the set-up script installs) up to
// 356k faces: 3.95 s against 5.28 s of factorization on bunny00.off
// subdivided once (301k faces), 9.2 s against 16.8 s on elephant.off
// subdivided three times (356k); at 1.2M faces (bunny00.off twice)
// supernodal wins, 16.7 s against 25.7 s. Hence the switch at 400k
// unknowns (docs/decisions.md, "BLAS").
//
// Two threads (set_threads(2)), simplicial: CHOLMOD computes L one row at
// a time (cholmod_rowfac), and row k reads only the columns of its
// descendants in the elimination tree, so the rows of two disjoint
// subtrees can be computed at the same time, each with its own workspace;
// the rows above them (the top separator of a nested dissection) follow.
// Every row is computed from the same columns in the same order as in one
// pass, so the factor is the one-thread factor bit for bit. The split is
// chosen once, on the first factor (its pattern is every later one's):
// the subtrees of the most expensive rows are opened from the root down
// while that lowers the estimated time, rows costed exactly (row k costs,
// per entry L(k, i), the entries of column i above it). Used from the
// second factorization on: the first allocates the numeric factor.
class Cholesky : public Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Upper> {
 public:
  using Base = Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Upper>;
  Cholesky();
  ~Cholesky();
  Cholesky(const Cholesky&) = delete;
  Cholesky& operator=(const Cholesky&) = delete;

  void set_threads(int threads) { threads_ = threads; }
  // Factorizes `upper` (the upper triangle, analysed by analyzePattern);
  // info() as Eigen's factorize. Hides the base class's factorize.
  void factorize(const Eigen::SparseMatrix<double>& upper);

  // Of the split in use (empty before the second factorization, or when
  // no split pays): the estimated share of one pass's work on each
  // thread, then after them.
  struct Split {
    bool used = false;
    double first = 0, second = 0, top = 0;
  };
  Split split() const;

 private:
  struct Rows {
    std::size_t begin = 0, end = 0;  // rows [begin, end) of L
  };
  struct Schedule {
    bool used = false;
    std::vector<Rows> first, second, top;  // each thread's subtrees, then the rows above them, in order
    Split shares;
  };
  void make_schedule();
  int threads_ = 1;
  std::unique_ptr<Schedule> schedule_;
  std::unique_ptr<cholmod_common> second_;  // the second thread's workspace
};

}  // namespace cutfold::detail
