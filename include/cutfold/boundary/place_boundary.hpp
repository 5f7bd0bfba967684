// Boundary placement: where the disc's boundary goes in the plane.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cutfold/core/names.hpp"
#include "cutfold/cut/disc.hpp"

namespace cutfold {

enum class BoundaryShape { Square, Circle };
const NameTable<BoundaryShape>& boundary_shape_names();  // "square", "circle"

struct BoundaryPlacement {
  BoundaryShape shape = BoundaryShape::Square;
  // uv of each boundary vertex, in the order of Disc::boundary().
  std::vector<std::array<double, 2>> uv;
  // Square only: positions in Disc::boundary() of the vertices on the
  // corners (0,0), (1,0), (1,1), (0,1).
  std::array<std::size_t, 4> corners{};
};

// Square: the boundary vertices nearest the quarter points of arc length
// (3D edge lengths, measured from boundary()[0]) go to the four corners, in
// counter-clockwise order; the others are spread along each side by arc
// length (exact: each side's fixed coordinate is exactly 0 or 1). Circle:
// on the circle of radius 1/2 about (1/2, 1/2), angle proportional to arc
// length with every step at least 1e-6 radians, rounded to doubles; the
// rounded polygon is then strictly convex (proofs/tutte_floater.md) and
// strictly_convex_circle_placement checks it exactly before it is returned.
// Every edge counts at least 1e-9 of the mean boundary edge, so coincident
// surface points still get distinct, strictly ordered positions.
// Throws Unsupported when a square is asked for a boundary of fewer than 4
// vertices (cutfold's cuts always give at least 4: proofs/chord_free_disc.md),
// or a circle for more than pi * 1e6 vertices.
// Cost: O(boundary).
// `corners` (square only): the corners' positions in Disc::boundary(),
// increasing, instead of the quarter points (the one at the smallest
// position goes to (0, 0); the side from the last corner to the first wraps
// past boundary()[0]); InternalError when they are not increasing
// positions. The other vertices are spread by arc length as always.
// The boundary loop's arc length as the placements measure it: edge[i] the
// 3D length of boundary()[i] -> boundary()[i + 1] (total their sum); s[i]
// the length from boundary()[0] to boundary()[i] with every edge counted at
// least floor = 1e-9 of the mean edge (1 when the loop has no length), so
// coincident points get strictly increasing positions; s[n] the loop.
// Cost: O(boundary).
struct BoundaryArcLength {
  std::vector<double> edge, s;
  double total = 0, floor = 0;
};
BoundaryArcLength boundary_arc_length(const Disc& disc);

BoundaryPlacement place_boundary(const Disc& disc, BoundaryShape shape,
                                 const std::array<std::size_t, 4>* corners = nullptr);

const char* shape_name(BoundaryShape s);

// The points, in order, are in strictly convex position and wind once
// counter-clockwise about (1/2, 1/2): every turn is strictly left, every
// step strictly counter-clockwise about the centre, and exactly one step
// crosses the ray to its right. Exact (ExactPoints on the doubles). O(n).
bool strictly_convex_circle_placement(const std::vector<std::array<double, 2>>& uv);

// Square: per position in Disc::boundary(), the side it lies on (0 bottom
// v = 0, 1 right u = 1, 2 top v = 1, 3 left u = 0: side k runs from corner
// k to corner k+1), or -1 for a corner. Circle: every entry -1. Cost: O(boundary).
std::vector<int> square_sides(const BoundaryPlacement& placement);

}  // namespace cutfold
