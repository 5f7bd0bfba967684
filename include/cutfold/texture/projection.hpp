// The simpler mappings the paper's Figure 1 compares its method with: a
// planar projection, and Bier and Sloan's two-part mappings through an
// intermediate sphere or box (Bier & Sloan 1986, "Two-part texture
// mappings"). Baselines, not recommendations: they are generally not
// injective, and `texture --projection` writes them with an exact verdict
// that says where they fold or overlap (docs/projections.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/core/names.hpp"
#include "cutfold/core/uv_map.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

enum class Projection {
  Planar,  // orthographic onto the plane of the two widest principal axes
  Sphere,  // the ray from the centroid to the intermediate sphere, latitude and longitude
  Cube,    // each face onto the box side its normal points to, the six sides in a 3 x 2 grid
};

// "planar", "sphere", "cube".
const NameTable<Projection>& projection_names();

// The frame every projection is taken in: the surface's area-weighted
// centroid and principal axes (widest first; each axis's sign chosen so
// that the surface's third moment along it is not negative, and the third
// axis completing a right-handed frame).
struct ProjectionFrame {
  std::array<double, 3> centre{};
  std::array<std::array<double, 3>, 3> axis{};
};
ProjectionFrame projection_frame(const Surface& surface);

// The map of `surface` by projection `p`, as a file would hold it: v are
// the surface's points in mesh order, one polygon per face (its input line
// kept), vt per face corner, inside the unit square but for the sphere's
// seam.
// - planar: (x, y) along the first two axes, scaled uniformly to fit the
//   square, centred; one vt per v.
// - sphere: from the centroid, longitude around the first axis (the seam
//   where it is pi: a face across it has its corners' longitudes taken on
//   one side, so its vt pass u = 1, as a repeating texture expects) as u,
//   the polar angle from the first axis as v (v = 1 at its positive end).
//   A corner at a pole takes the mean longitude of its face's other
//   corners.
// - cube: each face goes to the box side of the dominant component of its
//   normal; its corners are projected orthographically onto that side,
//   which is fitted into its cell of a 3 x 2 grid (+x, +y, +z on the top
//   row, -x, -y, -z below), viewed from outside.
// For a surface star-shaped about its centroid with no face across a pole
// or the seam, the sphere mapping is injective; for a convex one, the
// cube mapping is (tests/texture/test_projection.cpp). Cost: O(F).
UvMap project(const Surface& surface, Projection p);

}  // namespace cutfold
