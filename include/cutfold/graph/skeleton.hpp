// The skeleton of a disc (§2.2): its vertices and edges as a graph, with
// the rotation system the mesh gives it. Boost.Graph is used inside the
// graph stage's .cpp files; this header stays plain.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct Skeleton {
  std::size_t vertices = 0;
  std::vector<std::array<std::uint32_t, 2>> edges;  // undirected, each once; index = edge id
  // rotation[v]: the edge ids at v in counter-clockwise order as the disc's
  // faces turn around v. For a boundary vertex the list starts with the
  // boundary edge to its successor and ends with the one from its
  // predecessor; the outer face lies between them.
  std::vector<std::vector<std::uint32_t>> rotation;
  std::vector<std::uint32_t> outer;  // the boundary loop (the outer face), counter-clockwise
  std::vector<std::array<std::uint32_t, 3>> triangles;  // the inner faces, as in the disc

  std::uint32_t other(std::uint32_t e, std::uint32_t v) const { return edges[e][0] == v ? edges[e][1] : edges[e][0]; }
};

// Builds the skeleton from the disc's faces: around v, the face (v, a, b)
// says b follows a. Throws InternalError if the faces around a vertex do
// not form one fan (impossible for a Disc). Cost: O(F log F).
Skeleton skeleton_of(const Disc& disc);

}  // namespace cutfold
