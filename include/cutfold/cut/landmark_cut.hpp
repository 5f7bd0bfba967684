// consistent_landmark_trees: cuts of two closed genus-0 surfaces along
// trees of edge paths through corresponding landmarks, with the same
// combinatorics: the same nodes, the same edges between them, and the same
// cyclic order of edges around every node (the consistent cuts of Praun,
// Sweldens and Schröder 2001 and Kraevoy and Sheffer 2004). The landmarks
// join one at a time, each by a shortest path to the tree grown so far on
// A; on B the partner path must reach the corresponding tree edge (or
// node) from the same side (or in the same wedge between the same edges),
// so both trees grow alike (proofs/seamless_correspondence.md §1).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/cut/find_cut.hpp"

namespace cutfold {

// One edge of a landmark tree: a simple edge path between two nodes.
struct TreeEdge {
  std::uint32_t from = 0, to = 0;    // node ids
  std::vector<std::uint32_t> path;   // mesh vertices, node `from` first, node `to` last
  double length = 0;                 // 3D length
};

struct LandmarkTree {
  // Node id -> mesh vertex: the landmarks first (in the order given), then
  // the branch points where a path met the middle of an edge.
  std::vector<std::uint32_t> node;
  std::vector<TreeEdge> edges;       // edge ids are the same on both trees of a pair
  CutGraph cut;                      // the tree's edges as a cut
};

struct LandmarkTrees {
  LandmarkTree a, b;
  std::vector<std::size_t> order;    // the landmarks in the order they joined (indices into the pairs given)
};

// Grows both trees. Landmark order[0] starts them; then, repeatedly, the
// landmark nearest the tree (mean of its Euclidean distances on A and on B
// over each bounding-box diagonal) joins: on A by the shortest edge path
// (3D lengths) to any tree vertex through vertices off the tree and off the
// other landmarks; where it arrives in the middle of an edge, that vertex
// becomes a branch node splitting the edge. On B the same landmark joins
// the corresponding edge (from the same side) or node (in the wedge
// between the same two edges) by the shortest such path. Throws Unsupported
// when a surface is not closed of genus 0, for fewer than 2 or repeated
// landmarks, or when a path finds no way (the message names the landmark
// and the surface). Cost: O(n E log V) for n landmarks.
LandmarkTrees consistent_landmark_trees(const ConnectedMesh& a, const ConnectedMesh& b,
                                        const std::vector<std::array<std::uint32_t, 2>>& pairs);

}  // namespace cutfold
