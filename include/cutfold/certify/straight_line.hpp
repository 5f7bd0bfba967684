// An exact check that a straight-line drawing of a graph is plane.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cutfold {

struct StraightLineVerdict {
  bool plane = false;
  std::string problem;  // the first two edges that meet, or two vertices at one point
};

// No two vertices at one point, no two edges meeting except at a shared
// end, no vertex inside an edge: decided exactly on the doubles given (CGAL
// Epick predicates; candidate pairs from box_self_intersection_d on closed
// boxes). Integer drawings below 2^53 are held exactly. Unlike Boost 1.74's
// is_straight_line_drawing, which decides with doubles and a 1e-6
// tolerance, it never rejects a valid drawing or accepts an invalid one.
// Cost: O(E log E + k), k the number of box pairs.
StraightLineVerdict check_straight_line_drawing(const std::vector<std::array<double, 2>>& positions,
                                              const std::vector<std::array<std::uint32_t, 2>>& edges);

}  // namespace cutfold
