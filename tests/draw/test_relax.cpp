// Spring relaxation (§2.2 item 3): with equal springs it converges to the
// uniform Tutte drawing (the paper says they coincide), a refused iterate is
// never returned, and the relaxed drawings of generated surfaces certify.
#include <gtest/gtest.h>

#include <cmath>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/pipeline.hpp"
#include "generated.hpp"

using namespace cutfold;

TEST(Relax, EqualSpringsConvergeToTuttesDrawing) {
  Disc disc = split_chords(opened_plate(1, 3, 4)).disc;
  BoundaryPlacement p = place_boundary(disc, BoundaryShape::Square);
  TutteSolver uniform(disc, p, TutteWeights::Uniform);
  const Drawing tutte = uniform.solve_double();
  const Drawing start = TutteSolver(disc, p, TutteWeights::Length).solve_double();
  RelaxOptions o;
  o.max_sweeps = 200000;
  o.check_every = 1000;
  o.tolerance = 1e-14;
  const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &p).bijective; };
  RelaxStats st;
  const Drawing relaxed = uniform.relax(start, o, accept, &st);
  EXPECT_TRUE(st.converged) << st.sweeps << " sweeps, last move " << st.last_move;
  double worst = 0;
  for (std::size_t v = 0; v < tutte.uv.size(); ++v)
    for (int k = 0; k < 2; ++k) worst = std::max(worst, std::fabs(relaxed.uv[v][k] - tutte.uv[v][k]));
  EXPECT_LT(worst, 1e-9) << "equal springs must come to rest at the uniform Tutte drawing";
}

TEST(Relax, ARefusedIterateIsNeverReturned) {
  Disc disc = split_chords(opened_plate(0, 1, 2)).disc;
  BoundaryPlacement p = place_boundary(disc, BoundaryShape::Square);
  const Drawing start = TutteSolver(disc, p, TutteWeights::Uniform).solve_double();
  TutteSolver springs(disc, p, TutteWeights::Length);
  RelaxOptions o;
  o.max_sweeps = 300;
  o.check_every = 50;
  o.tolerance = -1;  // never converged: every 50th sweep is a checkpoint
  int offered = 0;
  const AcceptDrawing accept = [&](const Drawing&) { return ++offered, false; };
  RelaxStats st;
  const Drawing out = springs.relax(start, o, accept, &st);
  EXPECT_EQ(out.uv, start.uv) << "with every checkpoint refused, the start comes back";
  EXPECT_EQ(st.rejected, st.checkpoints);
  EXPECT_EQ(offered, st.checkpoints);
  EXPECT_EQ(st.checkpoints, 6);
}

TEST(Relax, RelaxedDrawingsOfGeneratedSurfacesCertify) {
  for (int genus : {0, 1, 3}) {
    SCOPED_TRACE(genus);
    PlateOptions po;
    po.genus = genus;
    UnfoldOptions o;
    o.draw.method = DrawingMethod::Relax;
    UnfoldResult r = unfold(ClosedMesh::from(build_surface(generate_plate_surface(po))), o);
    EXPECT_TRUE(r.certificate.bijective);
    EXPECT_TRUE(r.certificate.placement_checked);
    EXPECT_TRUE(r.drawn.relaxed);
    EXPECT_GT(r.drawn.relaxation.sweeps, 0);
    EXPECT_EQ(r.drawing.method, "relax/length from chiba");
  }
}
