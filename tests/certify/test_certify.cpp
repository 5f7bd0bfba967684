// certify_drawing judged against the independent checker's rules on
// drawings built to be right and drawings broken on purpose.
#include <gtest/gtest.h>

#include <random>

#include "cutfold/certify/certify.hpp"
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
    for (auto w : {TutteWeights::Uniform, TutteWeights::Length, TutteWeights::MeanValue, TutteWeights::Stretch})
      for (auto b : {BoundaryShape::Square, BoundaryShape::Circle}) {
        PlateOptions o = c.options;
        UnfoldOptions uo;
        uo.weights = w;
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

TEST(Certify, DyadicOrientationAgreesWithDoubles) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    std::array<std::array<double, 2>, 3> p;
    for (auto& q : p) q = {u(rng), u(rng)};
    if (i % 3 == 0) p[2] = {0.5 * p[0][0] + 0.5 * p[1][0], 0.5 * p[0][1] + 0.5 * p[1][1]};
    std::array<std::array<Dyadic, 2>, 3> d;
    for (int k = 0; k < 3; ++k) d[k] = {dyadic_from_double(p[k][0]), dyadic_from_double(p[k][1])};
    // Reference: exact rationals.
    mpq_class det = (mpq_class(p[1][0]) - p[0][0]) * (mpq_class(p[2][1]) - p[0][1]) -
                    (mpq_class(p[2][0]) - p[0][0]) * (mpq_class(p[1][1]) - p[0][1]);
    FixedPointSet fixed({d[0], d[1], d[2]});
    EXPECT_EQ(fixed.orientation(0, 1, 2), sgn(det));
  }
}
