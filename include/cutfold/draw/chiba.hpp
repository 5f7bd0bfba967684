// Chiba, Yamanouchi and Nishizeki (1984): the convex drawing of a
// triangulated disc with its boundary prescribed as a convex polygon
// (§2.2 item 2), exact.
#pragma once

#include <cstddef>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"

namespace cutfold {

struct ChibaStats {
  std::size_t removed = 0;     // corners removed (one step of the algorithm each)
  std::size_t depth = 0;       // the longest chain of placements, each inside the triangle of an earlier one
  std::size_t max_bits = 0;    // the widest mantissa of a coordinate (bits)
  long min_exponent = 0;       // the smallest binary exponent of a coordinate (u = mantissa * 2^exponent)
  bool exact_doubles = false;  // every coordinate is an exact double (the drawing is returned as doubles)
  double peel_ms = 0;  // the combinatorial peeling (linear), within ms
  double ms = 0;       // all of it, with the exact arc placements (whose numbers grow with the depth)
};

// The drawing of Chiba, Yamanouchi and Nishizeki on the disc's own convex
// boundary placement (the square or the circle), in its peeling form: while
// some vertex is not placed, remove a corner v of the current outer cycle
// (a strictly convex vertex) that has no chord; its neighbours inside the
// cycle, which join the cycle between v's two cycle neighbours a and b, are
// placed on the quadratic Bezier arc from a to b with control point v (a
// strictly convex chain inside the triangle a v b, at parameters j/2^m).
// Every coordinate is dyadic: exact, with about 2m + 2 more bits per level
// of placement depth (a few bits per level on meshes, so the mantissas grow
// linearly with the depth and the smallest faces shrink geometrically with
// it, as Chiba's drawings do). Corners are taken first in, first out, which
// keeps the depth near the disc's number of vertex layers.
// Why it is a planar straight-line drawing with that boundary (Thomassen's
// extension theorem; proofs/chiba_drawing.md): a convex placement of a
// triangulated disc extends iff no chord joins two vertices of one side of
// the polygon, and each step keeps that so. Throws Unsupported naming the
// vertices when the placement is not convex or a chord joins two vertices
// of one side (no convex drawing extends it; the chords of cutfold's discs
// are split, so they never do). Returns the doubles when every coordinate
// is one ("double"), else the exact dyadic coordinates with their nearest
// doubles ("bigfloat", bits the widest mantissa). Cost: the peeling O(F)
// (which vertices are corners is combinatorial), then one exact placement
// per vertex on numbers of O(depth) bits.
Drawing chiba_drawing(const Disc& disc, const BoundaryPlacement& placement, ChibaStats* stats = nullptr);

}  // namespace cutfold
