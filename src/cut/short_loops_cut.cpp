// short_loops_cut, paths_to_cut, extend_cut, cut_from_edges.
//
// Glossary:
//   dist, parent  Dijkstra over mesh vertices with 3D edge lengths; parent
//                 holds the halfedge into a vertex from its tree parent
//                 (kNone at a root).
//   in_tree       edges of the shortest-path tree T.
//   dual          union-find over faces: the maximum spanning tree C* of
//                 the dual graph grows by joining the two faces of an edge.
//   in_cut        edges not crossed by C* (and every boundary edge); pruning
//                 removes edges with an end of cut-degree 1 until none is
//                 left (boundary edges are never removed: they are not seams).
// Invariant: the faces with the dual tree's edges are a disc (a tree of
// triangles), and each pruning step glues two consecutive sides of its
// boundary back together, so the complement of in_cut stays a disc.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "cutfold/cut/find_cut.hpp"
#include "cutfold/core/union_find.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;
using H = SurfaceMesh::Halfedge_index;
using V = SurfaceMesh::Vertex_index;
using E = SurfaceMesh::Edge_index;

double length_of(const SurfaceMesh& m, E e) {
  return std::sqrt(CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1))));
}

struct ShortestPaths {
  std::vector<double> dist;
  std::vector<std::uint32_t> parent;  // halfedge into v from its parent
};

// Multi-source Dijkstra.
ShortestPaths dijkstra(const SurfaceMesh& m, const std::vector<std::uint32_t>& sources) {
  ShortestPaths sp;
  sp.dist.assign(m.number_of_vertices(), std::numeric_limits<double>::infinity());
  sp.parent.assign(m.number_of_vertices(), kNone);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (auto s : sources) {
    sp.dist[s] = 0;
    q.emplace(0.0, s);
  }
  while (!q.empty()) {
    auto [d, v] = q.top();
    q.pop();
    if (d > sp.dist[v]) continue;
    for (H h : CGAL::halfedges_around_source(V(v), m)) {
      // halfedges_around_source gives halfedges out of v (v = source(h)).
      std::uint32_t w = static_cast<std::uint32_t>(m.target(h).idx());
      double nd = d + length_of(m, m.edge(h));
      if (nd < sp.dist[w]) {
        sp.dist[w] = nd;
        sp.parent[w] = static_cast<std::uint32_t>(h.idx());
        q.emplace(nd, w);
      }
    }
  }
  return sp;
}

// Removes every seam with an end of cut-degree 1, repeatedly.
void prune_dangling(const SurfaceMesh& m, std::vector<char>& in_cut) {
  std::vector<std::uint32_t> deg(m.number_of_vertices(), 0);
  for (E e : m.edges())
    if (in_cut[e.idx()]) {
      ++deg[m.vertex(e, 0).idx()];
      ++deg[m.vertex(e, 1).idx()];
    }
  std::vector<std::uint32_t> stack;
  for (V v : m.vertices())
    if (deg[v.idx()] == 1) stack.push_back(static_cast<std::uint32_t>(v.idx()));
  while (!stack.empty()) {
    std::uint32_t v = stack.back();
    stack.pop_back();
    if (deg[v] != 1) continue;
    for (H h : CGAL::halfedges_around_source(V(v), m)) {
      E e = m.edge(h);
      if (!in_cut[e.idx()] || m.is_border(e)) continue;
      in_cut[e.idx()] = 0;
      --deg[v];
      std::uint32_t w = static_cast<std::uint32_t>(m.target(h).idx());
      if (--deg[w] == 1) stack.push_back(w);
      break;
    }
  }
}

// Marks the tree path from v up to its root in `sp`.
std::size_t mark_path(const SurfaceMesh& m, const ShortestPaths& sp, std::uint32_t v, std::vector<char>& in_cut) {
  std::size_t n = 0;
  while (sp.parent[v] != kNone) {
    H h(sp.parent[v]);
    in_cut[m.edge(h).idx()] = 1;
    v = static_cast<std::uint32_t>(m.source(h).idx());
    ++n;
  }
  return n;
}

std::uint32_t farthest(const ShortestPaths& sp) {
  std::uint32_t best = 0;
  for (std::uint32_t v = 0; v < sp.dist.size(); ++v)
    if (std::isfinite(sp.dist[v]) && sp.dist[v] > sp.dist[best]) best = v;
  return best;
}

}  // namespace

CutGraph cut_from_edges(const ConnectedMesh& mesh, std::vector<char> in_cut, CutMethod method) {
  const SurfaceMesh& m = mesh.mesh();
  if (in_cut.size() != m.number_of_edges()) throw InternalError("cut_from_edges: one flag per edge expected");
  CutGraph out;
  out.method = method;
  std::size_t expected = 0;
  std::uint32_t start = kNone;
  for (E e : m.edges()) {
    if (m.is_border(e)) in_cut[e.idx()] = 1;
    if (!in_cut[e.idx()]) continue;
    const double len = length_of(m, e);
    if (m.is_border(e)) {
      ++expected;
      ++out.surface_boundary.edges;
      out.surface_boundary.length += len;
    } else {
      expected += 2;
      ++out.final_cut.edges;
      out.final_cut.length += len;
    }
    if (start == kNone) {
      H h = m.halfedge(e, 0);
      if (m.is_border(h)) h = m.opposite(h);
      start = static_cast<std::uint32_t>(h.idx());
    }
  }
  if (start == kNone) throw InternalError("cut_from_edges: the cut is empty");
  // Successor of h (into v, face on its left): turn round v through the
  // faces, from next(h), until the next cut edge.
  std::uint32_t h = start;
  do {
    out.walk.push_back(h);
    if (out.walk.size() > expected)
      throw InternalError("cut_from_edges: the walk is longer than the cut (" + std::to_string(expected) + ")");
    H g(h);
    for (std::size_t guard = 0;; ++guard) {
      H o = m.next(g);
      if (in_cut[m.edge(o).idx()]) {
        h = static_cast<std::uint32_t>(o.idx());
        break;
      }
      g = m.opposite(o);
      if (guard > m.number_of_halfedges()) throw InternalError("cut_from_edges: turning round a vertex does not end");
    }
  } while (h != start);
  if (out.walk.size() != expected)
    throw InternalError("cut_from_edges: the walk covers " + std::to_string(out.walk.size()) + " of " +
                        std::to_string(expected) + " cut sides: the cut is not connected");
  out.in_cut = std::move(in_cut);
  out.after_growing = out.after_pruning = out.after_switching = out.final_cut;
  return out;
}

namespace {
// Roots of the shortest-path tree: every boundary vertex, or the vertex
// nearest the bounding box's centre.
std::vector<std::uint32_t> tree_roots(const SurfaceMesh& m) {
  std::vector<std::uint32_t> roots;
  for (E e : m.edges())
    if (m.is_border(e))
      for (int k = 0; k < 2; ++k) roots.push_back(static_cast<std::uint32_t>(m.vertex(e, k).idx()));
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  if (roots.empty()) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (V v : m.vertices())
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], m.point(v)[k]);
        hi[k] = std::max(hi[k], m.point(v)[k]);
      }
    double best = 1e300;
    std::uint32_t root = 0;
    for (V v : m.vertices()) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += std::pow(m.point(v)[k] - (lo[k] + hi[k]) / 2, 2);
      if (d < best) {
        best = d;
        root = static_cast<std::uint32_t>(v.idx());
      }
    }
    roots.push_back(root);
  }
  return roots;
}

// Tree-cotree: the cut is what neither the shortest-path tree T nor a
// maximum spanning tree of the dual uses (before pruning).
std::vector<char> tree_cotree_cut(const SurfaceMesh& m, const ShortestPaths& sp) {
  const std::size_t nv = m.number_of_vertices();
  std::vector<char> in_tree(m.number_of_edges(), 0);
  for (std::size_t v = 0; v < nv; ++v)
    if (sp.parent[v] != kNone) in_tree[m.edge(H(sp.parent[v])).idx()] = 1;
  // Maximum spanning tree of the dual: edges inside the surface, not in T,
  // by decreasing d(u) + |uv| + d(v); then T's inner edges where needed.
  std::vector<std::pair<double, std::uint32_t>> order;
  for (E e : m.edges()) {
    if (m.is_border(e) || in_tree[e.idx()]) continue;
    double w = sp.dist[m.vertex(e, 0).idx()] + length_of(m, e) + sp.dist[m.vertex(e, 1).idx()];
    order.emplace_back(w, static_cast<std::uint32_t>(e.idx()));
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (E e : m.edges())
    if (!m.is_border(e) && in_tree[e.idx()]) order.emplace_back(-1.0, static_cast<std::uint32_t>(e.idx()));
  UnionFind dual(m.number_of_faces());
  std::vector<char> in_cut(m.number_of_edges(), 1);
  for (const auto& [w, ei] : order) {
    E e(ei);
    if (dual.unite(static_cast<std::uint32_t>(m.face(m.halfedge(e, 0)).idx()),
                  static_cast<std::uint32_t>(m.face(m.halfedge(e, 1)).idx())))
      in_cut[ei] = 0;
  }
  return in_cut;
}

// Closed genus 0: slit along the shortest path between two far vertices.
void slit_sphere(const SurfaceMesh& m, std::vector<char>& in_cut) {
  std::uint32_t a = farthest(dijkstra(m, {0}));
  ShortestPaths from_a = dijkstra(m, {a});
  std::uint32_t b = farthest(from_a);
  std::size_t n = mark_path(m, from_a, b, in_cut);
  if (n < 2) {
    // a and b adjacent (a tiny mesh): go on from b to a third vertex.
    for (H h : CGAL::halfedges_around_source(V(b), m))
      if (m.target(h) != V(a)) {
        in_cut[m.edge(h).idx()] = 1;
        break;
      }
  }
}

}  // namespace

CutGraph short_loops_cut(const ConnectedMesh& mesh) {
  const SurfaceMesh& m = mesh.mesh();
  const ShortestPaths sp = dijkstra(m, tree_roots(m));
  std::vector<char> in_cut = tree_cotree_cut(m, sp);
  prune_dangling(m, in_cut);
  std::size_t cut_edges = 0;
  for (E e : m.edges()) cut_edges += in_cut[e.idx()];
  const bool slit = cut_edges == 0;
  if (slit) slit_sphere(m, in_cut);
  CutGraph out = cut_from_edges(mesh, std::move(in_cut), CutMethod::ShortLoops);
  out.genus_zero_slit = slit;
  if (out.walk.size() < 4) {
    // A boundary of 3 disc vertices: slit one more edge from it inward.
    H h(out.walk[0]);
    V v = m.target(h);
    for (H g : CGAL::halfedges_around_source(v, m))
      if (!out.in_cut[m.edge(g).idx()]) {
        CutGraph more = extend_cut(mesh, out, static_cast<std::uint32_t>(m.target(g).idx()));
        more.augmented_paths = 0;
        more.genus_zero_slit = slit;
        return more;
      }
    throw Unsupported(mesh.source() + ": short_loops_cut: the surface is a single triangle, with no edge to slit for "
                                      "the fourth boundary vertex that every disc needs (one per corner of the square; "
                                      "the circle placement uses the same cut)",
                      Location{mesh.source()});
  }
  return out;
}

namespace {
std::vector<char> vertices_on(const SurfaceMesh& m, const CutGraph& cut) {
  std::vector<char> on(m.number_of_vertices(), 0);
  for (E e : m.edges())
    if (cut.in_cut[e.idx()])
      for (int k = 0; k < 2; ++k) on[m.vertex(e, k).idx()] = 1;
  return on;
}
}  // namespace

PathsToCut paths_to_cut(const ConnectedMesh& mesh, const CutGraph& cut) {
  const SurfaceMesh& m = mesh.mesh();
  const std::vector<char> on = vertices_on(m, cut);
  std::vector<std::uint32_t> sources;
  for (std::uint32_t v = 0; v < on.size(); ++v)
    if (on[v]) sources.push_back(v);
  ShortestPaths sp = dijkstra(m, sources);
  return PathsToCut{std::move(sp.dist), std::move(sp.parent)};
}

CutGraph extend_cut(const ConnectedMesh& mesh, const CutGraph& cut, std::uint32_t from, const PathsToCut* paths) {
  const SurfaceMesh& m = mesh.mesh();
  const std::vector<char> on_cut = vertices_on(m, cut);
  if (from >= on_cut.size() || on_cut[from])
    throw InternalError("extend_cut: vertex " + std::to_string(from) + " is not off the cut");
  PathsToCut searched;
  if (!paths) {
    searched = paths_to_cut(mesh, cut);
    paths = &searched;
  }
  if (paths->toward.size() != on_cut.size()) throw InternalError("extend_cut: the paths are of another mesh");
  const std::vector<std::uint32_t>& step = paths->toward;
  std::vector<char> in_cut = cut.in_cut;
  for (std::uint32_t v = from, edges = 0; !on_cut[v]; ++edges) {
    if (step[v] == kNone || edges >= on_cut.size())
      throw InternalError("extend_cut: the path from vertex " + std::to_string(from) + " does not reach the cut");
    H h(step[v]);
    in_cut[m.edge(h).idx()] = 1;
    v = static_cast<std::uint32_t>(m.source(h).idx());
  }
  CutGraph out = cut_from_edges(mesh, std::move(in_cut), cut.method);
  out.genus_zero_slit = cut.genus_zero_slit;
  out.tree_cotree = cut.tree_cotree;
  out.face_growing = cut.face_growing;
  out.loops_from_face_growing = cut.loops_from_face_growing;
  out.augmented_paths = cut.augmented_paths + 1;
  return out;
}

}  // namespace cutfold
