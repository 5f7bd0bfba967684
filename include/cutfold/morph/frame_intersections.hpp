// The self-intersections of a frame: information for the morph report (a
// morph between differently posed objects may pass through itself; that is
// not a fault of the correspondence).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace cutfold {

// The number of pairs of triangles that intersect other than in a shared
// vertex or edge (CGAL's Polygon_mesh_processing::self_intersections on an
// exact-predicates kernel, the triangles given as a closed manifold mesh),
// counted up to `most` pairs (then `most` is returned and `capped` set).
// Cost: O(T log T + pairs found) box intersections.
struct FrameIntersections {
  std::size_t pairs = 0;
  bool capped = false;
  double ms = 0;
};
FrameIntersections frame_self_intersections(const std::vector<std::array<double, 3>>& points,
                                            const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                            std::size_t most = 1000000);

}  // namespace cutfold
