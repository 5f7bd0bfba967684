// Planarity by Boyer and Myrvold (Boost.Graph), with a Kuratowski witness.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/graph/skeleton.hpp"

namespace cutfold {

struct PlanarityResult {
  bool planar = false;
  // When not planar and a witness was asked for: the edges of a subdivision
  // of K5 or K3,3, as vertex pairs, checked with Boost's is_kuratowski_subgraph.
  std::vector<std::array<std::uint32_t, 2>> kuratowski;
  bool witness_checked = false;
};

// boost::boyer_myrvold_planarity_test on the graph (n vertices, the edges).
// Measured far from linear on mesh-like graphs (see docs/benchmarks.md), so the pipeline
// runs it as a cross-check only below a size limit or on request; its own
// planarity check is verify_rotation_system. Cost: O(n) in theory.
PlanarityResult boyer_myrvold(std::size_t n, const std::vector<std::array<std::uint32_t, 2>>& edges,
                              bool want_witness);

}  // namespace cutfold
