// certify_drawing: the exact bijectivity certificate (the one promise: no
// uncertified map leaves; docs/how-it-works.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"

namespace cutfold {

struct Certificate {
  bool bijective = false;           // all faces positive and the boundary simple and counter-clockwise
  std::string arithmetic;           // the number type of the coordinates checked ("double")
  std::string predicate;            // how the signs were decided
  std::size_t faces_checked = 0;
  std::size_t positive = 0, zero_area = 0, flipped = 0;
  std::vector<std::uint32_t> bad_faces;  // the first (up to 16) zero-area or flipped disc faces
  std::size_t boundary_vertices = 0;
  bool boundary_simple = false;
  bool boundary_ccw = false;
  std::string boundary_problem;     // empty, or the first witness: which boundary edges meet
  // With a placement: every boundary vertex where the placement allows
  // (square: corners on their corners, every other vertex on its own side
  // with that side's coordinate exactly 0 or 1 and the other strictly
  // between; circle: exactly placed).
  // With a simple boundary this makes the polygon the square itself.
  bool placement_checked = false;
  bool boundary_on_placement = false;
};

// Decides, exactly on the numbers in `drawing` (its exact_uv when present,
// else its doubles), that the piecewise linear
// map from the disc to the plane is a homeomorphism onto the closed region
// bounded by the boundary polygon: every face is strictly positively
// oriented (orient2d > 0) and the boundary polygon is simple and
// counter-clockwise. Soundness: proofs/certificate_soundness.md. Face signs
// come from CGAL's Epick orient2d, exact for double input (a filtered
// interval test, falling back to exact arithmetic), or for big floats from
// FixedPointSet in GMP integers. The boundary always holds doubles. Simplicity: every pair of
// boundary edges whose bounding boxes meet (CGAL box_intersection_d) is
// tested with exact predicates; neighbours may only share their common end.
// Cost: O(F + B log B + k), k the number of box pairs.
// With `placement`, the boundary must also lie on it as described above
// (proofs/optimized_drawing.md), which makes the image the unit square.
Certificate certify_drawing(const Disc& disc, const Drawing& drawing, const BoundaryPlacement* placement = nullptr);

}  // namespace cutfold
