// landmark_chain_cut and chain_order.
//
// Glossary (landmark_chain_cut):
//   blocked   per mesh vertex: 1 when a segment may not pass through it (a
//             vertex of an earlier segment, or a node other than the
//             segment's two ends); written before each segment's search
//   dist, in  the segment's Dijkstra: distance from its first node, and the
//             halfedge into each vertex from its predecessor
//   path      the chain so far, node 0 first
// Invariant: `path` is a simple edge path (no vertex twice) ending at the
// current segment's first node; its edges are the cut's.
#include "cutfold/cut/landmark_cut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

using H = SurfaceMesh::Halfedge_index;
using V = SurfaceMesh::Vertex_index;
constexpr std::uint32_t kNone = UINT32_MAX;

double distance3(const SurfaceMesh& m, std::uint32_t a, std::uint32_t b) {
  return std::sqrt(CGAL::squared_distance(m.point(V(a)), m.point(V(b))));
}

// The shortest path from `from` to `to` avoiding blocked vertices (the ends
// excepted): the halfedges, in order; empty when `to` cannot be reached.
std::vector<H> shortest_unblocked_path(const SurfaceMesh& m, std::uint32_t from, std::uint32_t to,
                                       const std::vector<char>& blocked) {
  std::vector<double> dist(m.number_of_vertices(), std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> in(m.number_of_vertices(), kNone);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[from] = 0;
  q.emplace(0.0, from);
  while (!q.empty()) {
    const auto [d, v] = q.top();
    q.pop();
    if (d > dist[v]) continue;
    if (v == to) break;
    for (H h : CGAL::halfedges_around_source(V(v), m)) {
      const auto w = static_cast<std::uint32_t>(m.target(h).idx());
      if (blocked[w] && w != to) continue;
      const double nd = d + distance3(m, v, w);
      if (nd < dist[w]) {
        dist[w] = nd;
        in[w] = static_cast<std::uint32_t>(h.idx());
        q.emplace(nd, w);
      }
    }
  }
  std::vector<H> path;
  if (in[to] == kNone) return path;
  for (std::uint32_t v = to; v != from;) {
    const H h(in[v]);
    path.push_back(h);
    v = static_cast<std::uint32_t>(m.source(h).idx());
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace

LandmarkChainCut landmark_chain_cut(const ConnectedMesh& mesh, const std::vector<std::uint32_t>& nodes) {
  const SurfaceMesh& m = mesh.mesh();
  const auto chi = static_cast<std::int64_t>(m.number_of_vertices()) - static_cast<std::int64_t>(m.number_of_edges()) +
                   static_cast<std::int64_t>(m.number_of_faces());
  if (!mesh.closed() || chi != 2)
    throw Unsupported("landmark_chain_cut: " + mesh.source() + " is not a closed surface of genus 0 (" +
                      (mesh.closed() ? "Euler characteristic " + std::to_string(chi) : std::string("it has boundary")) +
                      "): a chain of paths does not open it into a disc");
  if (nodes.size() < 3)
    throw Unsupported("landmark_chain_cut: " + std::to_string(nodes.size()) +
                      " landmarks; the chain needs at least 3 (the square's corners sit on them)");
  std::vector<char> blocked(m.number_of_vertices(), 0);
  for (auto v : nodes) {
    if (v >= m.number_of_vertices()) throw InternalError("landmark_chain_cut: a node is not a mesh vertex");
    if (blocked[v])
      throw Unsupported("landmark_chain_cut: vertex " + std::to_string(mesh.surface().input_vertex()[v]) + " of " +
                        mesh.source() + " is given twice");
    blocked[v] = 1;
  }
  LandmarkChainCut out;
  std::vector<char> in_cut(m.number_of_edges(), 0);
  out.path.push_back(nodes[0]);
  out.node_at.push_back(0);
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const std::vector<H> seg = shortest_unblocked_path(m, nodes[k], nodes[k + 1], blocked);
    if (seg.empty())
      throw Unsupported("landmark_chain_cut: on " + mesh.source() + " no edge path from landmark vertex " +
                        std::to_string(mesh.surface().input_vertex()[nodes[k]]) + " to " +
                        std::to_string(mesh.surface().input_vertex()[nodes[k + 1]]) +
                        " avoids the chain traced so far and the other landmarks");
    double length = 0;
    for (H h : seg) {
      const auto w = static_cast<std::uint32_t>(m.target(h).idx());
      length += distance3(m, static_cast<std::uint32_t>(m.source(h).idx()), w);
      in_cut[m.edge(h).idx()] = 1;
      blocked[w] = 1;
      out.path.push_back(w);
    }
    out.segment_length.push_back(length);
    out.segment_edges.push_back(seg.size());
    out.node_at.push_back(out.path.size() - 1);
  }
  out.cut = cut_from_edges(mesh, std::move(in_cut), CutMethod::ShortLoops);
  return out;
}

std::vector<char> reachable_from_chain_end(const ConnectedMesh& mesh, const LandmarkChainCut& chain, bool from_back) {
  const SurfaceMesh& m = mesh.mesh();
  std::vector<char> on_chain(m.number_of_vertices(), 0), reached(m.number_of_vertices(), 0);
  for (auto v : chain.path) on_chain[v] = 1;
  if (chain.path.empty()) return reached;
  std::vector<std::uint32_t> stack{from_back ? chain.path.back() : chain.path.front()};
  while (!stack.empty()) {
    const std::uint32_t v = stack.back();
    stack.pop_back();
    for (H h : CGAL::halfedges_around_source(V(v), m)) {
      const auto w = static_cast<std::uint32_t>(m.target(h).idx());
      if (on_chain[w] || reached[w]) continue;
      reached[w] = 1;
      stack.push_back(w);
    }
  }
  return reached;
}

std::vector<std::size_t> chain_order(const ConnectedMesh& a, const ConnectedMesh& b,
                                     const std::vector<std::array<std::uint32_t, 2>>& pairs) {
  const std::size_t n = pairs.size();
  std::vector<std::size_t> best(n);
  for (std::size_t i = 0; i < n; ++i) best[i] = i;
  if (n < 3) return best;
  auto diagonal = [](const SurfaceMesh& m) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (auto v : m.vertices())
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], m.point(v)[k]), hi[k] = std::max(hi[k], m.point(v)[k]);
    const double d = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    return d > 0 ? d : 1.0;
  };
  const double da = diagonal(a.mesh()), db = diagonal(b.mesh());
  std::vector<double> D(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      D[i * n + j] = (distance3(a.mesh(), pairs[i][0], pairs[j][0]) / da +
                      distance3(b.mesh(), pairs[i][1], pairs[j][1]) / db) / 2;
  auto length = [&](const std::vector<std::size_t>& p) {
    double s = 0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) s += D[p[i] * n + p[i + 1]];
    return s;
  };
  double best_length = INFINITY;
  for (std::size_t start = 0; start < n; ++start) {
    std::vector<std::size_t> p{start};
    std::vector<char> used(n, 0);
    used[start] = 1;
    while (p.size() < n) {
      std::size_t next = n;
      for (std::size_t j = 0; j < n; ++j)
        if (!used[j] && (next == n || D[p.back() * n + j] < D[p.back() * n + next])) next = j;
      used[next] = 1;
      p.push_back(next);
    }
    // 2-opt on the open path: reverse p[i..j] while that shortens it.
    for (bool improved = true; improved;) {
      improved = false;
      for (std::size_t i = 0; i + 1 < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          const double before = (i > 0 ? D[p[i - 1] * n + p[i]] : 0) + (j + 1 < n ? D[p[j] * n + p[j + 1]] : 0);
          const double after = (i > 0 ? D[p[i - 1] * n + p[j]] : 0) + (j + 1 < n ? D[p[i] * n + p[j + 1]] : 0);
          if (after < before - 1e-12) {
            std::reverse(p.begin() + static_cast<std::ptrdiff_t>(i), p.begin() + static_cast<std::ptrdiff_t>(j) + 1);
            improved = true;
          }
        }
    }
    const double l = length(p);
    if (l < best_length - 1e-12) best_length = l, best = p;
  }
  return best;
}

}  // namespace cutfold
