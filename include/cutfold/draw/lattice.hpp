// Lattice drawings of a disc (§2.2 beyond Tutte): de Fraysseix, Pach and
// Pollack's shift method on the (2n-4) x (n-2) grid.
#pragma once

#include <cstdint>

#include "cutfold/cut/disc.hpp"
#include "cutfold/draw/drawing.hpp"

namespace cutfold {

struct LatticeStats {
  std::size_t grid_width = 0, grid_height = 0;  // the lattice's extent (integer units)
  int scale_exponent = 0;                       // u = lattice x / 2^scale_exponent
  int scale_exponent_y = 0;                     // v = lattice y / 2^scale_exponent_y
  bool mirrored = false;                        // x was reflected to make the drawing counter-clockwise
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

}  // namespace cutfold
