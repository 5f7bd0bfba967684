// The consistent boundary of two landmark trees' discs
// (cut/landmark_cut.hpp): both discs placed on the unit square so that the
// two walks along every tree edge land on the same intervals of the
// square's boundary on A and on B. The copies of a seam point then sit at
// positions related by one map of the boundary, the same for both, so the
// two boundary identifications agree (proofs/seamless_correspondence.md §2).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/cut/landmark_cut.hpp"

namespace cutfold {

// Positions on the square's boundary are counted in ticks from (0, 0),
// counter-clockwise, 2^24 to a side: k ticks along a side is the
// coordinate k / 2^24, exact in doubles and in float32, so the float32
// rounding of a written map never moves a boundary vertex.
constexpr std::int64_t kSideTicks = std::int64_t{1} << 24;

// The uv of a tick (0 <= tick <= 4 * kSideTicks, 4 * kSideTicks being (0, 0) again).
std::array<double, 2> tick_uv(std::int64_t tick);

// The tick of a point on the square's boundary whose coordinates are whole
// ticks (as every placed boundary vertex's are): tick_uv's inverse, in
// [0, 4 * kSideTicks).
std::int64_t uv_tick(const std::array<double, 2>& uv);

// A tree edge's two walks along the boundary: from `forward` the walk runs
// along it from its `from` node to its `to` node, from `backward` the other
// way, each `length` ticks. The point `forward + x` is glued to
// `backward + length - x`.
struct SeamInterval {
  std::int64_t forward = 0, backward = 0, length = 0;
};

// The ticks the seam map glues tick t to: one per interval holding t (an
// interval's ends included; tick 0 is also the perimeter's end). Cost:
// O(seams).
std::vector<std::int64_t> glued_ticks(const std::vector<SeamInterval>& seams, std::int64_t t);

// The walk shared by both discs: the leaf it starts from (at (0, 0)), per
// tree edge its ticks and intervals, and the quarter points of the
// perimeter (the corners) that fall inside an edge: there a vertex of that
// edge's path is pinned on each surface.
struct TreeWalk {
  std::uint32_t start_node = 0;
  std::vector<SeamInterval> seams;  // per tree edge
  struct Pin {
    std::uint32_t edge = 0;
    std::int64_t offset = 0;  // from the edge's `from` node, in ticks
  };
  std::vector<Pin> pins;
  bool feasible = false;  // every pin fits its edge on both surfaces (tree_walk returns only such walks)
};

// From both trees (their cuts' walks): each surface's walk round its tree
// from a leaf, which must visit the same edges in the same directions on A
// and B (InternalError otherwise: the trees were not grown alike); tree
// edge e gets ticks in proportion to the mean of its share of A's tree
// length and of B's, at least one more than its path has vertices on
// either surface, 4 * kSideTicks over the walk. The three corners after
// the start fall on nodes or inside edges, where a vertex is pinned on
// each surface; the first leaf (by id) and weights whose pins fit are
// taken, the weights blended towards the edges' shares of mesh edges and
// the other leaves tried when they do not. Throws Unsupported when none
// fits. Cost: O(leaves x walk).
TreeWalk tree_walk(const ConnectedMesh& a, const LandmarkTree& ta, const ConnectedMesh& b, const LandmarkTree& tb);

// The placement of one tree's disc (after chord splitting): each path
// vertex at its edge's ticks by 3D arc length (strictly increasing, pinned
// where a corner falls), each copy at its walk's interval. Throws
// InternalError when the disc's boundary is not the tree's walk. Cost:
// O(boundary).
BoundaryPlacement place_along_tree(const Disc& disc, const LandmarkTree& tree, const TreeWalk& walk);

}  // namespace cutfold
