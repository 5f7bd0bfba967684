// Embedding verification: the mesh's rotation system is a planar embedding
// with the boundary as outer face (that a drawing realizes it:
// graph/drawing_order.hpp).
#pragma once

#include <string>

#include "cutfold/graph/skeleton.hpp"

namespace cutfold {

struct EmbeddingVerdict {
  bool ok = false;
  std::size_t faces_traced = 0;  // by boost::planar_face_traversal
  std::string problem;           // empty, or the first failure with its place
};

// Traces the faces of the rotation system (the face left of u->w goes on
// with the edge before u-w in w's counter-clockwise rotation) and checks
// Euler's formula V - E + F = 2 on them, that one traced face is the
// boundary loop and every other traced face is one of the skeleton's
// triangles, each once. Then the rotation system is a planar embedding with
// the boundary as outer face (proofs/skeleton_is_planar.md).
// Cost: O(V + E) for the tracing on arrays, O(F log F) to match triangles.
EmbeddingVerdict verify_rotation_system(const Skeleton& s);

// The same judgement on faces traced by boost::planar_face_traversal: the
// cross-check (Boost's traversal keeps per-vertex sets and costs several
// times the Tutte solve on 1e5-vertex discs).
EmbeddingVerdict verify_rotation_system_boost(const Skeleton& s);

}  // namespace cutfold
