// Triconnectivity: a general check, and the linear test for discs.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct TriconnectivityResult {
  bool triconnected = false;
  bool decided = false;   // false when the general check was skipped for size
  std::string method;
  // When not 3-connected: a separating set of at most two vertices (one
  // vertex: an articulation point; empty: the graph is disconnected or has
  // fewer than 4 vertices).
  std::vector<std::uint32_t> separation;
};

// Any simple graph. Boost has no triconnectivity test; this removes each
// vertex in turn and asks boost::articulation_points for a cut vertex of
// the rest. Cost O(V (V + E)); graphs with more than max_vertices vertices
// are not decided (decided = false). Hopcroft and Tarjan's linear
// algorithm would lift the limit; for cutfold's discs the chord test below
// is linear and is what the pipeline uses.
TriconnectivityResult triconnected_by_vertex_removal(std::size_t n,
                                                     const std::vector<std::array<std::uint32_t, 2>>& edges,
                                                     std::size_t max_vertices = 20000);

// A triangulated disc is 3-connected iff it has no chord and it has at
// least 4 vertices (proofs/chord_free_disc.md): linear. A chord's ends are
// returned as the separation pair.
TriconnectivityResult triconnected_disc(const Disc& disc);

}  // namespace cutfold
