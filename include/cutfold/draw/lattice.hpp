// Lattice drawings of a disc (§2.2 beyond Tutte): de Fraysseix, Pach and
// Pollack's shift method on the (2n-4) x (n-2) grid, and Schnyder's
// drawing (uniform or area-weighted) on the W x W grid.
#pragma once

#include <cstdint>

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"

namespace cutfold {

struct LatticeStats {
  std::size_t grid_width = 0, grid_height = 0;  // the lattice's extent (integer units)
  int scale_exponent = 0;                       // u = lattice x / 2^scale_exponent
  int scale_exponent_y = 0;                     // v = lattice y / 2^scale_exponent_y
  bool mirrored = false;                        // x was reflected to make the drawing counter-clockwise
  std::uint64_t total_weight = 0;               // Schnyder: W, the sum of the face weights (the grid is W x W)
  double ordering_ms = 0, drawing_ms = 0;
};

// de Fraysseix-Pach-Pollack (1990) on the disc closed into a triangulated
// sphere: one apex joined to every boundary vertex (with chords split the
// apex adds no double edge: proofs/lattice_drawings.md), the embedding
// the disc's own rotation system with the apex inserted after each boundary
// vertex's predecessor, never one recomputed by a planarity test. The
// canonical ordering starts at the apex (Boost's planar_canonical_ordering
// starts at vertex 0), so the outer face is an apex triangle; the drawing is
// Boost's chrobak_payne_straight_line_drawing (the shift method with
// Chrobak and Payne's linear-time offsets). The apex is then dropped: the
// disc is drawn with its boundary a simple polygon (not convex in general)
// inside the lattice. Coordinates are integers below 2n; x and y divided
// each by the least power of two not below their extent, they are exact
// doubles in [0, 1] (an axis scaling keeps the embedding)
// (and exact float32 below 2^24 vertices). Arithmetic "integer lattice".
// Requires a disc whose chords were split (split_chords); throws
// Unsupported for more than 2^25 vertices. Cost: O(n) plus Boost's O(n)
// ordering and drawing (which hold the embedding: about 2.6 GB at 1e6
// vertices, per Boost's implementation).
Drawing fpp_drawing(const Disc& disc, LatticeStats* stats = nullptr);

enum class SchnyderWeights {
  Vertices, // Schnyder's (1990) vertex counting on the (n - 2) x (n - 2) grid (`--drawing schnyder`)
  Faces,    // every face weighs 1: Felsner's face-counting drawing on the W x W grid, W = 2n - 5
  Area,     // a disc face weighs the mean of its share of the faces and of the surface's area, in units of 2^-20
            // (at least 1), apex faces 1. Pure area shares starve the faces of small regions (measured: more
            // starved faces than uniform weights on 6 of 6 meshes); the mean lowers L2 stretch and area
            // distortion below uniform weights' on 8 of 8 (docs/benchmarks.md, the drawings)
};

// Schnyder's drawing (Schnyder 1990; weighted: Dhandapani 2010, Felsner's
// face counting) of the same closed sphere as fpp_drawing: the Schnyder
// wood of the canonical ordering (v_k points to the ends of its contour run
// in trees T1 and T2, the run's inner vertices point to v_k in T3); every
// inner vertex placed at the barycentre of the outer triangle a1 = (0, 0),
// a2 = (W, 0), a3 = (0, W) weighted by the face weights of its three
// regions (each bounded by its paths in two trees), summed in linear time
// through the angle labelling (each face's angle labelled i is at one
// vertex; a region's weight is the labelled weight of the subtrees hanging
// from its boundary paths: proofs/lattice_drawings.md). Any positive face
// weights give a planar straight-line drawing (Dhandapani; Felsner), so
// area weights make a face's drawn area follow its area on the surface.
// Vertices: Schnyder's vertex counting instead, v_i = |R_i(v)| -
// |P_(i-1)(v)| (the vertices of the closed region, from its face count and
// its two boundary paths by Euler's formula, minus those of v's path in
// T_(i-1)), summing to n - 1, over the outer vertices a_1 = (n - 2, 1, 0),
// a_2 = (0, n - 2, 1), a_3 = (1, 0, n - 2): the (n - 2) x (n - 2) grid.
// Coordinates are integers at most W (area weights: W <= max(2^20, 16n)
// rounded up to a power of two; vertex counting: n - 2), exact in doubles after the
// power-of-two scaling of fpp_drawing; the apex is dropped. Arithmetic
// "integer lattice". Throws Unsupported beyond 2^25 vertices, InternalError
// when an invariant of the wood fails (a face without the three labels, a
// vertex whose regions do not sum to W). Cost: O(n log n) (one sort of the
// rotation's directed edges) plus Boost's O(n) canonical ordering.
Drawing schnyder_drawing(const Disc& disc, SchnyderWeights weights = SchnyderWeights::Vertices,
                         LatticeStats* stats = nullptr);

}  // namespace cutfold
