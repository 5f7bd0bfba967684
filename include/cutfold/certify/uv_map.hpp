// certify_uv_map: an exact verdict on any UV map (cutfold certify).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/io/read_uv_map.hpp"

namespace cutfold {

struct ChartReport {
  std::size_t faces = 0;
  std::size_t uv_vertices = 0;
  std::size_t flipped = 0;      // faces against the chart's majority orientation
  std::size_t zero_area = 0;
  bool counter_clockwise = true; // the chart's majority orientation
  bool is_disc = false;          // edges with at most 2 faces, connected, V - E + F = 1, one boundary loop
  std::size_t boundary_loops = 0;
  long euler_characteristic = 0;
  bool boundary_simple = false;  // its boundary edges meet only at shared ends
};

struct UvMapVerdict {
  bool injective = false;
  std::string arithmetic;        // "double" or "dyadic (exact side file)"
  std::vector<ChartReport> charts;
  std::vector<std::uint32_t> chart_of_face;
  std::size_t zero_area = 0, flipped = 0;
  std::size_t overlapping_pairs = 0;        // pairs of faces whose images meet beyond their shared corners
  std::size_t overlapping_chart_pairs = 0;  // of those, pairs in different charts
  std::size_t shared_uv_conflicts = 0;      // a vt used with two different v
  std::vector<std::array<std::uint32_t, 2>> overlap_witnesses;  // the first 32 face pairs
  std::vector<std::uint32_t> bad_faces;     // the first 64 zero-area or flipped faces
};

// Decides exactly whether the map from the surface (faces glued by v
// indices) to the plane given by vt is injective. A face of zero area is a
// failure; every other pair of faces whose closed images meet anywhere but
// in the convex hull of their shared vt corners is a failure (found by CGAL
// box_self_intersection_d on the faces' boxes and exact tests: every edge
// pair, every corner in the other face); a vt used by two different v
// glues two surface points onto one. A mirrored chart is injective and is
// reported with counter_clockwise = false. Numbers: the doubles, or the
// side file's dyadics when present (proofs/uv_injectivity.md).
// Cost: O(F log F + k), k the pairs of overlapping boxes.
UvMapVerdict certify_uv_map(const UvMap& map);

}  // namespace cutfold
