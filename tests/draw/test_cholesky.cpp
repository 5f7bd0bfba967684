// The optimizers' Cholesky factorization on two threads (src/draw/cholesky.hpp):
// the same solutions bit for bit as one thread, a residual checked here
// on the full symmetric matrix, and a matrix that is not positive definite
// refused wherever its bad row lies, with the next good one factorized.
// Also the BLAS held to one thread for UMFPACK (detail/blas_threads.hpp).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <atomic>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "cutfold/draw/detail/blas_threads.hpp"
#include "cutfold/draw/detail/rest_shapes.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "generated.hpp"

using namespace cutfold;

namespace {
// A disc of a few thousand vertices, every coordinate free.
Disc plate_disc() {
  PlateOptions o;
  o.genus = 3;
  o.resolution = 6;
  o.seed = 4242;
  ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(o)));
  return split_chords(open_along_cut(m, find_cut(m))).disc;
}

// Fills the pattern's values with a random symmetric positive definite
// matrix: per face a random 6x6 B B^T in its slots, plus `shift` on the
// diagonal.
void fill(detail::FacePattern& p, std::size_t faces, std::mt19937& rng, double shift) {
  std::normal_distribution<double> g(0, 1);
  double* x = p.matrix.valuePtr();
  std::fill(x, x + p.matrix.nonZeros(), 0.0);
  for (std::size_t t = 0; t < faces; ++t) {
    Eigen::Matrix<double, 6, 6> B;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) B(i, j) = g(rng);
    const Eigen::Matrix<double, 6, 6> M = B * B.transpose();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        if (const int s = p.slot(t, i, j); s >= 0) x[s] += M(i, j);
  }
  for (Eigen::Index c = 0; c < p.matrix.cols(); ++c) x[p.matrix.outerIndexPtr()[c + 1] - 1] += shift;
}

struct Factorizations {
  detail::FacePattern pattern;
  detail::Cholesky one, two;
};

std::unique_ptr<Factorizations> analysed(const Disc& disc) {
  auto f = std::make_unique<Factorizations>();
  const std::uint32_t n = 2 * static_cast<std::uint32_t>(disc.vertex_count());
  std::vector<std::uint32_t> coord(n), coord2;
  for (std::uint32_t k = 0; k < n; ++k) coord[k] = k;
  coord2 = coord;
  f->pattern = detail::ordered_face_pattern(disc, coord, n, f->one, 200000);
  detail::ordered_face_pattern(disc, coord2, n, f->two, 200000);
  f->one.set_threads(1);
  f->two.set_threads(2);
  return f;
}
}  // namespace

TEST(Cholesky, TwoThreadsSolveBitForBitAsOne) {
  const Disc disc = plate_disc();
  auto f = analysed(disc);
  const Eigen::Index n = f->pattern.matrix.rows();
  std::mt19937 rng(7);
  // The first factorization allocates the factor; the split is used from the second on.
  for (int round = 0; round < 4; ++round) {
    SCOPED_TRACE("factorization " + std::to_string(round + 1));
    fill(f->pattern, disc.triangles().size(), rng, 1e-3);
    f->one.factorize(f->pattern.matrix);
    f->two.factorize(f->pattern.matrix);
    ASSERT_EQ(f->one.info(), Eigen::Success);
    ASSERT_EQ(f->two.info(), Eigen::Success);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    const Eigen::VectorXd x1 = f->one.solve(b), x2 = f->two.solve(b);
    for (Eigen::Index k = 0; k < n; ++k) ASSERT_EQ(x1[k], x2[k]) << "unknown " << k;
    // The residual on the full symmetric matrix, assembled here from the upper triangle.
    const Eigen::SparseMatrix<double> full = f->pattern.matrix.selfadjointView<Eigen::Upper>();
    EXPECT_LT((full * x2 - b).norm(), 1e-8 * b.norm() * (1 + x2.norm()));
  }
  const detail::Cholesky::Split s = f->two.split();
  ASSERT_TRUE(s.used) << "the plate's factor is large enough for a split";
  EXPECT_GT(s.first, 0.1);
  EXPECT_GT(s.second, 0.1);
  EXPECT_NEAR(s.first + s.second + s.top, 1.0, 1e-12);
  EXPECT_FALSE(f->one.split().used);
}

TEST(Cholesky, TwoThreadsRefuseAMatrixThatIsNotPositiveDefiniteWhereverItFails) {
  const Disc disc = plate_disc();
  auto f = analysed(disc);
  const auto& K = f->pattern.matrix;
  const Eigen::Index n = K.rows();
  std::mt19937 rng(11);
  fill(f->pattern, disc.triangles().size(), rng, 1e-3);
  f->two.factorize(K);  // allocates the factor
  ASSERT_EQ(f->two.info(), Eigen::Success);
  // A negative diagonal entry early, in the middle and last: in either
  // thread's subtrees or among the rows after them.
  for (Eigen::Index bad : {Eigen::Index{0}, n / 3, n / 2, 2 * n / 3, n - 1}) {
    SCOPED_TRACE("negative diagonal at " + std::to_string(bad));
    fill(f->pattern, disc.triangles().size(), rng, 1e-3);
    f->pattern.matrix.valuePtr()[K.outerIndexPtr()[bad + 1] - 1] = -1e6;
    f->two.factorize(K);
    EXPECT_EQ(f->two.info(), Eigen::NumericalIssue);
    f->one.factorize(K);
    EXPECT_EQ(f->one.info(), Eigen::NumericalIssue);
    // The next positive definite matrix factorizes again, the same as one thread.
    fill(f->pattern, disc.triangles().size(), rng, 1e-3);
    f->two.factorize(K);
    f->one.factorize(K);
    ASSERT_EQ(f->two.info(), Eigen::Success);
    ASSERT_EQ(f->one.info(), Eigen::Success);
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
    EXPECT_EQ(f->one.solve(b), f->two.solve(b));
  }
  EXPECT_TRUE(f->two.split().used);
}

// The BLAS held to one thread for a scope (UMFPACK's LU), and given back
// its count when the scope ends, nested or not. Only OpenBLAS has a count
// to hold; with another BLAS there is nothing to check.
TEST(OneBlasThread, HoldsOneThreadAndGivesTheCountBack) {
  using Get = int (*)();
  using Set = void (*)(int);
  auto get = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  auto set = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (!get || !set) GTEST_SKIP() << "the BLAS is not OpenBLAS";
  const int before = get();
  set(2);  // a count of two, whatever the machine's cores (OpenBLAS may cap it)
  const int two = get();
  {
    const detail::OneBlasThread outer;
    EXPECT_EQ(get(), 1);
    {
      const detail::OneBlasThread inner;
      EXPECT_EQ(get(), 1);
    }
    EXPECT_EQ(get(), 1);
  }
  EXPECT_EQ(get(), two);
  // Scopes that overlap without nesting, as two threads' do (a morph's two
  // maps): the count comes back only when the last one ends.
  {
    auto first = std::make_unique<detail::OneBlasThread>();
    auto second = std::make_unique<detail::OneBlasThread>();
    first.reset();
    EXPECT_EQ(get(), 1);
    second.reset();
    EXPECT_EQ(get(), two);
  }
  // And on two threads at once, many times: one thread inside, the count after.
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([&] {
      for (int i = 0; i < 2000; ++i) {
        const detail::OneBlasThread one;
        if (get() != 1) ++wrong;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(get(), two);
  set(before);
}
