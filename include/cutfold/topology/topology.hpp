// Topological invariants of a surface (§2.1).
#pragma once

#include <cstdint>
#include <vector>

#include "cutfold/mesh/surface.hpp"

namespace cutfold {

struct ComponentTopology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::int64_t euler_characteristic = 0;  // V - E + F
  std::size_t boundary_loops = 0;
  std::int64_t genus = 0;                 // (2 - chi - boundary_loops) / 2, orientable
};

struct Topology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::int64_t euler_characteristic = 0;  // V - E + F over the whole surface
  std::size_t components = 0;
  std::size_t boundary_loops = 0;
  // Sum of the components' genera; for a closed connected surface this is
  // the paper's G = 1 - (F + V - E)/2.
  std::int64_t genus = 0;
  std::vector<ComponentTopology> per_component;  // in order of their first face
};

// Counts by halfedge traversal; cost O(V + E + F).
Topology topology_of(const Surface& surface);

}  // namespace cutfold
