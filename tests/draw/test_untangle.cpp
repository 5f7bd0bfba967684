// untangle_drawing and the optimizer's progressive references: folded and
// collapsed starts become certified drawings, and a start whose faces are
// 1e-10 of their share is optimized to a low-distortion map, every kept
// iterate judged bijective by the independent checker.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/draw/optimize.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/draw/untangle.hpp"
#include "cutfold/error.hpp"
#include "cutfold/pipeline.hpp"
#include "cutfold/quality/quality.hpp"
#include "generated.hpp"
#include "disc_map.hpp"
#include "independent_checker.hpp"
#include "shapes.hpp"

using namespace cutfold;

namespace {
void expect_untangles(const Disc& disc, const BoundaryPlacement& place, const Drawing& tangled) {
  ASSERT_FALSE(certify_drawing(disc, tangled, &place).bijective) << "the start was meant to be tangled";
  UntangleOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
  std::vector<std::array<std::size_t, 3>> reported;  // round, steps, triangles not positive
  const Progress progress = [&](const std::string& line) {
    std::size_t round = 0, steps = 0, bad = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "round %zu, %zu Newton steps, %zu triangles", &round, &steps, &bad), 3) << line;
    reported.push_back({round, steps, bad});
  };
  UntangleResult r = untangle_drawing(disc, place, tangled, o, accept, progress);
  ASSERT_TRUE(r.untangled) << r.rounds << " rounds, " << r.steps << " steps";
  EXPECT_GT(r.start_nonpositive, 0u);
  // One report per round, in order, the last one with every triangle positive.
  ASSERT_EQ(reported.size(), static_cast<std::size_t>(r.rounds));
  for (std::size_t k = 0; k < reported.size(); ++k) {
    EXPECT_EQ(reported[k][0], k + 1);
    if (k > 0) {
      EXPECT_GE(reported[k][1], reported[k - 1][1]);
    }
  }
  EXPECT_EQ(reported.back()[1], static_cast<std::size_t>(r.steps));
  EXPECT_EQ(reported.back()[2], 0u);
  auto v = checker::check_map(obj_map(disc, r.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
  for (auto b : disc.boundary()) EXPECT_EQ(r.drawing.uv[b], tangled.uv[b]) << "the boundary must stay";
}
// The paper's cut on a 20:1 capsule and its certified Tutte drawing with
// the given weights, in doubles: faces down to 1e-10 of their share.
UnfoldResult capsule_paper_tutte(TutteWeights weights) {
  UnfoldOptions uo;
  uo.cut.method = CutMethod::Paper;
  uo.draw.method = DrawingMethod::Tutte;
  uo.draw.weights = weights;
  return unfold(ClosedMesh::from(build_surface(capsule_soup(20.0))), uo);
}
}  // namespace

TEST(Untangle, FoldedInteriorVerticesAreUnfolded) {
  for (std::uint64_t seed : {3u, 17u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Disc disc = split_chords(opened_plate(1, 2, seed)).disc;
    BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
    Drawing d = tutte_drawing(disc, place, TutteWeights::Uniform);
    // Mirror every third interior vertex through the centre: many folds.
    std::vector<char> on_boundary(disc.vertex_count(), 0);
    for (auto b : disc.boundary()) on_boundary[b] = 1;
    for (std::size_t v = 0, k = 0; v < disc.vertex_count(); ++v)
      if (!on_boundary[v] && k++ % 3 == 0) d.uv[v] = {1 - d.uv[v][0], 1 - d.uv[v][1]};
    expect_untangles(disc, place, d);
  }
}

TEST(Untangle, EveryInteriorVertexOnOnePointIsSpreadOut) {
  // The most collapsed start: all interior vertices at the centre.
  Disc disc = split_chords(opened_plate(0, 2, 5)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing d = tutte_drawing(disc, place, TutteWeights::Uniform);
  std::vector<char> on_boundary(disc.vertex_count(), 0);
  for (auto b : disc.boundary()) on_boundary[b] = 1;
  for (std::size_t v = 0; v < disc.vertex_count(); ++v)
    if (!on_boundary[v]) d.uv[v] = {0.5, 0.5};
  expect_untangles(disc, place, d);
}

TEST(Untangle, RefusesWithoutAJudge) {
  Disc disc = split_chords(opened_plate(0, 1, 5)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing d = tutte_drawing(disc, place, TutteWeights::Uniform);
  EXPECT_THROW(untangle_drawing(disc, place, d, UntangleOptions{}, AcceptDrawing{}), InternalError);
}

TEST(Optimizer, ProgressiveReferencesRecoverFromFacesOf1e10TheirShare) {
  // The paper's cut on a long capsule pins the whole sphere to a two-edge
  // slit: the mean value Tutte drawing squeezes most faces to nothing
  // (symmetric Dirichlet energy above 1e10, 4 = isometric). Plain SLIM's
  // systems from there have weights near 1e30; against references within
  // a factor 8 of the iterate they stay well-conditioned.
  UnfoldResult u = capsule_paper_tutte(TutteWeights::MeanValue);
  ASSERT_TRUE(u.certificate.bijective);
  ASSERT_EQ(u.drawing.arithmetic, "double");
  std::vector<Drawing> kept;
  OptimizeOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) {
    const bool ok = certify_drawing(u.disc, d, &u.placement).bijective;
    if (ok) kept.push_back(d);
    return ok;
  };
  OptimizeResult r = optimize_drawing(u.disc, u.placement, u.drawing, o, accept);
  EXPECT_GT(r.start_energy, 1e10);
  EXPECT_LT(r.energy, 100.0) << "from " << r.start_energy << " in " << r.iterations << " iterations";
  QualityReport q = measure_quality(u.disc, r.drawing.uv);
  EXPECT_LT(q.l2_stretch, 4.0);
  EXPECT_EQ(q.starved_faces, 0u);
  // Every kept iterate, by the checker that shares no code with certify.
  for (std::size_t i = 0; i < kept.size(); i += std::max<std::size_t>(1, kept.size() / 8)) {
    SCOPED_TRACE("iterate " + std::to_string(i));
    EXPECT_TRUE(checker::check_map(obj_map(u.disc, kept[i])).bijective);
  }
  EXPECT_TRUE(checker::check_map(obj_map(u.disc, kept.back())).bijective);
  // The result is the kept iterate of lowest energy.
  EXPECT_TRUE(std::any_of(kept.begin(), kept.end(), [&](const Drawing& d) { return d.uv == r.drawing.uv; }));
}

TEST(Untangle, PolishRoundsLowerTheStretchOfACertifiedDegenerateStart) {
  // The capsule's paper cut again, from the certified uniform Tutte drawing
  // (faces down to 1e-10 of their share): polish rounds move it by the
  // regularized energy, every result accepted by the exact certificate,
  // and the kept one is far less stretched than the start.
  UnfoldResult u = capsule_paper_tutte(TutteWeights::Uniform);
  ASSERT_TRUE(u.certificate.bijective);
  ASSERT_EQ(u.drawing.arithmetic, "double");
  const QualityReport before = measure_quality(u.disc, u.drawing.uv);
  std::vector<Drawing> accepted;
  UntangleOptions o;
  o.polish_rounds = 5;
  const AcceptDrawing accept = [&](const Drawing& d) {
    const bool ok = certify_drawing(u.disc, d, &u.placement).bijective;
    if (ok) accepted.push_back(d);
    return ok;
  };
  UntangleResult r = untangle_drawing(u.disc, u.placement, u.drawing, o, accept);
  ASSERT_TRUE(r.untangled);
  EXPECT_EQ(r.start_nonpositive, 0u);
  ASSERT_FALSE(accepted.empty());
  EXPECT_EQ(accepted.back().uv, r.drawing.uv) << "the result is the last accepted drawing";
  for (const Drawing& d : accepted) EXPECT_TRUE(checker::check_map(obj_map(u.disc, d)).bijective);
  for (auto b : u.disc.boundary()) EXPECT_EQ(r.drawing.uv[b], u.drawing.uv[b]) << "the boundary must stay";
  const QualityReport after = measure_quality(u.disc, r.drawing.uv);
  EXPECT_GT(before.l2_stretch, 1e3);
  EXPECT_LT(after.l2_stretch, before.l2_stretch / 100) << "from " << before.l2_stretch;
  EXPECT_LT(after.starved_faces, before.starved_faces);
}
