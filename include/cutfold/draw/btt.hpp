// Battista, Tamassia and Tollis (§2.2 item 4): an st-orientation, its
// visibility representation and the polyline drawing on the integer
// lattice, the bends made vertices so the drawing is straight-line again.
#pragma once

#include <cstddef>

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"

namespace cutfold {

struct BttStats {
  std::size_t grid_width = 0, grid_height = 0;  // the visibility grid: columns (dual levels) and rows (st-numbers)
  std::size_t lattice_width = 0, lattice_height = 0;  // the integer extent: 12 * 2^16 units per column, 24 * 2^16 per row
  std::size_t bends = 0;                         // polyline bends over all edges (at most two per edge)
  std::size_t subdivision_points = 0;            // points added on surface edges (bends, and their twins across the cut)
  std::size_t vertices_added = 0, triangles_added = 0;
  std::size_t steiner_points = 0;                // points added inside faces (a region fanned from each)
  int scale_exponent = 0, scale_exponent_y = 0;  // u = x / 2^scale_exponent, v = y / 2^scale_exponent_y
  bool mirrored = false;
  double ms = 0;
};

struct BttDrawing {
  Disc disc;        // the disc refined: every bend a vertex on its surface edge, every face re-triangulated
  Drawing drawing;  // a straight-line drawing of `disc` on the integer lattice ("integer lattice")
  BttStats stats;
};

// The st-numbering is the canonical ordering of the disc closed by an apex
// (as for fpp_drawing) without the apex: s and t are adjacent boundary
// vertices. Vertices become horizontal segments at y = their st-number,
// edges vertical segments at x = the longest dual path from the left outer
// face to the face on their left (Tamassia and Tollis 1986); each vertex is
// then a point on its segment and each edge a polyline of at most two bends
// (one half row above its lower end and one below its upper end). Each
// bend becomes a vertex splitting its edge: on the surface at 1/2 (and
// 3/4) of the 3D edge, shared with the edge's twin across the cut, which
// gets the same number of points (extra ones at midpoints of its own
// polyline, collinear); each face, now a polygon of at most nine vertices,
// is triangulated into triangles strictly positive both in the plane and on
// the surface (in the face's barycentric frame) by an exact search; where
// none exists, the regions a plane triangulation leaves along a side get
// one Steiner vertex each (the midpoint of two points on the surface, a
// kernel point in the plane). The boundary of the result is a simple
// polygon (not the square). Coordinates are integers below 2^52 (the
// lattice refined 2^16 times for the Steiner points), exact in doubles after
// per-axis power-of-two scaling (proofs/btt_drawing.md). Requires a disc
// whose chords were split; throws Unsupported beyond 2^25 vertices or when a
// region has no Steiner point that sees all of it, InternalError when an
// invariant fails (the orientation is not st-planar at a vertex, a face
// polygon has no positive triangulation). Cost: O(F log F).
BttDrawing btt_drawing(const Disc& disc);

}  // namespace cutfold
