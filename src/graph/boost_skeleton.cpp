#include "cutfold/graph/boost_skeleton.hpp"

namespace cutfold {

BoostSkeleton boost_skeleton(const Skeleton& s, std::size_t first) {
  BoostSkeleton b{BoostGraph(s.vertices + first), {}, {}};
  b.edge.reserve(s.edges.size());
  int id = 0;
  for (const auto& e : s.edges) {
    BoostEdge d = boost::add_edge(e[0] + first, e[1] + first, b.g).first;
    boost::put(boost::edge_index, b.g, d, id++);
    b.edge.push_back(d);
  }
  b.embedding.resize(s.vertices + first);
  for (std::size_t v = 0; v < s.vertices; ++v)
    for (auto e : s.rotation[v]) b.embedding[v + first].push_back(b.edge[e]);
  return b;
}

}  // namespace cutfold
