// The distortion-aware cut: Gu, Gortler and Hoppe's augmentation (2002,
// section 3.2) of a short-loops cut. A stage above draw, since it scores
// each cut by drawing it: cut -> open -> place -> Tutte -> measure, repeated.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/core/progress.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/draw/tutte.hpp"

namespace cutfold {

// While the Tutte drawing's starved faces (else, when they stay, its L2
// stretch) drop by more than `margin`, add the shortest path from the
// vertex of worst stretch to the cut.
struct AugmentOptions {
  bool enabled = true;
  int max_paths = 32;     // paths tried at most
  double margin = 0.03;   // a path counts as a gain when it lowers the starved faces (or L2) by at least this fraction
  int patience = 3;       // stop after this many paths in a row without a gain (at least 1); the best cut is kept
  // The drawing that scores each cut: uniform (one sparse Cholesky
  // factorization; protrusions shrink geometrically in it, which is what
  // the augmentation looks for).
  TutteWeights weights = TutteWeights::Uniform;
};

// One round of the augmentation.
struct AugmentRound {
  std::uint32_t from_vertex = 0;  // input vertex the path starts at
  std::size_t seam_edges = 0;     // the cut's seams after adding it
  double seam_length = 0;
  double l2_stretch = 0;          // of the Tutte drawing on the new cut
  std::size_t degenerate_faces = 0;
  bool kept = false;
  std::size_t starved_faces = 0;  // of that drawing: the score's first criterion
};

// How each cut is opened and placed to be scored, as the map will be
// (place_disc's arguments).
struct AugmentPlacement {
  BoundaryShape shape = BoundaryShape::Square;
  bool corners_for_chords = true;
  bool drawing_keeps_chords = true;
};

// Per mesh vertex: the largest L2 stretch (vertex_stretch) of its disc
// copies in the drawing `uv` of `disc`, where it is an extremity as seen
// from the cut (a local maximum of `distance`, the distance to the cut),
// and -1 elsewhere: the candidates a path to the cut may start from.
// Cost: O(F).
std::vector<double> extremity_stretch(const ConnectedMesh& mesh, const Disc& disc,
                                      const std::vector<std::array<double, 2>>& uv,
                                      const std::vector<double>& distance);

// Stretches beyond this tie (infinite ones included, where doubles lost a
// face): the surface is hopelessly squeezed there either way.
constexpr double kHopelessStretch = 1e3;

// Stretches within this relative distance of the worst tie: symmetric
// extremities (a cube's corners) have the same stretch up to the
// drawing's rounding.
constexpr double kStretchTie = 1e-9;

// The vertex of worst extremity_stretch, ties (stretches beyond
// kHopelessStretch, or within kStretchTie of the worst) going to the
// farthest from the cut, then to the lowest index. Cost: O(V).
std::uint32_t worst_extremity(const std::vector<double>& worst, const std::vector<double>& distance);

// Draws `cut` (uniform Tutte by default), finds the vertex of worst stretch
// among the surface's extremities as seen from the cut (local maxima of the
// distance to it), adds its shortest path to the cut (extend_cut), draws
// again; keeps the new cut while it lowers the score by the margin, and
// stops after `patience` paths in a row without a gain or max_paths in
// all. Returns the best cut; `rounds` gets every path tried, in order,
// those kept with the best cut marked. threads > 1: each round searches
// the paths to its cut on a second thread while the disc is drawn (the
// same cut). `progress` hears one line per path. Cost per round: one
// Dijkstra over the mesh and one Tutte solve.
CutGraph augment_cut(const ConnectedMesh& mesh, CutGraph cut, const AugmentPlacement& placement,
                     const AugmentOptions& options, int threads, std::vector<AugmentRound>& rounds,
                     const Progress& progress = {});

}  // namespace cutfold
