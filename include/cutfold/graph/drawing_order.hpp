// The drawing-order check: a drawing realizes the skeleton's rotation system.
#pragma once

#include "cutfold/core/drawing.hpp"
#include "cutfold/graph/embedding.hpp"
#include "cutfold/graph/skeleton.hpp"

namespace cutfold {

// At every vertex, the exact counter-clockwise angular order of its
// neighbours in the drawing must be the rotation system's, with no two
// neighbours in the same direction. Exact: directions are compared by
// half-plane and orient2d, on the drawing's own numbers (CGAL's exact
// predicates for doubles, FixedPointSet for big floats: ExactPoints).
// Cost: O(E) predicates.
EmbeddingVerdict drawing_realizes_rotation(const Skeleton& s, const Drawing& drawing);

}  // namespace cutfold
