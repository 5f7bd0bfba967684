// open_along_cut: cut the surface open along a cut graph into a Disc.
#pragma once

#include "cutfold/cut/disc.hpp"
#include "cutfold/cut/find_cut.hpp"

namespace cutfold {

// Gives every vertex one disc vertex per wedge between consecutive cut edges
// around it (one for a vertex off the cut; k for a vertex of cut-degree k),
// and every face the disc vertices of its corners. The disc's boundary is
// the cut's walk. The result is checked by Disc::make (connected, one
// boundary loop, Euler characteristic 1; libigl's habit of checking a cut
// another way). Cost: O(V + E + F).
Disc open_along_cut(const ConnectedMesh& mesh, const CutGraph& cut);

}  // namespace cutfold
