// certify_drawing judged against the independent checker's rules on
// drawings built to be right and drawings broken on purpose.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cutfold/certify/certify.hpp"
#include "cutfold/error.hpp"
#include "cutfold/exact/dyadic.hpp"
#include "cutfold/pipeline.hpp"
#include "generated.hpp"

using namespace cutfold;

namespace {
UnfoldResult unfold_plate(int genus, int resolution, std::uint64_t seed) {
  PlateOptions o;
  o.genus = genus;
  o.resolution = resolution;
  o.seed = seed;
  return unfold(ClosedMesh::from(build_surface(generate_plate_surface(o))));
}
}  // namespace

TEST(Certify, TutteDrawingsOfGeneratedSurfacesCertify) {
  for (const auto& c : generated_cases()) {
    SCOPED_TRACE(c.label());
    for (auto w : {TutteWeights::Uniform, TutteWeights::Length, TutteWeights::MeanValue, TutteWeights::Stretch,
                   TutteWeights::StretchOnce})
      for (auto b : {BoundaryShape::Square, BoundaryShape::Circle}) {
        PlateOptions o = c.options;
        UnfoldOptions uo;
        uo.draw.weights = w;
        uo.boundary = b;
        UnfoldResult r = unfold(ClosedMesh::from(build_surface(generate_plate_surface(o))), uo);
        EXPECT_TRUE(r.certificate.bijective) << weights_name(w) << " " << shape_name(b);
        EXPECT_EQ(r.certificate.positive, r.disc.triangles().size());
      }
  }
}

TEST(Certify, VertexPushedAcrossAnEdgeFlipsAFace) {
  UnfoldResult r = unfold_plate(1, 1, 0);
  ASSERT_TRUE(r.certificate.bijective);
  Drawing bad = r.drawing;
  // Move an interior vertex far outside its neighbourhood.
  std::vector<char> on(r.disc.vertex_count(), 0);
  for (auto b : r.disc.boundary()) on[b] = 1;
  std::uint32_t v = 0;
  while (on[v]) ++v;
  bad.uv[v] = {bad.uv[v][0] + 0.7, bad.uv[v][1] + 0.6};
  Certificate c = certify_drawing(r.disc, bad);
  EXPECT_FALSE(c.bijective);
  EXPECT_GT(c.flipped, 0u);
}

TEST(Certify, ZeroAreaSliver) {
  UnfoldResult r = unfold_plate(1, 1, 0);
  Drawing bad = r.drawing;
  const auto& t = r.disc.triangles()[0];
  // Put an interior corner exactly onto another corner: zero area, exactly.
  std::vector<char> on(r.disc.vertex_count(), 0);
  for (auto b : r.disc.boundary()) on[b] = 1;
  int k = on[t[0]] ? (on[t[1]] ? 2 : 1) : 0;
  ASSERT_FALSE(on[t[k]]);
  bad.uv[t[k]] = bad.uv[t[(k + 1) % 3]];
  Certificate c = certify_drawing(r.disc, bad);
  EXPECT_FALSE(c.bijective);
  EXPECT_GT(c.zero_area, 0u);
}

TEST(Certify, BoundaryThatCrossesItselfIsNotSimple) {
  UnfoldResult r = unfold_plate(2, 1, 0);
  Drawing bad = r.drawing;
  // Swap two boundary vertices far apart on the polygon.
  const auto& B = r.disc.boundary();
  std::swap(bad.uv[B[1]], bad.uv[B[B.size() / 2]]);
  Certificate c = certify_drawing(r.disc, bad);
  EXPECT_FALSE(c.bijective);
  EXPECT_FALSE(c.boundary_simple);
}

TEST(Certify, ClockwiseBoundaryIsRejected) {
  UnfoldResult r = unfold_plate(1, 1, 0);
  Drawing bad = r.drawing;
  for (auto& p : bad.uv) p[0] = 1.0 - p[0];  // a reflection: everything clockwise
  Certificate c = certify_drawing(r.disc, bad);
  EXPECT_FALSE(c.bijective);
  EXPECT_EQ(c.flipped, r.disc.triangles().size());
  EXPECT_FALSE(c.boundary_ccw);
}

// FixedPointSet against exact rationals on dyadics with long mantissas (up
// to 400 bits) and exponents spread over thousands of binades, a third of
// the triples exactly collinear (a corner at the exact midpoint).
TEST(Certify, DyadicOrientationAgreesWithRationals) {
  std::mt19937_64 rng(5);
  auto value = [](const Dyadic& d) {
    mpq_class q(d.mantissa);
    mpz_class pow2 = 1;
    mpz_mul_2exp(pow2.get_mpz_t(), pow2.get_mpz_t(), static_cast<mp_bitcnt_t>(std::labs(d.exponent)));
    if (d.exponent >= 0) q *= pow2;
    else q /= pow2;
    q.canonicalize();
    return q;
  };
  auto random_dyadic = [&](long exponent_centre) {
    Dyadic d;
    const int bits = 1 + static_cast<int>(rng() % 400);
    for (int b = 0; b < bits; b += 60) d.mantissa = (d.mantissa << 60) + mpz_class(std::to_string(rng() >> 4));
    if (rng() % 2) d.mantissa = -d.mantissa;
    d.exponent = exponent_centre + static_cast<long>(rng() % 2001) - 1000;
    return d;
  };
  for (int i = 0; i < 600; ++i) {
    SCOPED_TRACE(i);
    const long centre = static_cast<long>(rng() % 8001) - 4000;
    std::array<std::array<Dyadic, 2>, 3> d;
    for (auto& q : d) q = {random_dyadic(centre), random_dyadic(centre)};
    if (i % 3 == 0)
      for (int k = 0; k < 2; ++k) {
        // The exact midpoint, brought to one exponent: still a dyadic.
        const long e = std::min(d[0][k].exponent, d[1][k].exponent) - 1;
        mpz_class a, b;
        mpz_mul_2exp(a.get_mpz_t(), d[0][k].mantissa.get_mpz_t(), static_cast<mp_bitcnt_t>(d[0][k].exponent - e - 1));
        mpz_mul_2exp(b.get_mpz_t(), d[1][k].mantissa.get_mpz_t(), static_cast<mp_bitcnt_t>(d[1][k].exponent - e - 1));
        d[2][k] = Dyadic{a + b, e};
      }
    std::array<std::array<mpq_class, 2>, 3> q;
    for (int j = 0; j < 3; ++j) q[j] = {value(d[j][0]), value(d[j][1])};
    const mpq_class det = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]);
    if (i % 3 == 0) {
      ASSERT_EQ(sgn(det), 0) << "the midpoint construction is not collinear";
    }
    FixedPointSet fixed({d[0], d[1], d[2]});
    EXPECT_EQ(fixed.orientation(0, 1, 2), sgn(det));
    EXPECT_EQ(fixed.compare_x(0, 1), sgn(q[0][0] - q[1][0]));
    EXPECT_EQ(dyadic_compare(d[0][1], d[2][1]), sgn(q[0][1] - q[2][1]));
    // dyadic_approx is within a relative 2^-50 (when in double range).
    const double approx = dyadic_approx(d[0][0]), exact = q[0][0].get_d();
    if (std::isnormal(exact)) {
      EXPECT_LE(std::fabs(approx - exact), std::ldexp(std::fabs(exact), -50));
    }
  }
}

// Exponents near the range of long must neither overflow nor allocate.
TEST(Certify, DyadicExtremesAreRefusedOrClamped) {
  Dyadic huge{mpz_class(3), std::numeric_limits<long>::max() - 2}, tiny{mpz_class(5), std::numeric_limits<long>::min() + 2};
  EXPECT_EQ(dyadic_approx(huge), std::ldexp(0.75, 2000));
  EXPECT_EQ(dyadic_approx(tiny), std::ldexp(0.625, -2000));
  EXPECT_THROW(FixedPointSet({{huge, tiny}}), Unsupported);
}
