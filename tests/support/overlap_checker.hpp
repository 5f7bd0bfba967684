// Brute-force injectivity of a small uv map, sharing no code with
// cutfold's certify: every pair of faces is clipped against each other
// exactly (Sutherland-Hodgman on closed half-planes, GMP rationals); the
// map is injective iff no face has zero area, no vt serves two v, and every
// pair's intersection consists of corners the two faces share (same v,
// same uv). O(F^2): small maps only.
#pragma once

#include <gmpxx.h>

#include <array>
#include <vector>

namespace checker {

struct SmallMap {
  std::vector<std::array<mpq_class, 2>> uv;
  std::vector<std::array<int, 3>> uv_faces, v_faces;
};

bool brute_force_injective(const SmallMap& m);

}  // namespace checker

namespace checker {

// The pairs of faces of nonzero area whose interiors overlap: the exact
// intersection of the two closed triangles has positive area. Pairs with
// a zero-area face are not counted. O(F^2): small maps only.
std::size_t brute_force_overlapping_pairs(const SmallMap& m);

}  // namespace checker
