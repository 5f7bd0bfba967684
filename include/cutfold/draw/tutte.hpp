// tutte_drawing: §2.2 item 1, with the paper's relaxation weights as an option.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/core/names.hpp"

namespace cutfold {

enum class TutteWeights {
  Uniform,  // every edge weight 1: each interior vertex at the centroid of its neighbours (Tutte)
  Length,   // spring strength proportional to the 3D edge length (the paper's relaxation remark)
  MeanValue,  // Floater's mean value weights (2003): positive, not symmetric; LU
  Stretch,    // mean value weights reweighted to reduce L2 stretch (Yoshizawa, Belyaev, Seidel 2004), up to 6 rounds
  StretchOnce,  // the same, one round: the optimizer's default start (docs/decisions.md)
};

const char* weights_name(TutteWeights w);
const NameTable<TutteWeights>& tutte_weights_names();  // "uniform", "length", "mean-value", "stretch", "stretch-once"

struct TutteStats {
  std::size_t interior_vertices = 0;
  std::size_t nonzeros = 0;
  double max_residual = 0;  // max over interior vertices of |sum_j w_ij (x_i - x_j)| / sum_j w_ij, in doubles
};

// Fixes the boundary where `placement` says and puts every interior vertex
// at the weighted mean of its neighbours: L x = b with L the weighted
// Laplacian restricted to interior vertices. All weights are positive (a
// weight is at least 1e-12 of its row's mean). Uniform and length weights
// make L symmetric positive definite: Eigen's SimplicialLLT (AMD ordering);
// mean value and stretch weights are not symmetric: SuiteSparse's UMFPACK
// LU. One factorization serves both coordinates. Stretch weights run
// up to 6 reweighting rounds, each a new factorization.
// Theorem relied on (Tutte 1963; Floater 2003; proofs/tutte_floater.md):
// with positive weights, a convex boundary polygon and no interior edge with
// both ends on one side of it, the exact solution is an embedding. The
// solution computed here is in doubles: that it is one is decided by
// certify_drawing, never assumed. Throws InternalError if the factorization
// fails (impossible for a connected disc with positive weights).
// Cost: one sparse Cholesky factorization of an n x n matrix, n interior vertices.
//
// `order` carries a fill-reducing elimination order from one disc to the
// next cut from the same surface (the augmentation draws a disc per round,
// each cut containing the last): empty, it is filled with the order AMD
// chose here, by surface vertex; filled, the interior vertices are
// eliminated in it instead of a new AMD ordering (about 40% of the
// symmetric factorization's time). Eliminating a subset of the vertices in
// the order restricted to them creates no fill that the full order did not,
// so the order stays good while the cut grows. Symmetric weights only (the
// others ignore it); the drawing differs from a fresh order's only by
// rounding.
struct TutteOrder {
  std::vector<std::uint32_t> rank;  // per mesh vertex: its position in the order, UINT32_MAX if it had none
};
Drawing tutte_drawing(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights,
                      TutteStats* stats = nullptr, TutteOrder* order = nullptr);

struct RefineStats {
  int bits = 0;             // MPFR precision of the iterate
  int iterations = 0;       // refinement steps taken
  long final_residual_exponent = 0;  // max |residual| < 2^this, relative to the weights
};

// The Tutte system factored once, for the double solve and for the
// precision ladder's refinement rungs (proofs/precision_ladder.md).
// Spring relaxation (§2.2 item 3) on a Tutte system: Gauss-Seidel sweeps,
// each interior vertex moved to the weighted mean of its neighbours (the
// equilibrium of zero-rest-length springs of stiffness w_ij), the boundary
// fixed. Stopping rule: a sweep that moves no vertex by more than
// `tolerance` (in the square's units), or max_sweeps. Every check_every
// sweeps, and at the stop, the current drawing is offered to `accept`; the
// last accepted one is returned (the start if none is), so a relaxed
// drawing that fails to certify is never returned.
struct RelaxOptions {
  int max_sweeps = 5000;     // Gauss-Seidel sweeps at most
  int check_every = 250;     // sweeps between certified checkpoints
  double tolerance = 1e-12;  // the stop: largest move in one sweep
};

struct RelaxStats {
  int sweeps = 0;
  int checkpoints = 0, rejected = 0;  // drawings offered to accept, and refused
  double last_move = 0;               // largest move in the last sweep
  bool converged = false;             // stopped by the tolerance, not by max_sweeps
};

class TutteSolver {
 public:
  TutteSolver(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights,
              TutteOrder* order = nullptr);
  // The system whose weights are the mean value coordinates of `target`,
  // a double drawing of the disc (Floater, "Mean value coordinates",
  // 2003): at each interior vertex whose triangles are all positive in
  // `target`, its coordinates among its neighbours there (all positive,
  // and `target` solves the row); at the others, the surface's mean value
  // weights. The boundary is fixed where `target` has it. The solution is
  // `target` (up to rounding) where `target` is an embedding and
  // nothing folds; a fold is replaced by the convex-combination drawing
  // round it. With the boundary on a convex polygon and no interior edge
  // along a side, the exact solution is an embedding, as for any positive
  // weights (proofs/tutte_floater.md, proofs/multilevel_start.md §3).
  // `surface_rows`: the vertices of the
  // second kind. Cost: one sparse LU factorization (UMFPACK).
  TutteSolver(const Disc& disc, const Drawing& target, std::size_t* surface_rows = nullptr);
  ~TutteSolver();
  TutteSolver(const TutteSolver&) = delete;
  TutteSolver& operator=(const TutteSolver&) = delete;

  // As tutte_drawing.
  Drawing solve_double(TutteStats* stats = nullptr);

  // Iterative refinement of `start` (a drawing of the same system) in MPFR
  // at `bits` of precision: the residual b - Lx is evaluated in MPFR (the
  // weights and boundary values are doubles, held exactly), scaled to
  // double range, corrected through the double factorization, and added in
  // MPFR; it stops when the residual is below 2^(8 - bits) of the weights
  // or stops shrinking. Converges while cond(L) * 2^-53 < 1; the
  // certificate, not this, decides whether the result is an embedding.
  // Cost per step: O(nonzeros) MPFR operations and one double back-solve.
  Drawing refine(const Drawing& start, int bits, RefineStats* stats = nullptr);

  // The ladder's last rung: the exact rational solution of the same system
  // (weights and boundary values are doubles, taken exactly; rows scaled to
  // integers), by solve_exact, then rounded to dyadics at
  // 2 * log2(denominator) + 16 bits. By Tutte's and Floater's theorems the
  // exact solution is an embedding whose face areas are nonzero multiples
  // of 1 / (2 D^2), so the rounding keeps every sign
  // (proofs/precision_ladder.md); the certificate still decides.
  // Throws InternalError if the exact solver's own check fails.
  Drawing exact_drawing(std::size_t* lifting_steps = nullptr);

  // Spring relaxation of this system from `start` (RelaxOptions). Its
  // fixed point is this system's solution, a Tutte drawing (Floater's
  // theorem); Gauss-Seidel converges to it because the matrix is an
  // irreducibly diagonally dominant M-matrix. Cost per sweep: O(nonzeros).
  Drawing relax(const Drawing& start, const RelaxOptions& options, const AcceptDrawing& accept,
                RelaxStats* stats = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cutfold
