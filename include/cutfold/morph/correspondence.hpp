// The correspondence file of a morph (§5) and its independent check: the
// two certified maps and the common refinement, written with exact
// rationals, and verify_correspondence, which re-derives every claim from
// the file and the two input meshes without trusting the writer.
//
// Format (text, one record per line, numbers in decimal; a rational is
// "n" or "n/d" in lowest terms with d > 0; indices are 0-based):
//
//   cutfold-correspondence 1
//   map a <mesh vertices> <mesh faces> <disc vertices> <disc triangles>
//   p <point> <u> <v>             a disc vertex at an input point (its index in the file) ...
//   m <point> <point> <u> <v>     ... or at the midpoint of an input edge (chord splitting)
//   t <i> <j> <k>                 a disc triangle, counter-clockwise, on the disc vertices above
//   map b ...                     the same for B
//   refinement <vertices> <triangles>
//   r <fa> <x0> <x1> <x2> <fb> <y0> <y1> <y2>
//                                 a vertex: its barycentric coordinates x in disc triangle fa
//                                 of A's map and y in disc triangle fb of B's
//   t <i> <j> <k> <fa> <fb>       a refinement triangle and the triangles of A and B it lies in
//   seams <n>                     (version 2, a seamless correspondence) the seam map both maps
//                                 glue their disc's boundary by, as n pairs of intervals ...
//   s <f> <b> <len>               ... of the perimeter parameter (0 at (0, 0), 1 per side,
//                                 counter-clockwise): f + x is glued to b + len - x, 0 <= x <= len
//   landmarks <n>                 (version 2) the pairs of input points sent onto each other ...
//   l <ia> <ib>                   ... one per line
//   end
//
// Version 1 files (a seamed correspondence, §5) have neither record.
//
// Mesh counts are of the surface cutfold builds from the file (polygons
// split by a fan, unreferenced points dropped), as `cutfold info` reports.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/mesh/surface.hpp"
#include "cutfold/overlay/overlay.hpp"
#include "cutfold/pipeline.hpp"

namespace cutfold {

struct CorrespondenceMap {
  std::size_t mesh_vertices = 0, mesh_faces = 0;
  // Per disc vertex: {point, -1} for an input point, {point, point} for the
  // midpoint of an input edge (file point indices).
  std::vector<std::array<std::int64_t, 2>> vertex;
  std::vector<std::array<mpq_class, 2>> uv;               // per disc vertex, exactly
  std::vector<std::array<std::uint32_t, 3>> triangles;    // disc triangles
};

struct Correspondence {
  CorrespondenceMap a, b;
  std::vector<RefinementVertex> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<std::uint32_t, 2>> triangle_faces;  // per refinement triangle: {fa, fb}
  // Seamless: both maps glue their disc's boundary by these intervals
  // (forward start, backward start, length; perimeter parameter).
  bool seamless = false;
  std::vector<std::array<mpq_class, 3>> seams;
  std::vector<std::array<std::int64_t, 2>> landmarks;  // input points of A and of B (seamless only)
};

// The correspondence of two maps and their common refinement: both maps
// (disc, exact drawing; the meshes' face counts given) and the refinement
// with each triangle's overlay face's triangles of A and B. Throws
// InternalError when a disc vertex is a midpoint of something other than an
// input edge (chord splitting only splits input edges).
Correspondence make_correspondence(const UnfoldResult& a, std::size_t faces_a, const UnfoldResult& b,
                                   std::size_t faces_b, const Overlay& overlay, const CommonRefinement& refinement);

// The file's text (the format above). Cost: linear in the output.
std::string correspondence_text(const Correspondence& c);
// The same text written to path as it is made. Throws IoError.
void write_correspondence(const std::string& path, const Correspondence& c);

// Reads a correspondence file. Throws IoError (cannot read), ParseError
// naming the file and line (a malformed record, a count that disagrees with
// the records, a rational with a zero denominator or more than 4096
// characters, an index out of range of 32 bits). Cost: linear in the file
// size (each number's size is bounded).
Correspondence read_correspondence(const std::string& path);

// What verify_correspondence found: each claim, in the order checked, and
// the first that fails. Later claims are not checked once one fails.
struct CorrespondenceVerdict {
  bool holds = false;
  std::string problem;  // empty when it holds; else the first failure and where
  std::vector<std::pair<std::string, bool>> claims;  // name, held (only those checked)
  std::vector<double> claim_ms;                      // per claim checked: its time
  std::vector<std::string> derived;                  // claims that hold as consequences of earlier ones, not summed
  std::size_t vertices = 0, triangles = 0;
  std::size_t exact_orientations = 0, filtered_orientations = 0;
  double ms = 0;
};

// Re-checks a correspondence against the two meshes it claims to relate
// (proofs/correspondence.md). Claims, each decided exactly:
//  1. for A and for B: the counts match the mesh; every disc vertex is an
//     input point or the midpoint of an input edge; every disc triangle lies
//     in one face of the mesh and the triangles in each face tile it (at
//     most 4, positive, interiors disjoint, areas summing to the face's);
//  2. for A and for B: the disc triangles form a closed disc, every
//     triangle's uv is positively oriented, every boundary edge lies on one
//     side of the unit square and the boundary polygon's signed area is 1:
//     the drawing is a homeomorphism onto the square;
//  3. every refinement vertex's barycentric coordinates are non-negative and
//     sum to 1, and give the same point of the square in A's triangle and in
//     B's;
//  4. the refinement is a closed disc drawn onto the square by the same test
//     as in 2;
//  5. every refinement triangle lies in its triangle of A and of B;
//  6. the refinement triangles claiming each triangle of A (of B) have areas
//     summing exactly to its area, and all of them to the square's: a
//     consequence of 2, 4 and 5 (reported in `derived`), summed exactly in
//     rationals as well with `recompute_areas` (about twice the time).
// Together: the refinement is a triangulation of the square refining both
// drawings, so it relates A's disc and B's disc bijectively and piecewise
// linearly. A seamless file adds (proofs/seamless_correspondence.md):
//  7. the seam intervals tile the perimeter [0, 4]; for A and for B: a
//     surface point's copies off the boundary loop are alone, and the copies
//     on it are exactly one orbit of the seam map (every image of a copy is
//     a copy, and the images join them all); every loop edge lies in one
//     interval and its image is a loop edge run the other way: the disc's
//     boundary is glued by the file's seam map, on both;
//  8. every refinement vertex on the square's boundary has a refinement
//     vertex at each of its images, and they are the same point of A and the
//     same point of B (exact rational 3D points);
//  9. every landmark pair's copies are drawn at the same points of the
//     square in A's map and in B's.
// Then the correspondence is a homeomorphism of the closed surfaces A and
// B sending every landmark to its partner. Cost: O(V + T) exact operations
// on the file's rationals.
CorrespondenceVerdict verify_correspondence(const ConnectedMesh& a, const ConnectedMesh& b, const Correspondence& c,
                                            bool recompute_areas = false);

}  // namespace cutfold
