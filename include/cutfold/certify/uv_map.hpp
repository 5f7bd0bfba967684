// certify_uv_map: an exact verdict on any UV map (cutfold certify).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/core/uv_map.hpp"
#include "cutfold/exact/dyadic.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {

struct ChartReport {
  std::size_t faces = 0;         // polygons
  std::size_t uv_vertices = 0;
  std::size_t flipped = 0;       // triangles against the chart's majority orientation
  std::size_t zero_area = 0;     // triangles of zero area
  bool counter_clockwise = true; // the majority orientation of its triangles; a tie counts as counter-clockwise
  bool is_disc = false;          // edges with at most 2 faces, connected, V - E + F = 1, one boundary loop
  std::size_t boundary_loops = 0;
  long euler_characteristic = 0;
  bool boundary_simple = false;  // its boundary edges meet only at shared ends
  double area = 0;               // uv area (doubles, approximate: for reports only)
};

// Two charts whose faces overlap (interiors meet), or one chart folded
// over itself (a == b).
struct ChartOverlap {
  std::uint32_t a = 0, b = 0;    // chart ids, a <= b
  std::size_t face_pairs = 0;    // pairs of polygons, one of a and one of b, whose interiors overlap
  double area = 0;               // uv area of the overlap (doubles, approximate; a sum over triangle pairs)
};

struct UvMapVerdict {
  bool injective = false;
  std::string arithmetic;        // "double" or "dyadic (exact side file)"
  std::vector<ChartReport> charts;
  std::vector<std::uint32_t> chart_of_face;  // per polygon
  // The triangles checked: simple polygons split by ear clipping on the
  // exact uv (proofs/uv_injectivity.md), others by a fan.
  std::vector<std::array<std::uint32_t, 3>> triangle_uv, triangle_v;
  std::vector<std::uint32_t> triangle_polygon;
  std::size_t zero_area = 0, flipped = 0;    // triangles
  std::size_t not_simple_polygons = 0;       // polygons of 4+ corners whose uv polygon is not simple
  // Pairs of polygons whose closed uv images meet beyond the hull of their
  // shared corners (a shared corner: one v drawn at one point), split into:
  std::size_t overlapping_pairs = 0;         // their interiors overlap
  std::size_t touching_pairs = 0;            // they only touch (at points or along segments)
  std::size_t touching_same_point_pairs = 0; // of those, pairs touching only where corners of equal 3D position
                                             // (distinct v, e.g. unwelded duplicates) meet at one uv point
  std::size_t overlapping_chart_pairs = 0;   // pairs of distinct charts with overlapping faces
  std::size_t touching_chart_pairs = 0;      // pairs of distinct charts that touch but do not overlap
  std::size_t shared_uv_conflicts = 0;       // vt used by more than one v (counted once per vt)
  std::vector<ChartOverlap> chart_overlaps;  // every chart pair with overlapping faces, largest area first
  // The pair search stopped at the cap (certify_uv_map's pair_cap): the
  // pair counts above and below, the chart pairs and the per-face fault
  // bits are then lower bounds ("at least"); the verdict is not, since one
  // pair at fault decides it.
  bool pairs_capped = false;
  static constexpr std::size_t kPairCap = 100000;
  std::vector<std::array<std::uint32_t, 2>> overlap_witnesses;  // the first 32 overlapping polygon pairs
  std::vector<std::array<std::uint32_t, 2>> touch_witnesses;    // the first 32 touching polygon pairs
  std::vector<std::uint32_t> bad_faces;      // the first 64 polygons with a zero-area or flipped triangle, or not simple
  // Per polygon, a bit set of its faults: kFaceBad (zero-area or flipped
  // triangle, or not simple), kFaceOverlaps, kFaceTouches.
  std::vector<std::uint8_t> face_faults;
  static constexpr std::uint8_t kFaceBad = 1, kFaceOverlaps = 2, kFaceTouches = 4;
};

// Decides exactly whether the map from the surface (faces glued by v
// indices) to the plane given by vt is injective. A polygon of 4 or more
// corners is checked as what it is: its uv polygon must be simple (corners
// at distinct points, edges meeting only at shared ends), and it is then
// split by ear clipping with exact predicates, which never invents a fault
// (a simple polygon, convex or not, with collinear corners or not, is split
// into positive triangles covering exactly it); a polygon that is not simple
// is a failure and is split by a fan for the remaining checks. A triangle of
// zero area is a failure; every pair of polygons whose closed images meet
// anywhere but in the convex hull of their shared corners is a failure,
// reported as overlapping (interiors meet: decided by the separating-edge
// test) or touching; a vt used by two different v glues two surface points
// onto one. Pairs involving a zero-area triangle are not in the pair counts
// (the triangle is already a failure). A mirrored chart is injective and is
// reported with counter_clockwise = false. Numbers: the doubles, or the side
// file's dyadics when present (proofs/uv_injectivity.md).
// Throws NonFinite (naming the file, line and vt) for a non-finite vt, and
// Unsupported for a polygon of more than 2000 corners.
// The pair search is output-sensitive: once pair_cap polygon pairs are
// found at fault it stops (pairs_capped; the verdict is already "not
// injective"), so a map whose every triangle overlaps every other costs
// what its first pair_cap faults cost, not the square of its size.
// Boundary segments are paired within their own chart only. Throws
// InternalError for pair_cap 0.
// Cost: O(F log F + k) for F triangles and k pairs of overlapping boxes
// examined before the cap, plus O(c^2) per polygon of c corners.
UvMapVerdict certify_uv_map(const UvMap& map, std::size_t pair_cap = UvMapVerdict::kPairCap);


}  // namespace cutfold
