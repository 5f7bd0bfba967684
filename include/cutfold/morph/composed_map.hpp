// Lowering the distortion of the composed map A -> square -> B of a
// seamless morph: with both boundaries fixed by the consistent cut, B's
// drawing is optimized against A's metric pulled back to the square
// (draw/optimize.hpp, optimize_against_metric), every kept iterate
// certified as B's bijective drawing (proofs/optimized_drawing.md section 9;
// the seams stay: proofs/seamless_correspondence.md, "After placement").
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/pipeline.hpp"

namespace cutfold {

struct ComposedOptions {
  // Newton steps at most (each one factorization of B's system; the
  // optimizer's own rules stop most runs earlier); 0: B's drawing stays as
  // unfold made it.
  int iterations = 30;
};

struct ComposedOptimization {
  bool ran = false;
  int iterations = 0;            // Newton steps kept
  int samples_per_face = 0;      // points of each B face where A's metric is sampled
  // The symmetric Dirichlet energy of B's drawing against A's sampled
  // metric, per unit area (4: the composed map is an isometry), of B's
  // drawing as unfold made it and of the one kept.
  double start_energy = 0, energy = 0;
  bool kept = false;             // B's drawing was replaced
  double ms = 0;
};

// What a surface induces on the square through its drawing, per face: the
// metric G = J^T J as {g11, g12, g22} (J the Jacobian of the affine map
// from the face's uv triangle to its surface triangle) and the face's area
// in the square ({0, 0, 0, 0} for a face of zero uv area); and the
// surface's and the square's areas, summed over the faces. Shared by the
// composed map's measure (morph) and its optimizer. Cost: O(F).
struct DrawingMetrics {
  std::vector<std::array<double, 4>> face;
  double surface_area = 0, square_area = 0;
};
DrawingMetrics drawing_metrics(const Disc& disc, const Drawing& drawing);

// Projected Newton on B's symmetric Dirichlet energy against A's metric
// pulled back to the square (optimize_against_metric): the energy of the
// map from B to A through the square, weighted by B's area. A's metric on
// its drawing's face f is G = J^T J (drawing_metrics), A scaled so that its
// area is the square's; the field used is continuous: per vertex of A's
// drawing the mean of G over its faces (weighted by their areas in the
// square), linear on each face. Each face of B's drawing takes the mean of
// the field over s^2 points of it (the centroids of its regular
// subdivision; s about sqrt(F_a / F_b), 1 to 6), each found on a bucket grid
// of A's drawing in doubles (the metric only steers the optimizer; a point
// no face holds takes the nearest face of its cell). Every boundary vertex
// stays (the seams stay where the consistent placement put them); every
// kept iterate is certified (certify_drawing on B's disc and placement).
// When it lowered the energy, replace_drawing(b, ...) puts the result in
// and measures it again (certificate, float32, quality). Requires both
// drawings certified, in doubles, B's on a square; otherwise nothing runs
// (ran is false).
ComposedOptimization lower_composed_distortion(const UnfoldResult& a, UnfoldResult& b, const ComposedOptions& options,
                                               const UnfoldOptions& unfold_options);

}  // namespace cutfold
