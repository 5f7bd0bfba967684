// landmark_chain_cut: a cut of a closed genus-0 surface through given
// vertices (landmarks), one simple edge path visiting them in a given order.
// Cut two surfaces with the same ordered landmarks and their cuts have the
// same combinatorics (a chain: every node but the two ends has degree 2, so
// there is no cyclic order around a node to get wrong, and a simple arc
// never encloses a region of the sphere): the consistent cuts of Praun,
// Sweldens and Schröder (2001) and Kraevoy and Sheffer (2004) in the form
// that needs no crossing bookkeeping (proofs/seamless_correspondence.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/cut/find_cut.hpp"

namespace cutfold {

struct LandmarkChainCut {
  CutGraph cut;                         // the chain's edges
  std::vector<std::uint32_t> path;      // mesh vertices of the chain, first landmark to last, each once
  std::vector<std::size_t> node_at;     // per landmark (in the order given): its position in `path`
  std::vector<double> segment_length;   // per segment k (landmark k to k + 1): 3D length
  std::vector<std::size_t> segment_edges;  // ... and its number of edges
};

// The chain through `nodes` (mesh vertex indices, at least 3, distinct):
// segment k is the shortest edge path (3D lengths, Dijkstra) from node k to
// node k + 1 through vertices that are neither on an earlier segment nor
// another node, so the chain is simple. Throws Unsupported when the surface
// is not closed or not of genus 0 (the chain would not open it into a
// disc), when fewer than 3 or repeated nodes are given, or when a segment
// finds no such path (the vertices of the earlier segments and the other
// nodes wall node k + 1 off from node k; the message names both), and
// InternalError if the opened cut is not one walk. Cost: O(n E log V) for n
// nodes.
LandmarkChainCut landmark_chain_cut(const ConnectedMesh& mesh, const std::vector<std::uint32_t>& nodes);

// Per mesh vertex: 1 if an edge path from the chain's first vertex (or,
// with `from_back`, its last) reaches it through vertices off the chain,
// so that the chain can be extended to it. Cost: O(V + E).
std::vector<char> reachable_from_chain_end(const ConnectedMesh& mesh, const LandmarkChainCut& chain, bool from_back);

// The order in which to chain landmarks given as pairs of mesh vertices of
// two surfaces: a short open path through them (nearest neighbour from each
// start, then 2-opt), the distance between two landmarks being the mean of
// their Euclidean distances on A and on B, each over its surface's
// bounding-box diagonal. Deterministic. Returns indices into `pairs`.
// Cost: O(n^3) for n landmarks.
std::vector<std::size_t> chain_order(const ConnectedMesh& a, const ConnectedMesh& b,
                                     const std::vector<std::array<std::uint32_t, 2>>& pairs);

}  // namespace cutfold
