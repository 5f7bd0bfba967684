#include "cutfold/graph/triconnectivity.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/biconnected_components.hpp>
#include <boost/graph/connected_components.hpp>
#include <algorithm>
#include <map>

namespace cutfold {
namespace {
using G = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
}

TriconnectivityResult triconnected_by_vertex_removal(std::size_t n,
                                                     const std::vector<std::array<std::uint32_t, 2>>& edges,
                                                     std::size_t max_vertices) {
  TriconnectivityResult r;
  r.method = "vertex removal + boost::articulation_points, O(V(V+E))";
  if (n > max_vertices) return r;
  r.decided = true;
  if (n < 4) return r;  // K_n with n <= 3 is not 3-connected by convention
  // Adjacency without v, re-indexed, for each v.
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (const auto& e : edges) {
    adj[e[0]].push_back(e[1]);
    adj[e[1]].push_back(e[0]);
  }
  {
    G g(n);
    for (const auto& e : edges) boost::add_edge(e[0], e[1], g);
    std::vector<int> comp(n);
    if (boost::connected_components(g, comp.data()) != 1) return r;  // disconnected: empty separator
    std::vector<std::size_t> art;
    boost::articulation_points(g, std::back_inserter(art));
    if (!art.empty()) {
      r.separation = {static_cast<std::uint32_t>(art.front())};
      return r;
    }
  }
  for (std::uint32_t v = 0; v < n; ++v) {
    G g(n - 1);
    auto idx = [v](std::uint32_t x) { return x < v ? x : x - 1; };
    for (const auto& e : edges)
      if (e[0] != v && e[1] != v) boost::add_edge(idx(e[0]), idx(e[1]), g);
    std::vector<std::size_t> art;
    boost::articulation_points(g, std::back_inserter(art));
    if (!art.empty()) {
      std::uint32_t a = static_cast<std::uint32_t>(art.front());
      r.separation = {v, a >= v ? a + 1 : a};
      return r;
    }
  }
  r.triconnected = true;
  return r;
}

TriconnectivityResult triconnected_disc(const Disc& disc) {
  TriconnectivityResult r;
  r.method = "chord test on a triangulated disc, O(F log F)";
  r.decided = true;
  if (disc.vertex_count() < 4) return r;
  std::vector<char> on(disc.vertex_count(), 0);
  for (auto b : disc.boundary()) on[b] = 1;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> faces;
  for (const auto& t : disc.triangles())
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (on[a] && on[b]) ++faces[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, c] : faces)
    if (c == 2) {
      r.separation = {e.first, e.second};
      return r;
    }
  r.triconnected = true;
  return r;
}

}  // namespace cutfold
