// untangle_drawing: moves the interior vertices of a drawing whose
// triangles are not all positive (flipped or collapsed in doubles) until
// every triangle is positive and the caller's exact certificate accepts it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/core/progress.hpp"
#include "cutfold/draw/optimize.hpp"

namespace cutfold {

struct UntangleOptions {
  int max_rounds = 20;  // rounds of the regularization schedule (each a projected Newton minimization)
  int max_steps = 80;   // Newton steps per round at most
  // A round ends at the first Newton step that lowers its energy by less
  // than this fraction. The steps converge linearly there (on turbine.off
  // from 1e-3 to 1e-6 took 35 of its 80 steps) and the optimizer that
  // follows moves the vertices again anyway.
  double tolerance = 1e-3;
  std::uint32_t supernodal_unknowns = 400000;  // as OptimizeOptions::supernodal_unknowns
  int threads = 2;  // as OptimizeOptions::threads
  int patience = 10;    // stop after this many rounds in a row without fewer non-positive triangles
  // Rounds to go on after the first accepted drawing, each result judged
  // and the last accepted one kept, while a round lowers the energy by
  // more than 1%: the energy is then a distortion measure, and its
  // minimizer a start for the optimizer when Tutte's drawing is too
  // degenerate for it (0: stop at the first accepted drawing).
  int polish_rounds = 0;
  // Per disc vertex, whether it may move (the boundary never does); empty:
  // every interior vertex. With a mask, only the faces with a movable
  // vertex enter the energy and the count of non-positive triangles: a
  // local repair, whose systems are the region's.
  std::vector<char> movable;
};

struct UntangleResult {
  Drawing drawing;          // the accepted drawing, or the last iterate when none was accepted
  bool untangled = false;   // `accept` said yes to `drawing`
  int rounds = 0, steps = 0, evaluations = 0;
  int polished = 0;         // rounds after the first accepted drawing whose result was accepted and kept
  std::size_t start_nonpositive = 0;  // triangles of non-positive area (in doubles) in the start
  double ms = 0;
};

// Minimizes, over the interior vertices (the boundary stays where `start`
// has it), the regularized energy of Garanzha, Kaporin, Kudryavtseva,
// Protais, Ray and Sokolov ("Foldover-free maps in 50 lines of code",
// 2021): per face, with J the Jacobian from the flattened surface triangle
// (scaled to the placement's area) and d = det J,
//     A_t (|J|^2 + d^2 + 1) / (2 chi(d, eps)),  chi(d, eps) = (d + sqrt(eps^2 + d^2)) / 2,
// finite and smooth for every d, so folded and collapsed triangles have a
// gradient that unfolds them; eps shrinks from round to round by the
// paper's schedule (mu = (1 - sigma) chi(d_min, eps), sigma the round's
// relative gain, at least 0.1; eps' = 2 sqrt(mu (mu - d_min)) while
// d_min < mu, else all but 0),
// so the energy tends to the barrier (|J|^2 + d^2 + 1) / (2 d). Each round
// is a projected Newton minimization (each face's Hessian block made
// positive semidefinite) with a backtracking (Armijo) line search, ended by
// `tolerance`; after each round with every d > 0 in doubles, `accept`
// judges the drawing on its own doubles; it gives up after `patience` rounds in a row that did not
// lower the number of non-positive triangles. Nothing here is trusted: the certificate is what makes the
// result a bijection (proofs/optimized_drawing.md). Precondition: `start` is
// a double drawing of `disc` (InternalError otherwise). Cost: O(F) per
// evaluation, at most max_rounds * max_steps * (a few) evaluations, one
// certificate per round whose doubles are all positive. `progress` hears
// "round R, S Newton steps, B triangles not yet positive" after each round.
UntangleResult untangle_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const UntangleOptions& options, const AcceptDrawing& accept,
                                const Progress& progress = {});

// One face's regularized energy (|J|^2 + det(J)^2 + 1) / (2 chi(det J, eps))
// at a 2x2 Jacobian J = {a, b, c, d} (row-major, any sign of det J), its
// gradient in (a, b, c, d), and its Hessian with every negative eigenvalue
// clamped at 0, from the energy's analytic eigensystem (twist, flip and a
// 2x2 scaling block; proofs/optimized_drawing.md section 7), as
// untangle_drawing uses them. Cost: O(1).
FaceEnergy untangling_energy(const std::array<double, 4>& J, double eps);

}  // namespace cutfold
