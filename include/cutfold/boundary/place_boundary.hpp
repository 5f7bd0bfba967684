// Boundary placement: where the disc's boundary goes in the plane.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cutfold/cut/disc.hpp"

namespace cutfold {

enum class BoundaryShape { Square, Circle };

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
// length. Circle: on the circle of radius 1/2 about (1/2, 1/2), angle
// proportional to arc length. Every edge counts at least 1e-9 of the mean
// boundary edge, so coincident surface points still get distinct, strictly
// ordered positions. Both polygons are convex and counter-clockwise by
// construction; the certificate checks the rounded numbers.
// Throws Unsupported when a square is asked for a boundary of fewer than 4
// vertices (cutfold's cuts always give at least 4: proofs/chord_free_disc.md).
// Cost: O(boundary).
BoundaryPlacement place_boundary(const Disc& disc, BoundaryShape shape);

const char* shape_name(BoundaryShape s);

// Square: per position in Disc::boundary(), the side it lies on (0 bottom
// v = 0, 1 right u = 1, 2 top v = 1, 3 left u = 0: side k runs from corner
// k to corner k+1), or -1 for a corner. Circle: every entry -1. Cost: O(boundary).
std::vector<int> square_sides(const BoundaryPlacement& placement);

}  // namespace cutfold
