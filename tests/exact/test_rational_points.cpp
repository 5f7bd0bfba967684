// The double filter of RationalPoints: wherever it answers, its sign is the
// exact one (decided here with GMP rationals, sharing nothing with the
// filter), over points near lines, on lines (crossings of two segments,
// which no double holds), repeated, and at very different scales; and it
// answers (does not fall back) on points in general position.
#include <gtest/gtest.h>

#include <random>

#include "cutfold/exact/rational_points.hpp"

using namespace cutfold;

namespace {
int exact_sign(const std::array<mpq_class, 2>& a, const std::array<mpq_class, 2>& b, const std::array<mpq_class, 2>& c) {
  return sgn(mpq_class((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])));
}
}  // namespace

TEST(RationalPoints, FilteredSignsAreExactSigns) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    RationalPoints pts;
    // Doubles, some on a common line, some nudged by one ulp.
    for (int i = 0; i < 60; ++i) {
      const double x = u(rng), y = u(rng);
      pts.add_double(x, y);
      const double t = u(rng);
      pts.add_double(x * t, y * t);  // on the line through (0, 0) and (x, y), up to rounding
      pts.add_double(std::nextafter(x, 2.0), y);
    }
    pts.add_double(0, 0);
    // Crossings of segments between earlier points: rationals no double holds.
    const std::size_t n = pts.size();
    for (int i = 0; i < 60; ++i) {
      const auto &p = pts.exact(rng() % n), &q = pts.exact(rng() % n), &r = pts.exact(rng() % n), &s = pts.exact(rng() % n);
      const mpq_class d = (q[0] - p[0]) * (s[1] - r[1]) - (q[1] - p[1]) * (s[0] - r[0]);
      if (d == 0) continue;
      const mpq_class t = ((r[0] - p[0]) * (s[1] - r[1]) - (r[1] - p[1]) * (s[0] - r[0])) / d;
      pts.add(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]));
    }
    std::size_t checked = 0;
    for (int k = 0; k < 200000; ++k) {
      const auto a = static_cast<std::uint32_t>(rng() % pts.size()), b = static_cast<std::uint32_t>(rng() % pts.size()),
                 c = static_cast<std::uint32_t>(rng() % pts.size());
      ASSERT_EQ(pts.orient(a, b, c), exact_sign(pts.exact(a), pts.exact(b), pts.exact(c))) << a << ' ' << b << ' ' << c;
      ++checked;
    }
    EXPECT_EQ(checked, 200000u);
    EXPECT_GT(pts.filtered(), pts.exact_calls()) << "the doubles decide most signs";
    EXPECT_GT(pts.exact_calls(), 0u) << "and the degenerate ones fall back";
  }
}

TEST(RationalPoints, TheFilterNeverAnswersACollinearTriple) {
  // A crossing of two segments lies exactly on both: orient is 0 with every
  // end, and the filter must leave each to the rationals.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 2000; ++k) {
    RationalPoints pts;
    const auto p = pts.add_double(u(rng), u(rng)), q = pts.add_double(u(rng), u(rng));
    const auto r = pts.add_double(u(rng), u(rng)), s = pts.add_double(u(rng), u(rng));
    const auto &P = pts.exact(p), &Q = pts.exact(q), &R = pts.exact(r), &S = pts.exact(s);
    const mpq_class d = (Q[0] - P[0]) * (S[1] - R[1]) - (Q[1] - P[1]) * (S[0] - R[0]);
    if (d == 0) continue;
    const mpq_class t = ((R[0] - P[0]) * (S[1] - R[1]) - (R[1] - P[1]) * (S[0] - R[0])) / d;
    const auto x = pts.add(P[0] + t * (Q[0] - P[0]), P[1] + t * (Q[1] - P[1]));
    EXPECT_EQ(pts.orient(p, q, x), 0);
    EXPECT_EQ(pts.orient(r, s, x), 0);
    EXPECT_EQ(filtered_orient(pts.approx(p), 0, pts.approx(q), 0, pts.approx(x), rounding_error(pts.approx(x)[0]) +
                                                                                   rounding_error(pts.approx(x)[1])),
              0);
  }
}
