// find_cut: a cut graph that opens a connected surface into a disc, either
// the paper's (§2.1: grow an open disc of faces, shorten its boundary) or a
// short system of loops (Erickson and Whittlesey 2005) with a geodesic slit;
// extend_cut adds a path from a vertex to a cut (Gu, Gortler and Hoppe 2002).
#pragma once

#include <cstdint>
#include <vector>

#include "cutfold/core/names.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

// Length of a cut: in edges, and summed 3D edge length.
struct CutLength {
  std::size_t edges = 0;
  double length = 0;
};

enum class CutMethod {
  Paper,      // §2.1 exactly: breadth-first growing, Figure 4a and 4b, the two-edge genus-0 slit (closed surfaces only)
  ShortLoops, // tree-cotree loops on a shortest-path tree, boundary loops joined, genus 0 slit along a long geodesic
};

const char* cut_method_name(CutMethod m);
const NameTable<CutMethod>& cut_method_names();  // "short-loops", "paper"

struct CutGraph {
  // The boundary of the open disc S (all faces, and all edges not in the
  // cut): a cyclic walk of halfedge indices of the mesh. Each halfedge has
  // its face on its left (in S), consecutive halfedges share a vertex;
  // every cut edge inside the surface appears exactly twice, once per
  // direction, and every boundary edge of the surface once (its halfedge
  // with a face). Its length is 2 * seams + boundary edges.
  std::vector<std::uint32_t> walk;
  std::vector<char> in_cut;       // per mesh edge index: 1 if the edge is in the cut (surface boundary edges included)
  CutLength after_growing;        // the boundary as the face growing leaves it
  CutLength after_pruning;        // after Figure 4a (dangling edges removed)
  CutLength after_switching;      // after Figure 4b (boundary moved across faces)
  CutLength final_cut;            // what is returned: the seams (cut edges inside the surface)
  CutLength surface_boundary;     // the surface's own boundary edges (walked once, not seams)
  CutMethod method = CutMethod::Paper;
  bool genus_zero_slit = false;   // genus 0, paper: the cut is two edges through one vertex; short loops: a geodesic slit
  // ShortLoops on a closed surface of genus >= 1: the lengths of both
  // systems of loops it compared (tree-cotree, and the paper's face
  // growing), and whether the face growing's, the shorter, was kept.
  CutLength tree_cotree, face_growing;
  bool loops_from_face_growing = false;
  std::size_t augmented_paths = 0; // paths added by extend_cut
  std::size_t pruned_edges = 0;   // Figure 4a steps
  std::size_t switched_faces = 0; // Figure 4b steps
};

struct CutOptions {
  CutMethod method = CutMethod::ShortLoops;  // the paper's cut stays available as Paper
  bool prune = true;   // Paper: apply Figure 4a
  bool switch_faces = true;  // Paper: apply Figure 4b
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
// With CutMethod::ShortLoops (the default), see short_loops_cut below; on
// a closed surface of genus >= 1 the paper's cut above is computed too and
// returned instead when it is shorter in 3D length (its method then stays
// ShortLoops, with loops_from_face_growing set).
// Paper throws HasBoundary on a surface with boundary (§2.1 is for closed
// surfaces).
CutGraph find_cut(const ConnectedMesh& mesh, const CutOptions& options = {});

// Short loops (Erickson and Whittlesey 2005), generalized to boundary: a
// shortest-path tree T from a root (the vertex nearest the bounding box's
// centre; on a surface with boundary, every boundary vertex is a root, so
// the boundary loops are contracted to one point); a maximum spanning tree
// C* of the dual graph over the edges inside the surface and not in T, with
// edge uv weighted d(u) + |uv| + d(v) (then T's edges, only where the dual
// is not yet connected: never on a closed surface); the cut is every edge
// not crossed by C*, its dangling edges pruned. The cut is the complement
// of a dual spanning tree, so it opens the surface into a disc
// (proofs/cut_is_a_disc.md). On a closed surface it is 2g loops through the
// root; a closed genus-0 surface gets a slit along the shortest path
// between two far vertices (a double Dijkstra sweep), at least 2 edges. A
// boundary of fewer than 4 disc vertices (a disc with a triangle hole) gets
// one more edge so the square has its corners. Cost: O(E log E).
CutGraph short_loops_cut(const ConnectedMesh& mesh);

// Shortest edge paths (3D lengths, one multi-source Dijkstra) from every
// mesh vertex to a cut's vertices. Cost: O(E log V).
struct PathsToCut {
  std::vector<double> distance;       // per mesh vertex: the path's 3D length (0 on the cut)
  std::vector<std::uint32_t> toward;  // per mesh vertex off the cut: the halfedge into it from its next vertex toward the cut; UINT32_MAX on the cut
};
PathsToCut paths_to_cut(const ConnectedMesh& mesh, const CutGraph& cut);

// Adds to `cut` the shortest edge path (3D lengths, Dijkstra) from vertex
// `from` to the cut's vertices, and recomputes the walk. A simple path from
// an interior point to the boundary of a disc slits it into a disc
// (proofs/cut_is_a_disc.md). The path is read from `paths`, paths_to_cut
// of this cut, when given (the augmentation already has them), else from
// a new search; it is followed only up to its first vertex on the cut.
// Throws InternalError if `from` is on the cut, or if `paths` do not lead
// to it. Cost: O(E log V), O(path) with `paths`.
CutGraph extend_cut(const ConnectedMesh& mesh, const CutGraph& cut, std::uint32_t from,
                    const PathsToCut* paths = nullptr);

// Recomputes walk and lengths from `in_cut` (surface boundary edges added):
// the walk turns round each vertex from one cut edge to the next. Throws
// InternalError when the edges do not form one walk covering every cut
// edge (they do not cut the surface into a disc). Cost: O(E).
CutGraph cut_from_edges(const ConnectedMesh& mesh, std::vector<char> in_cut, CutMethod method);

}  // namespace cutfold
