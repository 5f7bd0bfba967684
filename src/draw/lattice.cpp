#include "cutfold/draw/lattice.hpp"

#include <boost/graph/adjacency_list.hpp>  // before Boost's planar algorithms, which need its properties
#include <boost/graph/chrobak_payne_drawing.hpp>
#include <boost/graph/planar_canonical_ordering.hpp>
#include <boost/property_map/property_map.hpp>
#include <chrono>
#include <cmath>

#include "cutfold/error.hpp"
#include "cutfold/graph/boost_skeleton.hpp"

namespace cutfold {
namespace {

using Vertex = boost::graph_traits<BoostGraph>::vertex_descriptor;

struct Coord {
  std::size_t x = 0, y = 0;
};

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

Drawing fpp_drawing(const Disc& disc, LatticeStats* stats) {
  const Skeleton s = skeleton_of(disc);
  const std::size_t V = s.vertices, n = V + 1;  // the apex is vertex 0, disc vertex v is v + 1
  if (n > (std::size_t{1} << 25))
    throw Unsupported("fpp_drawing: " + std::to_string(V) + " vertices, beyond the 2^25 whose lattice coordinates "
                      "cutfold keeps exact in doubles");
  auto t = std::chrono::steady_clock::now();
  BoostSkeleton b = boost_skeleton(s, 1);
  BoostGraph& g = b.g;
  int id = static_cast<int>(s.edges.size());
  std::vector<BoostEdge> apex_edge(V);
  for (auto v : s.outer) {
    BoostEdge d = boost::add_edge(0, v + 1, g).first;
    boost::put(boost::edge_index, g, d, id++);
    apex_edge[v] = d;
  }
  // The rotation system of the closed sphere: a boundary vertex's list ends
  // with the edge from its predecessor, the outer face follows, so the apex
  // goes last; around the apex the boundary runs backwards.
  std::vector<std::vector<BoostEdge>>& emb = b.embedding;
  for (auto v : s.outer) emb[v + 1].push_back(apex_edge[v]);
  for (auto it = s.outer.rbegin(); it != s.outer.rend(); ++it) emb[0].push_back(apex_edge[*it]);
  auto embedding = boost::make_iterator_property_map(emb.begin(), boost::get(boost::vertex_index, g));
  std::vector<Vertex> order;
  order.reserve(n);
  boost::planar_canonical_ordering(g, embedding, std::back_inserter(order));
  if (order.size() != n || order[0] != 0)
    throw InternalError("fpp_drawing: the canonical ordering has " + std::to_string(order.size()) + " of " +
                        std::to_string(n) + " vertices or does not start at the apex");
  const double ordering_ms = since(t);
  t = std::chrono::steady_clock::now();
  std::vector<Coord> xy(n);
  auto drawing = boost::make_iterator_property_map(xy.begin(), boost::get(boost::vertex_index, g));
  boost::chrobak_payne_straight_line_drawing(g, embedding, order.begin(), order.end(), drawing);
  std::size_t w = 0, h = 0;
  for (std::size_t v = 1; v < n; ++v) {
    w = std::max(w, xy[v].x);
    h = std::max(h, xy[v].y);
  }
  // Each axis by its own power of two (an affine map of positive
  // determinant: the embedding is kept), so the drawing fills the square.
  int k = 0, ky = 0;
  while ((std::size_t{1} << k) < std::max<std::size_t>(w, 1)) ++k;
  while ((std::size_t{1} << ky) < std::max<std::size_t>(h, 1)) ++ky;
  Drawing out;
  out.method = "fpp";
  out.arithmetic = "integer lattice";
  out.bits = std::max(k, ky);
  out.uv.resize(V);
  for (std::size_t v = 0; v < V; ++v)
    out.uv[v] = {std::ldexp(static_cast<double>(xy[v + 1].x), -k), std::ldexp(static_cast<double>(xy[v + 1].y), -ky)};
  // Boost's rotation convention may mirror the drawing: make the first
  // triangle counter-clockwise by reflecting x (exact: x -> w - x).
  bool mirrored = false;
  if (!s.triangles.empty()) {
    const auto& tri = s.triangles[0];
    const auto &a = xy[tri[0] + 1], &b = xy[tri[1] + 1], &c = xy[tri[2] + 1];
    const long long det = (static_cast<long long>(b.x) - static_cast<long long>(a.x)) *
                              (static_cast<long long>(c.y) - static_cast<long long>(a.y)) -
                          (static_cast<long long>(c.x) - static_cast<long long>(a.x)) *
                              (static_cast<long long>(b.y) - static_cast<long long>(a.y));
    if (det < 0) {
      mirrored = true;
      for (std::size_t v = 0; v < V; ++v)
        out.uv[v][0] = std::ldexp(static_cast<double>(w - xy[v + 1].x), -k);
    }
  }
  if (stats) *stats = {w, h, k, ky, mirrored, ordering_ms, since(t)};
  return out;
}

}  // namespace cutfold
