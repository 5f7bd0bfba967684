// optimize_drawing: lowers the distortion of a certified drawing without
// ever leaving certainty (symmetric Dirichlet energy, SLIM iterations, a
// line search that keeps every triangle positive).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/core/progress.hpp"

namespace cutfold {

struct OptimizeOptions {
  int max_iterations = 1000;   // SLIM iterations at most (the patience rule ends most runs far earlier)
  double tolerance = 2e-3;     // stop when an iteration lowers the energy by less than this fraction of its excess over the isometric minimum
  int patience = 3;            // ... in this many iterations in a row
  // And stop when, over the last `window` iterations (any phase), the
  // lowest surface energy fell by less than window_gain of its excess
  // over the isometric minimum: the slow tail of repeated progressive
  // cycles. The window spans the rests of the surface energy while
  // progressive references move (docs/decisions.md, "Optimizer stopping
  // rules"). window = 0: no such rule.
  int window = 20;
  double window_gain = 0.02;
  // Progressive references: while some face's singular values leave
  // [1/K, K], each iteration works against intermediate rest shapes within
  // that bound (well-conditioned systems from starts with tiny faces).
  // K = progressive_bound; 0 or 1: plain SLIM against the surface.
  double progressive_bound = 8;
  // A progressive phase ends when its best energy has not improved for
  // 4 x patience iterations. While that best is still above
  // degenerate_energy (faces far below their share: a degenerate start),
  // the whole run stops after `patience` such iterations: from such starts
  // the energy climbs after its first gains and does not come back
  // (eight.off subdivided 3 times: 1.1e8 down to 6.4e6 in 6 iterations,
  // then 20 more up to 3e9, and two more cycles), and draw_disc then
  // polishes the start instead (DrawOptions::retry_energy). The lowest
  // certified iterate is returned, as always. 0: no such rule.
  double degenerate_energy = 1e6;
  // Then projected Newton: once a SLIM iteration lowers the energy by less
  // than newton_switch of its excess over 4 while the energy is below
  // newton_below, the rest are Newton steps on the surface's energy with
  // each face's Hessian made positive semidefinite (its one eigenvalue that
  // can be negative clamped at 0), the same flip-free line search and the
  // same certificate for every kept iterate; it stops after
  // `newton_patience` small gains in a row. newton_switch = 0: SLIM alone.
  // Why these values: docs/decisions.md, "Optimizer stopping rules".
  double newton_switch = 0.2;
  double newton_below = 1000;
  // A start already below newton_below goes to Newton at once: from the
  // stretch-once starts (energies 5-40) SLIM's first iterations only
  // postponed Newton's, and starting with Newton took 0.92x the iterations
  // over the closed meshes of CGAL's data set (0.87x over the open ones),
  // no map more than 0.2% worse in L2. SLIM still brings a start from
  // above newton_below (tiny faces, progressive references) down to it.
  bool newton_from_start = true;
  // Newton stops at its first gain below `tolerance` of the excess: its
  // gains shrink step after step, so waiting for `patience` of them (as
  // SLIM must, its steps cut short by the flip barrier) bought 0.1% of
  // energy for two more factorizations. Over the closed meshes of CGAL's
  // data set 1 instead of 3 took 0.79x the iterations, no map more than
  // 0.4% worse in L2. It also stops, a step earlier, when the gains still
  // to come, summed as a geometric series at the ratio of its last two,
  // are below `tolerance` of the excess: 0.90x the iterations over the
  // closed meshes (0.87x over the open ones), no map more than 0.3% worse.
  int newton_patience = 1;
  // And it stops without the next factorization when the gain the next
  // step would bring, predicted on the last factorization at the new
  // iterate (half of g^T H^-1 g, one solve), times newton_predicted_factor
  // is below `tolerance` of the excess: over CGAL's data set the next
  // step's gain was 1 to 5 times that prediction. Asked only after a
  // whole step whose gain was below 10 x tolerance of the excess; 0: never
  // (docs/decisions.md, "Optimizer stopping rules").
  double newton_predicted_factor = 5;
  bool slide_boundary = true;  // square: non-corner boundary vertices move along their own side (a circle stays fixed)
  // Every boundary vertex moves freely but the first of Disc::boundary(),
  // which stays (translation fixed; the rotation, the energy's one other
  // symmetry, is held by Newton's diagonal shift and SLIM's rotations):
  // an atlas chart's drawing, whose boundary is its own. slide_boundary is
  // then ignored. The placement only gives the start's boundary and the
  // rest shapes' scale. The `accept` judge must then check the boundary is
  // simple (certify_drawing without a placement): the flip-free step bound
  // keeps faces positive, not the boundary from crossing itself.
  bool free_boundary = false;
  // feed_starved_faces: at most this many rounds, each multiplying the
  // weight of the starved faces and of every face below 2/100 by
  // starved_boost (a boost of 4 took cheese.off's 179 starved faces to 4
  // in one round, L2 7.84 -> 7.89; 10 left 1 at L2 8.05).
  int starved_rounds = 3;
  double starved_boost = 4;
  // From this many unknowns on, each step's sparse Cholesky factorization
  // is CHOLMOD's supernodal one (dense blocks through whatever BLAS the
  // system has), below it the simplicial one; see docs/decisions.md.
  std::uint32_t supernodal_unknowns = 400000;
  // 2: each simplicial factorization after the first computes two disjoint
  // subtrees of the elimination tree on two threads, then the rows above
  // them (the same factor bit for bit; docs/decisions.md); 1: one thread.
  int threads = 2;
};

struct OptimizeResult {
  Drawing drawing;          // of the iterates `accept` said yes to (the start included), the one of lowest energy
  int iterations = 0;       // iterates kept
  int newton_iterations = 0;  // of them, the projected Newton steps
  bool newton_stopped_by_prediction = false;  // the last step's predicted gain ended the run (newton_predicted_factor)
  int starved_rounds = 0;     // feed_starved_faces: rounds run (the last one undone when it did not help)
  std::size_t starved_faces_fed = 0;  // draw_disc: starved faces the rounds it kept took out of starvation
  int rejected = 0;         // steps `accept` refused (each was halved and retried)
  double start_energy = 0;  // symmetric Dirichlet, per unit of surface area (4 = isometric)
  double energy = 0;
  double assemble_ms = 0, factor_ms = 0, solve_ms = 0, certify_ms = 0;  // where the time went
  // With two threads (OptimizeOptions::threads): a factorization's work,
  // estimated from its rows, in each thread's subtrees and in the rows
  // after them (shares of 1; all 0 when it ran on one thread).
  double factor_share_first = 0, factor_share_second = 0, factor_share_after = 0;
};

// Minimizes the symmetric Dirichlet energy sum_t A_t (|J_t|^2 + |J_t^-1|^2)
// (J_t the 2x2 Jacobian from the surface triangle, scaled to the placement's
// area, to its uv triangle; infinite at zero uv area) by projected Newton
// steps (each face's Hessian made positive semidefinite, symmetric_dirichlet),
// preceded, for a start above newton_below, by SLIM (Rabinovich, Poranne,
// Panozzo and Sorkine-Hornung 2017) until it crawls (newton_switch): a SLIM
// iteration fixes, per face, the weights and rotation from the SVD of J_t.
// Each iteration solves one sparse symmetric positive definite system for
// all free coordinates (pattern and order analysed once, CHOLMOD) and moves
// along its direction by the largest step that keeps every triangle
// positive along the whole segment (Smith and Schaefer 2015: each signed
// area is a quadratic in the step; 0.8 of its smallest positive root, at
// most the whole step), halved until the energy drops.
// From starts with tiny faces (a Tutte drawing squeezes protrusions
// geometrically) the plain SLIM system has weights up to 1e30 and fails or
// crawls, so iterations first work against progressive references (Liu et
// al. 2018; see progressive_bound): per face the surface triangle deformed
// part of the way to its current shape, so that the current map is within
// a factor K of it; a face's part never grows. When that phase stalls
// (its best surface energy unchanged over 4 x patience iterations), plain
// SLIM against the surface finishes; a cycle that lowered the energy by
// more than 10 x tolerance while faces were still beyond the bound starts
// another. Boundary: the placement's corners stay; with slide_boundary on a square
// every other boundary vertex keeps its side's fixed coordinate exactly and
// moves along the side (proofs/optimized_drawing.md: positive faces keep the
// order). Every kept iterate has been accepted by `accept` on its own
// doubles, so the result is certified whatever the energy did.
// Precondition: `start` is a double drawing of `disc` that `accept`
// accepts; throws InternalError otherwise. Faces of (almost) zero surface
// area get an equilateral rest shape of 1e-6 of the mean face area.
// `progress` hears "iteration N, energy E, certified" after each kept
// iterate. Cost per iteration: one sparse Cholesky factorization of 2n x 2n (n
// interior vertices) and O(F) work.
OptimizeResult optimize_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const OptimizeOptions& options, const AcceptDrawing& accept,
                                const Progress& progress = {});

// What optimize_drawing sets up before its first iteration and what
// depends on the disc and the placement alone, not on the start: the free
// coordinates, the rest shapes, the pattern of its systems, the
// fill-reducing order and CHOLMOD's symbolic analysis (a quarter of a
// second on a 90k-face disc). Prepared apart, it can be made while the
// start is drawn (draw_disc does so on a second thread). It refers to the
// disc and the placement it was prepared for, which must outlive it.
class OptimizerSystem {
 public:
  OptimizerSystem();
  OptimizerSystem(OptimizerSystem&&) noexcept;
  OptimizerSystem& operator=(OptimizerSystem&&) noexcept;
  ~OptimizerSystem();
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  friend OptimizerSystem prepare_optimizer(const Disc&, const BoundaryPlacement&, const OptimizeOptions&);
  friend OptimizeResult optimize_drawing(const Disc&, const BoundaryPlacement&, const Drawing&,
                                         const OptimizeOptions&, OptimizerSystem, const AcceptDrawing&,
                                         const Progress&);
  friend OptimizeResult optimize_drawing(const Disc&, const BoundaryPlacement&, const Drawing&,
                                         const OptimizeOptions&, const AcceptDrawing&, const Progress&);
  friend OptimizeResult feed_starved_faces(const Disc&, const BoundaryPlacement&, const Drawing&,
                                           const OptimizeOptions&, const AcceptDrawing&, const Progress&);
  friend OptimizeResult optimize_against_metric(const Disc&, const BoundaryPlacement&, const Drawing&,
                                                const std::function<std::vector<std::array<double, 3>>(const Drawing&)>&,
                                                const OptimizeOptions&, const AcceptDrawing&, const Progress&);
};

// Reads options.slide_boundary, options.supernodal_unknowns and options.threads only.
// Cost: O(F) plus the order's analysis. Thread-safe for a const disc.
OptimizerSystem prepare_optimizer(const Disc& disc, const BoundaryPlacement& placement,
                                  const OptimizeOptions& options);

// optimize_drawing on a system prepare_optimizer made for this disc and
// placement, with the same slide_boundary, supernodal_unknowns and threads (the
// other overload prepares it first). The same iterates, bit for bit.
// Throws InternalError when the system is of another disc or placement.
OptimizeResult optimize_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const OptimizeOptions& options, OptimizerSystem system,
                                const AcceptDrawing& accept, const Progress& progress = {});

// Starvation rounds from a certified, optimized drawing: while it has
// starved faces (uv share below 1/100 of their surface share, what the
// quality report counts), those and every face below 2/100 get their
// weight in the symmetric Dirichlet energy multiplied by
// options.starved_boost, and projected Newton goes on from the drawing
// (the same flip-free line search, every kept iterate accepted by
// `accept` on its own doubles); a round is kept only when it leaves
// fewer starved faces, and at most options.starved_rounds run. The
// weights only steer: the result is one of the certified iterates (the
// start when no round helped), and its energy is the surface's own.
// draw_disc runs it on the optimized map it keeps, when that map has
// starved faces (proofs/optimized_drawing.md, section 8). Same
// preconditions and errors as optimize_drawing.
OptimizeResult feed_starved_faces(const Disc& disc, const BoundaryPlacement& placement, const Drawing& optimized,
                                  const OptimizeOptions& options, const AcceptDrawing& accept,
                                  const Progress& progress = {});

// Projected Newton, as optimize_drawing's last phase, on an energy whose
// target is not the surface but another metric on the square, given per
// face as a function of the drawing: sum_t A_t (|L_t J_t|^2 + |(L_t J_t)^-1|^2),
// with J_t the face's Jacobian from its surface triangle (scaled to the
// placement's area) to its uv triangle and L_t the square root of
// metric(d)[t] = {g11, g12, g22} (symmetric positive definite; only
// G = L^T L enters the energy), d the drawing the energy is measured on.
// With metric(d)[t] another surface's metric pulled back to the square
// where d puts face t, L_t J_t is the Jacobian of the map from this
// surface to that one through the square, so this lowers the symmetric
// Dirichlet energy of that composed map (morph: B's drawing measured
// against A's; docs/morph.md). Each Newton system holds the iterate's
// metric fixed; the line search measures every trial with its own, so
// each kept step lowers the energy as a function of the drawing alone.
// The same flip-free line search, every kept iterate accepted by
// `accept`, the lowest-energy one returned; no SLIM or progressive
// phase, no starvation rounds. options.max_iterations bounds the Newton
// steps (0: none, and start_energy is the start's). The boundary moves as
// options.slide_boundary says. Throws InternalError when metric returns
// other than one entry per face, on a start `accept` refuses, or on a
// non-double start. Cost per iteration as optimize_drawing's, plus a call
// of metric per trial.
using MetricOfDrawing = std::function<std::vector<std::array<double, 3>>(const Drawing&)>;
OptimizeResult optimize_against_metric(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                       const MetricOfDrawing& metric, const OptimizeOptions& options,
                                       const AcceptDrawing& accept, const Progress& progress = {});

// The symmetric Dirichlet energy per unit area (4 = isometric) of a double
// drawing, as optimize_drawing measures its iterates: infinite when a face
// has no positive area. Cost: O(F).
double symmetric_dirichlet_energy(const Disc& disc, const BoundaryPlacement& placement, const Drawing& drawing);

// One face's symmetric Dirichlet energy f(J) = |J|^2 (1 + 1 / det(J)^2)
// at a 2x2 Jacobian J = {a, b, c, d} (row-major, det J > 0), its gradient
// in (a, b, c, d), and its Hessian made positive semidefinite, as the
// Newton phase of optimize_drawing uses them: its negative eigenvalues
// clamped at 0 from its analytic eigensystem. Of the four, three are
// positive for det J > 0 and the twist's,
// 2 - 2 (s1^-3 + s2^-3) / (s1 + s2) on vec(R90 R) / sqrt 2 (s1, s2 the
// singular values, R the rotation of J's polar decomposition, R90 the
// quarter turn), is clamped at 0 (Smith, de Goes and Kim 2019;
// proofs/optimized_drawing.md). Cost: O(1).
struct FaceEnergy {
  double energy = 0;
  std::array<double, 4> gradient{};
  std::array<double, 16> hessian{};  // row-major 4 x 4, symmetric, positive semidefinite
};
FaceEnergy symmetric_dirichlet(const std::array<double, 4>& J);
// Its gradient alone. Cost: O(1).
std::array<double, 4> symmetric_dirichlet_gradient(const std::array<double, 4>& J);

}  // namespace cutfold
