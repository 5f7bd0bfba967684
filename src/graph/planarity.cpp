#include "cutfold/graph/planarity.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boyer_myrvold_planar_test.hpp>
#include <boost/graph/is_kuratowski_subgraph.hpp>

namespace cutfold {

PlanarityResult boyer_myrvold(std::size_t n, const std::vector<std::array<std::uint32_t, 2>>& edges,
                              bool want_witness) {
  using G = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                  boost::property<boost::vertex_index_t, int>,
                                  boost::property<boost::edge_index_t, int>>;
  G g(n);
  int id = 0;
  for (const auto& e : edges) boost::put(boost::edge_index, g, boost::add_edge(e[0], e[1], g).first, id++);
  PlanarityResult r;
  if (!want_witness) {
    r.planar = boost::boyer_myrvold_planarity_test(g);
    return r;
  }
  std::vector<boost::graph_traits<G>::edge_descriptor> kur;
  r.planar = boost::boyer_myrvold_planarity_test(boost::boyer_myrvold_params::graph = g,
                                                 boost::boyer_myrvold_params::kuratowski_subgraph =
                                                     std::back_inserter(kur));
  if (!r.planar) {
    for (const auto& e : kur)
      r.kuratowski.push_back({static_cast<std::uint32_t>(boost::source(e, g)), static_cast<std::uint32_t>(boost::target(e, g))});
    r.witness_checked = boost::is_kuratowski_subgraph(g, kur.begin(), kur.end());
  }
  return r;
}

}  // namespace cutfold
