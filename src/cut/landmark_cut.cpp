// consistent_landmark_trees.
//
// Glossary:
//   Growth      one surface's tree being grown: its nodes and edges, and per
//               mesh vertex where it is on the tree (`at`: a node, or an
//               edge and the position along its path; kOff when off it)
//   ring(x)     the neighbours of mesh vertex x in the mesh's rotation order
//               (the sources of the halfedges into x, as CGAL circulates
//               them: the same sense on every consistently oriented mesh)
//   Join        how a landmark met the tree on A: at a node, in the wedge
//               after one of its edges (in ring order), or in the middle of
//               an edge, from one side; B is grown to meet it the same way
// Invariant: after every join both trees have the same nodes and edges (by
// id), every tree is a simple tree of edge paths, and the edges around
// each node follow each other in ring order the same way on both.
#include "cutfold/cut/landmark_cut.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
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

std::vector<std::uint32_t> ring(const SurfaceMesh& m, std::uint32_t x) {
  std::vector<std::uint32_t> r;
  for (H h : CGAL::halfedges_around_target(V(x), m)) r.push_back(static_cast<std::uint32_t>(m.source(h).idx()));
  return r;
}

// Whether y comes strictly after `first` and strictly before `last` going
// forward (cyclically) round x's ring.
bool between(const std::vector<std::uint32_t>& r, std::uint32_t first, std::uint32_t y, std::uint32_t last) {
  const std::size_t n = r.size();
  std::size_t i = 0;
  while (i < n && r[i] != first) ++i;
  if (i == n) return false;
  for (std::size_t k = 1; k < n; ++k) {
    const std::uint32_t w = r[(i + k) % n];
    if (w == last) return false;
    if (w == y) return true;
  }
  return false;
}

struct OnTree {
  std::uint32_t node = kNone;            // a node's id, or
  std::uint32_t edge = kNone, index = 0; // an edge and the position along its path
  bool on() const { return node != kNone || edge != kNone; }
};

struct Join {
  std::uint32_t id = kNone;          // the landmark's node
  std::vector<std::uint32_t> path;   // from the tree vertex met to the landmark
  bool at_node = true;
  std::uint32_t node = kNone;        // at_node: the node
  std::uint32_t after = kNone;       // at_node: the edge the wedge follows (kNone: the node had none)
  std::uint32_t edge = kNone;        // else: the edge
  bool first_side = true;            // else: the side after path[j-1] in ring(x)
};

class Growth {
 public:
  Growth(const ConnectedMesh& mesh, const std::vector<std::uint32_t>& landmarks) : mesh_(mesh), m_(mesh.mesh()) {
    at_.assign(m_.number_of_vertices(), OnTree{});
    landmark_.assign(m_.number_of_vertices(), 0);
    for (auto v : landmarks) landmark_[v] = 1;
    tree_.node = landmarks;
  }
  LandmarkTree& tree() { return tree_; }

  void start(std::uint32_t node_id) { at_[tree_.node[node_id]].node = node_id; }

  // The edge direction at node vertex x of every edge incident to node n:
  // (neighbour of x along it, edge id).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> directions(std::uint32_t n) const {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> d;
    for (std::uint32_t e = 0; e < tree_.edges.size(); ++e) {
      const TreeEdge& te = tree_.edges[e];
      if (te.from == n) d.emplace_back(te.path[1], e);
      if (te.to == n) d.emplace_back(te.path[te.path.size() - 2], e);
    }
    return d;
  }

  // The wedge of node n holding neighbour y: the edge whose direction
  // precedes y in ring order (kNone if n has no edge).
  std::uint32_t wedge_of(std::uint32_t n, std::uint32_t y) const {
    const auto dirs = directions(n);
    if (dirs.empty()) return kNone;
    const auto r = ring(m_, tree_.node[n]);
    if (dirs.size() == 1) return dirs[0].second;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      // The next direction after dirs[i] in ring order.
      std::uint32_t next = kNone;
      for (std::size_t j = 0; j < dirs.size() && next == kNone; ++j)
        if (j != i) {
          bool nearest = true;
          for (std::size_t k = 0; k < dirs.size(); ++k)
            if (k != i && k != j && between(r, dirs[i].first, dirs[k].first, dirs[j].first)) nearest = false;
          if (nearest) next = dirs[j].first;
        }
      if (between(r, dirs[i].first, y, next)) return dirs[i].second;
    }
    return kNone;
  }

  // Whether arriving at tree vertex x from y meets `want` (any arrival when null).
  bool allowed(std::uint32_t y, std::uint32_t x, const Join* want) const {
    if (!want) return true;
    const OnTree& t = at_[x];
    if (want->at_node) {
      if (t.node != want->node) return false;
      if (want->after == kNone) return true;
      return wedge_of(t.node, y) == want->after;
    }
    if (t.edge != want->edge || t.node != kNone) return false;
    const auto& path = tree_.edges[t.edge].path;
    const bool first = between(ring(m_, x), path[t.index - 1], y, path[t.index + 1]);
    return first == want->first_side;
  }

  // The shortest path joining landmark node `id` to the tree meeting
  // `want` (any, when null), and how it meets the tree; nothing changes
  // until apply(). Throws Unsupported when there is no such path.
  Join find(std::uint32_t id, const Join* want) const {
    Join how;
    if (!search(id, want, how))
      throw Unsupported("consistent_landmark_trees: on " + mesh_.source() + " no edge path from landmark vertex " +
                        std::to_string(mesh_.surface().input_vertex()[tree_.node[id]]) +
                        " reaches the tree of the earlier landmarks " +
                        (want ? "from the side its partner's path took" : "without crossing it"));
    return how;
  }
  bool can(std::uint32_t id, const Join& want) const {
    Join how;
    return search(id, &want, how);
  }
  void apply(const Join& how) {
    std::uint32_t attach = how.node;
    if (!how.at_node) attach = split(how.edge, at_[how.path.front()].index);
    add_edge(attach, how.id, how.path);
  }

  bool search(std::uint32_t id, const Join* want, Join& how) const {
    const std::uint32_t s = tree_.node[id];
    std::vector<double> dist(m_.number_of_vertices(), std::numeric_limits<double>::infinity());
    std::vector<std::uint32_t> prev(m_.number_of_vertices(), kNone);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    dist[s] = 0;
    q.emplace(0.0, s);
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_y = kNone, best_x = kNone;
    while (!q.empty()) {
      const auto [d, v] = q.top();
      q.pop();
      if (d > dist[v]) continue;
      if (d >= best) break;
      for (H h : CGAL::halfedges_around_source(V(v), m_)) {
        const auto w = static_cast<std::uint32_t>(m_.target(h).idx());
        const double nd = d + distance3(m_, v, w);
        if (at_[w].on()) {
          if (nd < best && allowed(v, w, want)) best = nd, best_y = v, best_x = w;
          continue;
        }
        if (landmark_[w] || w == s) continue;
        if (nd < dist[w]) {
          dist[w] = nd;
          prev[w] = v;
          q.emplace(nd, w);
        }
      }
    }
    if (best_x == kNone) return false;
    // The path from the tree to the landmark: x, y, ..., s.
    how = Join{};
    how.id = id;
    how.path = {best_x};
    for (std::uint32_t v = best_y; v != kNone; v = prev[v]) how.path.push_back(v);
    const OnTree t = at_[best_x];
    if (t.node != kNone) {
      how.at_node = true;
      how.node = t.node;
      how.after = wedge_of(t.node, best_y);
    } else {
      how.at_node = false;
      how.edge = t.edge;
      const auto& ep = tree_.edges[t.edge].path;
      how.first_side = between(ring(m_, best_x), ep[t.index - 1], best_y, ep[t.index + 1]);
    }
    return true;
  }

  void finish() {
    std::vector<char> in_cut(m_.number_of_edges(), 0);
    for (const TreeEdge& e : tree_.edges)
      for (std::size_t k = 0; k + 1 < e.path.size(); ++k) {
        const auto h = m_.halfedge(V(e.path[k]), V(e.path[k + 1]));
        in_cut[m_.edge(h).idx()] = 1;
      }
    tree_.cut = cut_from_edges(mesh_, std::move(in_cut), CutMethod::ShortLoops);
  }

 private:
  // Splits edge e at path position j into a new branch node: e keeps the
  // first part, a new edge the rest. Returns the node's id.
  std::uint32_t split(std::uint32_t e, std::uint32_t j) {
    const std::uint32_t n = static_cast<std::uint32_t>(tree_.node.size());
    TreeEdge rest;
    rest.from = n;
    rest.to = tree_.edges[e].to;
    rest.path.assign(tree_.edges[e].path.begin() + j, tree_.edges[e].path.end());
    tree_.edges[e].path.resize(j + 1);
    tree_.edges[e].to = n;
    tree_.node.push_back(tree_.edges[e].path.back());
    tree_.edges[e].length = length_of(tree_.edges[e].path);
    rest.length = length_of(rest.path);
    const auto id = static_cast<std::uint32_t>(tree_.edges.size());
    tree_.edges.push_back(std::move(rest));
    index_edge(e);
    index_edge(id);
    at_[tree_.node[n]] = OnTree{n, kNone, 0};
    return n;
  }
  void add_edge(std::uint32_t from, std::uint32_t to, std::vector<std::uint32_t> path) {
    path.front() = tree_.node[from];
    TreeEdge e;
    e.from = from;
    e.to = to;
    e.length = length_of(path);
    e.path = std::move(path);
    const auto id = static_cast<std::uint32_t>(tree_.edges.size());
    tree_.edges.push_back(std::move(e));
    index_edge(id);
    at_[tree_.node[to]] = OnTree{to, kNone, 0};
  }
  void index_edge(std::uint32_t e) {
    const auto& p = tree_.edges[e].path;
    for (std::uint32_t k = 1; k + 1 < p.size(); ++k) at_[p[k]] = OnTree{kNone, e, k};
  }
  double length_of(const std::vector<std::uint32_t>& p) const {
    double l = 0;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) l += distance3(m_, p[k], p[k + 1]);
    return l;
  }

  const ConnectedMesh& mesh_;
  const SurfaceMesh& m_;
  std::vector<OnTree> at_;
  std::vector<char> landmark_;
  LandmarkTree tree_;
};

void require_sphere(const ConnectedMesh& mesh) {
  const SurfaceMesh& m = mesh.mesh();
  const auto chi = static_cast<std::int64_t>(m.number_of_vertices()) - static_cast<std::int64_t>(m.number_of_edges()) +
                   static_cast<std::int64_t>(m.number_of_faces());
  if (!mesh.closed() || chi != 2)
    throw Unsupported("consistent_landmark_trees: " + mesh.source() + " is not a closed surface of genus 0 (" +
                      (mesh.closed() ? "Euler characteristic " + std::to_string(chi) : std::string("it has boundary")) +
                      "): a tree of paths does not open it into a disc");
}

double diagonal(const SurfaceMesh& m) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (auto v : m.vertices())
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], m.point(v)[k]), hi[k] = std::max(hi[k], m.point(v)[k]);
  const double d = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  return d > 0 ? d : 1.0;
}

}  // namespace

LandmarkTrees consistent_landmark_trees(const ConnectedMesh& a, const ConnectedMesh& b,
                                        const std::vector<std::array<std::uint32_t, 2>>& pairs) {
  require_sphere(a);
  require_sphere(b);
  const std::size_t n = pairs.size();
  if (n < 2)
    throw Unsupported("consistent_landmark_trees: " + std::to_string(n) + " landmarks; a tree needs at least 2");
  std::vector<std::uint32_t> la, lb;
  for (const auto& p : pairs) {
    for (int s = 0; s < 2; ++s) {
      const ConnectedMesh& m = s == 0 ? a : b;
      auto& l = s == 0 ? la : lb;
      if (p[s] >= m.mesh().number_of_vertices()) throw InternalError("consistent_landmark_trees: a landmark is not a vertex");
      if (std::find(l.begin(), l.end(), p[s]) != l.end())
        throw Unsupported("consistent_landmark_trees: vertex " + std::to_string(m.surface().input_vertex()[p[s]]) +
                          " of " + m.source() + " is given twice");
      l.push_back(p[s]);
    }
  }
  // The join order: the first landmark, then each time the one nearest the
  // tree's landmarks.
  const double da = diagonal(a.mesh()), db = diagonal(b.mesh());
  auto gap = [&](std::size_t i, std::size_t j) {
    return (distance3(a.mesh(), la[i], la[j]) / da + distance3(b.mesh(), lb[i], lb[j]) / db) / 2;
  };
  LandmarkTrees out;
  out.order.push_back(0);
  std::vector<double> near(n, std::numeric_limits<double>::infinity());
  std::vector<char> joined(n, 0);
  joined[0] = 1;
  for (std::size_t j = 0; j < n; ++j) near[j] = gap(0, j);
  while (out.order.size() < n) {
    std::size_t next = n;
    for (std::size_t j = 0; j < n; ++j)
      if (!joined[j] && (next == n || near[j] < near[next])) next = j;
    joined[next] = 1;
    out.order.push_back(next);
    for (std::size_t j = 0; j < n; ++j) near[j] = std::min(near[j], gap(next, j));
  }
  Growth ga(a, la), gb(b, lb);
  ga.start(static_cast<std::uint32_t>(out.order[0]));
  gb.start(static_cast<std::uint32_t>(out.order[0]));
  for (std::size_t k = 1; k < n; ++k) {
    const auto id = static_cast<std::uint32_t>(out.order[k]);
    // A leads and B follows; where B cannot follow, B leads and A follows
    // (a join changes nothing until its path is found).
    const Join lead_b = gb.find(id, nullptr);
    const Join lead_a = ga.find(id, nullptr);
    if (gb.can(id, lead_a)) {
      ga.apply(lead_a);
      gb.apply(gb.find(id, &lead_a));
    } else if (ga.can(id, lead_b)) {
      gb.apply(lead_b);
      ga.apply(ga.find(id, &lead_b));
    } else {
      gb.find(id, &lead_a);  // throws, naming the landmark
    }
  }
  ga.finish();
  gb.finish();
  out.a = std::move(ga.tree());
  out.b = std::move(gb.tree());
  return out;
}

}  // namespace cutfold
