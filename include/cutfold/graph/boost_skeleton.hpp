// Boost.Graph's view of a skeleton: the graph, its edges by skeleton edge
// id, and the rotation system as a Boost planar embedding. Shared by the
// graph stage's Boost cross-checks and by Boost's planar drawing
// algorithms in the draw stage.
#pragma once

#include <boost/graph/adjacency_list.hpp>
#include <vector>

#include "cutfold/graph/skeleton.hpp"

namespace cutfold {

using BoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                         boost::property<boost::vertex_index_t, int>,
                                         boost::property<boost::edge_index_t, int>>;
using BoostEdge = boost::graph_traits<BoostGraph>::edge_descriptor;

struct BoostSkeleton {
  BoostGraph g;
  std::vector<BoostEdge> edge;                     // skeleton edge id -> Boost edge (edge_index = id)
  std::vector<std::vector<BoostEdge>> embedding;   // per Boost vertex: its edges in the rotation's order
};

// Skeleton vertex v becomes Boost vertex v + first; Boost vertices below
// `first` are added without edges (for vertices a caller adds, such as an
// apex). Edge indices are the skeleton's edge ids; a caller adding edges
// continues from s.edges.size(). Cost: O(V + E).
BoostSkeleton boost_skeleton(const Skeleton& s, std::size_t first = 0);

}  // namespace cutfold
