// line_split: a drawn chart cut in two or more along a straight line of its
// own drawing, for the packing (src/atlas only, not installed).
//
// A chart's least bounding rectangle bounds how tightly it packs. A chart
// shaped like a star of limbs, an L or a Λ fills little of its rectangle;
// cut along the right line its pieces fill more of theirs, and a cut that
// is straight in the drawing leaves straight sides, which pack edge to edge.
// The pieces keep the chart's drawing restricted to their faces: a
// sub-disc of an injective drawing is injective and its boundary, made of
// the drawing's edges, is simple (proofs/atlas_gutter.md, "A piece of a
// chart"), so no piece is drawn again.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "chart_disc.hpp"

namespace cutfold::detail {

struct ChartPiece {
  std::vector<std::uint32_t> faces;          // mesh faces
  ChartDisc disc;                            // the chart's disc vertices it uses, renumbered
  std::vector<std::array<double, 2>> uv;     // the chart's drawing at those vertices
};

struct LineSplit {
  std::vector<ChartPiece> pieces;
  // The least bounding rectangles' area (one side on a hull edge), in
  // surface units at the chart's own density: the chart's, and its pieces'
  // summed.
  double rectangle_before = 0, rectangle_after = 0;
  double seam = 0;  // 3D length of the edges cut
};

// Tries lines across the drawing in four directions (the drawing's
// least bounding rectangle's sides and their diagonals), each at the area fractions 0.2,
// 0.3, ..., 0.8 along it: faces go to the side of their uv centroid;
// pieces under kCrumb of the chart's area join the neighbouring piece they
// share most edges with; every piece must be a disc (disc_problem on the
// chart's disc vertices). Returns the split whose pieces' rectangles sum
// least, or, when none saves kLeastGain of the chart's rectangle and the
// chart is at least twice as long as wide, its cut across the middle of
// the long axis (two shorter pieces pack into a square better than one
// strip). nullopt when no line gives discs.
// Cost: O(F log F) per line for the chart's F faces, 28 lines.
std::optional<LineSplit> line_split(const Faces& f, const std::vector<std::uint32_t>& region, const ChartDisc& disc,
                                    const std::vector<std::array<double, 2>>& uv);

}  // namespace cutfold::detail
