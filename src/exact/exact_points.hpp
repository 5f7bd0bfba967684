// Internal: exact predicates over an indexed set of points, on the two number
// types cutfold certifies (doubles through CGAL's filtered exact Epick
// predicates; dyadics through FixedPointSet). Used by the graph stage's
// drawing-order check and by certify_uv_map.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/exact/dyadic.hpp"

namespace cutfold {

struct DoublePoints {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const std::vector<std::array<double, 2>>& p;
  int orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    return static_cast<int>(
        CGAL::orientation(K::Point_2(p[a][0], p[a][1]), K::Point_2(p[b][0], p[b][1]), K::Point_2(p[c][0], p[c][1])));
  }
  int cmp_x(std::uint32_t a, std::uint32_t b) const { return (p[a][0] > p[b][0]) - (p[a][0] < p[b][0]); }
  int cmp_y(std::uint32_t a, std::uint32_t b) const { return (p[a][1] > p[b][1]) - (p[a][1] < p[b][1]); }
};

struct FixedPoints {
  const FixedPointSet& p;
  int orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const { return p.orientation(a, b, c); }
  int cmp_x(std::uint32_t a, std::uint32_t b) const { return p.compare_x(a, b); }
  int cmp_y(std::uint32_t a, std::uint32_t b) const { return p.compare_y(a, b); }
};

}  // namespace cutfold
