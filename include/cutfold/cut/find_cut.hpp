// find_cut: the cut graph of §2.1, by growing an open disc of faces and
// shortening its boundary.
#pragma once

#include <cstdint>
#include <vector>

#include "cutfold/mesh/surface.hpp"

namespace cutfold {

// Length of a cut: in edges, and summed 3D edge length.
struct CutLength {
  std::size_t edges = 0;
  double length = 0;
};

struct CutGraph {
  // The boundary of the open disc S (all faces, and all edges not in the
  // cut): a cyclic walk of halfedge indices of the mesh. Each halfedge has
  // its face on its left (in S), consecutive halfedges share a vertex, and
  // every cut edge appears exactly twice, once per direction. Its length is
  // 2 * (number of cut edges).
  std::vector<std::uint32_t> walk;
  std::vector<char> in_cut;       // per mesh edge index: 1 if the edge is in the cut
  CutLength after_growing;        // the boundary as the face growing leaves it
  CutLength after_pruning;        // after Figure 4a (dangling edges removed)
  CutLength after_switching;      // after Figure 4b (boundary moved across faces)
  CutLength final_cut;            // what is returned
  bool genus_zero_slit = false;   // genus 0: the cut is two edges through one vertex
  std::size_t pruned_edges = 0;   // Figure 4a steps
  std::size_t switched_faces = 0; // Figure 4b steps
};

struct CutOptions {
  bool prune = true;   // apply Figure 4a
  bool switch_faces = true;  // apply Figure 4b
};

// §2.1. Grows S from face 0 in breadth-first order: a face sharing a
// boundary edge with S joins it through that one edge; its other edges join
// the boundary (so an edge can appear twice). Then removes every edge whose
// two occurrences are consecutive (Figure 4a) and, where the cut runs along
// two edges of a triangle through a vertex of cut-degree 2 and the third
// edge is not cut, replaces the two by the third (Figure 4b). On a genus-0
// surface the boundary becomes empty; the cut is then two edges sharing a
// vertex (the paper's special case), chosen so that their far ends are not
// adjacent where the mesh allows.
// Guarantee (proofs/cut_is_a_disc.md): opening the mesh along the result
// gives a closed disc. Cost: O(V + E + F); every step is O(1) on a linked
// walk.
CutGraph find_cut(const ClosedMesh& mesh, const CutOptions& options = {});

}  // namespace cutfold
