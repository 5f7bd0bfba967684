// tick_uv, tree_walk, place_along_tree.
//
// Glossary:
//   step_of   per mesh edge of the tree (keyed by its two vertices): its
//             tree edge and the position of its lower end along that path
//   traversal one run of the walk along one tree edge, from a node to the
//             next: (edge, forward)
//   offset    per tree edge and path position: ticks from the edge's `from`
//             node, strictly increasing, 0 at `from` and the edge's length
//             at `to`; a copy on the backward walk sits at length - offset
#include "cutfold/boundary/tree_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

struct StepOf {
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> map;  // key -> (edge, lower position)
  static std::uint64_t key(std::uint32_t u, std::uint32_t w) {
    return (static_cast<std::uint64_t>(std::min(u, w)) << 32) | std::max(u, w);
  }
  explicit StepOf(const LandmarkTree& t) {
    for (std::uint32_t e = 0; e < t.edges.size(); ++e)
      for (std::uint32_t j = 0; j + 1 < t.edges[e].path.size(); ++j) map[key(t.edges[e].path[j], t.edges[e].path[j + 1])] = {e, j};
  }
};

struct Traversal {
  std::uint32_t edge = 0;
  bool forward = true;
  bool operator==(const Traversal& o) const { return edge == o.edge && forward == o.forward; }
};

// A cyclic walk of mesh vertices, from the start leaf's one occurrence, as
// traversals; `at` gets, per step, (edge, lower position, forward).
std::vector<Traversal> traversals(const std::vector<std::uint32_t>& W, const LandmarkTree& t, std::uint32_t leaf,
                                  std::size_t& i0, std::vector<std::array<std::uint32_t, 3>>* at = nullptr) {
  const StepOf steps(t);
  const std::size_t L = W.size();
  i0 = L;
  for (std::size_t i = 0; i < L; ++i)
    if (W[i] == t.node[leaf]) {
      if (i0 != L) throw InternalError("tree_walk: the start leaf occurs twice on the walk");
      i0 = i;
    }
  if (i0 == L) throw InternalError("tree_walk: the start leaf is not on the walk");
  std::vector<Traversal> out;
  for (std::size_t k = 0; k < L; ++k) {
    const std::uint32_t u = W[(i0 + k) % L], w = W[(i0 + k + 1) % L];
    const auto it = steps.map.find(StepOf::key(u, w));
    if (it == steps.map.end()) throw InternalError("tree_walk: the walk leaves the tree");
    const auto [e, j] = it->second;
    const bool forward = t.edges[e].path[j] == u;
    if (at) at->push_back({e, j, forward ? 1u : 0u});
    // A traversal starts where a step leaves a node (a path's end).
    const std::size_t from_pos = forward ? j : j + 1;
    if (from_pos == 0 || from_pos + 1 == t.edges[e].path.size()) out.push_back({e, forward});
  }
  return out;
}

std::vector<std::uint32_t> walk_vertices(const ConnectedMesh& mesh, const LandmarkTree& t) {
  const SurfaceMesh& m = mesh.mesh();
  std::vector<std::uint32_t> W;
  for (auto h : t.cut.walk) W.push_back(static_cast<std::uint32_t>(m.source(SurfaceMesh::Halfedge_index(h)).idx()));
  return W;
}

}  // namespace

std::array<double, 2> tick_uv(std::int64_t t) {
  const double S = static_cast<double>(kSideTicks);
  if (t <= kSideTicks) return {static_cast<double>(t) / S, 0.0};
  if (t <= 2 * kSideTicks) return {1.0, static_cast<double>(t - kSideTicks) / S};
  if (t <= 3 * kSideTicks) return {static_cast<double>(3 * kSideTicks - t) / S, 1.0};
  return {0.0, static_cast<double>(4 * kSideTicks - t) / S};
}

namespace {

// Whether pins at the sorted offsets fit a path of n edges and len ticks:
// the greedy choice of the first vertex that leaves a tick per edge to the
// previous pin and to the end.
bool pins_fit(std::size_t n, std::int64_t len, const std::vector<std::int64_t>& offsets) {
  std::size_t last_j = 0;
  std::int64_t last_o = 0;
  for (const std::int64_t o : offsets) {
    std::size_t j = last_j + 1;
    while (j < n && !(static_cast<std::int64_t>(j - last_j) <= o - last_o && static_cast<std::int64_t>(n - j) <= len - o)) ++j;
    if (j >= n) return false;
    last_j = j;
    last_o = o;
  }
  return true;
}

// The leaf landmarks and branch nodes of degree 1, in id order.
std::vector<std::uint32_t> leaves(const LandmarkTree& t) {
  std::vector<int> degree(t.node.size(), 0);
  for (const auto& e : t.edges) ++degree[e.from], ++degree[e.to];
  std::vector<std::uint32_t> out;
  for (std::uint32_t n = 0; n < degree.size(); ++n)
    if (degree[n] == 1) out.push_back(n);
  return out;
}

TreeWalk walk_from(const ConnectedMesh& a, const LandmarkTree& ta, const ConnectedMesh& b, const LandmarkTree& tb,
                   std::uint32_t leaf, const std::vector<double>& weight, const std::vector<std::int64_t>& minimum) {
  TreeWalk w;
  w.start_node = leaf;
  std::size_t ia = 0, ib = 0;
  const std::vector<Traversal> sa = traversals(walk_vertices(a, ta), ta, leaf, ia);
  const std::vector<Traversal> sb = traversals(walk_vertices(b, tb), tb, leaf, ib);
  if (!(sa == sb)) throw InternalError("tree_walk: the walks round the two trees differ");
  const std::size_t E = ta.edges.size();
  if (sa.size() != 2 * E) throw InternalError("tree_walk: the walk does not run along every edge twice");
  std::vector<std::int64_t> length(E);
  const std::int64_t total = 2 * kSideTicks;
  std::int64_t sum = 0;
  for (std::size_t e = 0; e < E; ++e) {
    length[e] = std::max(minimum[e], static_cast<std::int64_t>(std::floor(static_cast<double>(total) * weight[e])));
    sum += length[e];
  }
  while (sum > total) {
    std::size_t k = 0;
    for (std::size_t e = 1; e < E; ++e)
      if (length[e] - minimum[e] > length[k] - minimum[k]) k = e;
    const std::int64_t take = std::min(sum - total, length[k] - minimum[k]);
    if (take <= 0) throw Unsupported("tree_walk: the trees' paths have more edges than the square's boundary has ticks");
    length[k] -= take;
    sum -= take;
  }
  if (sum < total) length[static_cast<std::size_t>(std::max_element(length.begin(), length.end()) - length.begin())] += total - sum;
  // Where a corner falls on an edge it cannot be pinned to, that edge
  // shrinks to its least length, the longest edge with vertices to pin on
  // both surfaces taking the ticks; at most once per edge.
  std::vector<char> shrunk(E, 0);
  for (std::size_t attempt = 0; attempt <= E; ++attempt) {
    w.seams.assign(E, SeamInterval{});
    w.pins.clear();
    std::int64_t at = 0;
    std::vector<std::int64_t> start(sa.size());
    for (std::size_t k = 0; k < sa.size(); ++k) {
      const auto e = sa[k].edge;
      start[k] = at;
      (sa[k].forward ? w.seams[e].forward : w.seams[e].backward) = at;
      w.seams[e].length = length[e];
      at += length[e];
    }
    for (std::int64_t T : {kSideTicks, 2 * kSideTicks, 3 * kSideTicks})
      for (std::size_t k = 0; k < sa.size(); ++k) {
        const auto e = sa[k].edge;
        if (start[k] < T && T < start[k] + length[e])
          w.pins.push_back({e, sa[k].forward ? T - start[k] : length[e] - (T - start[k])});
      }
    std::uint32_t bad = UINT32_MAX;
    for (std::uint32_t e = 0; e < E && bad == UINT32_MAX; ++e) {
      std::vector<std::int64_t> offsets;
      for (const auto& p : w.pins)
        if (p.edge == e) offsets.push_back(p.offset);
      std::sort(offsets.begin(), offsets.end());
      offsets.erase(std::unique(offsets.begin(), offsets.end()), offsets.end());  // a pin serves both walks of its edge
      if (!offsets.empty() && !(pins_fit(ta.edges[e].path.size() - 1, length[e], offsets) &&
                                pins_fit(tb.edges[e].path.size() - 1, length[e], offsets)))
        bad = e;
    }
    if (bad == UINT32_MAX) {
      w.feasible = true;
      return w;
    }
    if (shrunk[bad] || length[bad] == minimum[bad]) return w;
    std::size_t to = E;
    for (std::size_t e = 0; e < E; ++e)
      if (e != bad && ta.edges[e].path.size() >= 3 && tb.edges[e].path.size() >= 3 && (to == E || length[e] > length[to]))
        to = e;
    if (to == E) return w;
    length[to] += length[bad] - minimum[bad];
    length[bad] = minimum[bad];
    shrunk[bad] = 1;
  }
  return w;
}

}  // namespace

std::int64_t uv_tick(const std::array<double, 2>& uv) {
  const double S = static_cast<double>(kSideTicks);
  if (uv[1] == 0) return static_cast<std::int64_t>(uv[0] * S);
  if (uv[0] == 1) return kSideTicks + static_cast<std::int64_t>(uv[1] * S);
  if (uv[1] == 1) return 3 * kSideTicks - static_cast<std::int64_t>(uv[0] * S);
  return (4 * kSideTicks - static_cast<std::int64_t>(uv[1] * S)) % (4 * kSideTicks);
}

std::vector<std::int64_t> glued_ticks(const std::vector<SeamInterval>& seams, std::int64_t t) {
  std::vector<std::int64_t> out;
  const std::int64_t P = 4 * kSideTicks;
  for (const SeamInterval& s : seams)
    for (int side = 0; side < 2; ++side) {
      const std::int64_t from = side == 0 ? s.forward : s.backward, to = side == 0 ? s.backward : s.forward;
      std::int64_t x = t - from;
      if (x < 0 && t == 0) x = P - from;
      if (x < 0 || x > s.length) continue;
      out.push_back((to + s.length - x) % P);
    }
  return out;
}

TreeWalk tree_walk(const ConnectedMesh& a, const LandmarkTree& ta, const ConnectedMesh& b, const LandmarkTree& tb) {
  if (ta.edges.size() != tb.edges.size() || ta.node.size() != tb.node.size())
    throw InternalError("tree_walk: the trees differ in size");
  const std::size_t E = ta.edges.size();
  // Ticks per edge (4S over the walk, each edge walked twice): by the mean
  // of the edge's shares of A's and of B's tree length.
  double la = 0, lb = 0;
  for (std::size_t e = 0; e < E; ++e) la += ta.edges[e].length, lb += tb.edges[e].length;
  std::vector<double> weight(E);
  std::vector<std::int64_t> minimum(E);
  for (std::size_t e = 0; e < E; ++e) {
    weight[e] = ((la > 0 ? ta.edges[e].length / la : 1.0 / static_cast<double>(E)) +
                 (lb > 0 ? tb.edges[e].length / lb : 1.0 / static_cast<double>(E))) / 2;
    minimum[e] = static_cast<std::int64_t>(std::max(ta.edges[e].path.size(), tb.edges[e].path.size())) + 1;
  }
  // Each start leaf and each blend of the weights towards the edges'
  // shares of mesh edges, in turn, until every corner falls on a node or
  // on an edge that has vertices to pin on both surfaces.
  std::vector<double> by_edges(E);
  double edges_total = 0;
  for (std::size_t e = 0; e < E; ++e)
    by_edges[e] = static_cast<double>(ta.edges[e].path.size() + tb.edges[e].path.size() - 2), edges_total += by_edges[e];
  for (std::uint32_t leaf : leaves(ta))
    for (double blend : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      std::vector<double> w(E);
      for (std::size_t e = 0; e < E; ++e) w[e] = (1 - blend) * weight[e] + blend * by_edges[e] / edges_total;
      TreeWalk tried = walk_from(a, ta, b, tb, leaf, w, minimum);
      if (tried.feasible) return tried;
    }
  // Small trees (a cube's, say) whose edges are single mesh edges: lengths
  // of 1 to 4 units per edge, the units summing to a power of two quarters,
  // such that the corners fall on nodes (no pin needed).
  if (E <= 7)
    for (std::uint32_t leaf : leaves(ta)) {
      std::size_t ia = 0;
      const std::vector<Traversal> walk = traversals(walk_vertices(a, ta), ta, leaf, ia);
      std::vector<std::int64_t> lambda(E, 1);
      for (;;) {
        const std::int64_t total = 2 * std::accumulate(lambda.begin(), lambda.end(), std::int64_t{0});  // walk, in units
        const std::int64_t quarter = total / 4;
        if (total % 4 == 0 && (quarter & (quarter - 1)) == 0 && kSideTicks % quarter == 0) {
          std::int64_t at = 0;
          int hits = 0;
          for (const auto& t : walk) {
            at += lambda[t.edge];
            if (at == quarter || at == 2 * quarter || at == 3 * quarter) ++hits;
          }
          bool long_enough = true;
          for (std::size_t e = 0; e < E; ++e)
            long_enough = long_enough && lambda[e] * (kSideTicks / quarter) >= minimum[e];
          if (hits == 3 && long_enough) {
            std::vector<double> w(E);
            for (std::size_t e = 0; e < E; ++e) w[e] = static_cast<double>(lambda[e]) / static_cast<double>(total / 2);
            TreeWalk tried = walk_from(a, ta, b, tb, leaf, w, minimum);
            if (tried.feasible && tried.pins.empty()) return tried;
          }
        }
        std::size_t k = 0;
        while (k < E && lambda[k] == 4) lambda[k++] = 1;
        if (k == E) break;
        ++lambda[k];
      }
    }
  throw Unsupported("tree_walk: every way round the trees puts a corner of the square on a tree edge with no vertex to "
                    "put there");
}

namespace {
// Tree edge e's vertices' offsets along its seam interval (in ticks): by 3D
// arc length, the edge's ends and its pins (the square's corners on it)
// fixed, each pin taken by the vertex nearest its offset that leaves a tick
// per edge to the previous pin and to the edge's end; then made strictly
// increasing.
std::vector<std::int64_t> edge_offsets(const DiscData& d, const LandmarkTree& tree, const TreeWalk& walk,
                                       std::uint32_t e) {
  std::vector<std::int64_t> off;
  const auto& p = tree.edges[e].path;
  const std::int64_t len = walk.seams[e].length;
  const std::size_t n = p.size() - 1;
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t j = 1; j < p.size(); ++j) {
    const auto &x = d.points[p[j - 1]], &y = d.points[p[j]];
    s[j] = s[j - 1] + std::hypot(y[0] - x[0], y[1] - x[1], y[2] - x[2]);
  }
  off.assign(p.size(), 0);
  std::vector<char> pinned(p.size(), 0);
  pinned[0] = pinned[n] = 1;
  off[n] = len;
  for (std::size_t j = 1; j < n; ++j)
    off[j] = s[n] > 0 ? std::llround(s[j] / s[n] * static_cast<double>(len))
                      : static_cast<std::int64_t>(j) * len / static_cast<std::int64_t>(n);
  // The pins of this edge in order along it; each takes the vertex
  // nearest its offset that leaves a tick per edge to the previous pin
  // and to the edge's end.
  std::vector<std::int64_t> pins;
  for (const auto& pin : walk.pins)
    if (pin.edge == e) pins.push_back(pin.offset);
  std::sort(pins.begin(), pins.end());
  pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
  // Each pin's vertex lies between the leftmost and the rightmost
  // feasible choices (each leaving a tick per edge to its neighbouring
  // pins and to the ends); the one nearest its offset is taken there.
  const std::size_t m = pins.size();
  std::vector<std::size_t> left(m), right(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t lo = i == 0 ? 1 : left[i - 1] + 1;
    std::size_t j = lo;
    while (j < n && static_cast<std::int64_t>(n - j) > len - pins[i]) ++j;
    if (i > 0) j = std::max(j, left[i - 1] + 1);
    left[i] = j;
  }
  for (std::size_t i = m; i-- > 0;) {
    std::size_t j = i + 1 == m ? n - 1 : right[i + 1] - 1;
    while (j > 0 && static_cast<std::int64_t>(j) > pins[i] - (i == 0 ? 0 : 0)) --j;
    right[i] = j;
  }
  std::size_t last_j = 0;
  std::int64_t last_offset = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const std::int64_t o = pins[i];
    std::size_t best = 0;
    for (std::size_t j = std::max(last_j + 1, left[i]); j <= right[i] && j < n; ++j) {
      const bool fits = static_cast<std::int64_t>(j - last_j) <= o - last_offset &&
                        static_cast<std::int64_t>(n - j) <= len - o;
      if (fits && (best == 0 || std::llabs(off[j] - o) < std::llabs(off[best] - o))) best = j;
    }
    if (best == 0) throw InternalError("place_along_tree: no vertex of tree edge " + std::to_string(e) + " can take its corner");
    off[best] = o;
    pinned[best] = 1;
    last_j = best;
    last_offset = o;
  }
  for (std::size_t j = 1; j < n; ++j)
    if (!pinned[j]) off[j] = std::max(off[j], off[j - 1] + 1);
  for (std::size_t j = n - 1; j >= 1; --j)
    if (!pinned[j]) off[j] = std::min(off[j], off[j + 1] - 1);
  for (std::size_t j = 1; j <= n; ++j)
    if (off[j] <= off[j - 1]) throw InternalError("place_along_tree: tree edge " + std::to_string(e) + " has too few ticks");
  return off;
}
}  // namespace

BoundaryPlacement place_along_tree(const Disc& disc, const LandmarkTree& tree, const TreeWalk& walk) {
  const DiscData& d = disc.data();
  const auto& B = disc.boundary();
  const std::size_t L = B.size();
  std::vector<std::uint32_t> W(L);
  for (std::size_t i = 0; i < L; ++i) W[i] = d.surface_vertex[B[i]];
  std::size_t i0 = 0;
  std::vector<std::array<std::uint32_t, 3>> at;
  traversals(W, tree, walk.start_node, i0, &at);
  // Offsets per edge: by 3D arc length, pinned at the corners.
  std::vector<std::vector<std::int64_t>> offset(tree.edges.size());
  for (std::uint32_t e = 0; e < tree.edges.size(); ++e) offset[e] = edge_offsets(d, tree, walk, e);
  BoundaryPlacement p;
  p.shape = BoundaryShape::Square;
  p.uv.resize(L);
  std::size_t corner = 0;
  std::int64_t previous = -1;
  for (std::size_t k = 0; k < L; ++k) {
    const auto [e, j, forward] = at[k];
    const SeamInterval& s = walk.seams[e];
    const std::int64_t t = forward ? s.forward + offset[e][j] : s.backward + (s.length - offset[e][j + 1]);
    if (t <= previous) throw InternalError("place_along_tree: the boundary does not advance round the square");
    previous = t;
    const std::size_t i = (i0 + k) % L;
    p.uv[i] = tick_uv(t);
    if (t % kSideTicks == 0) {
      if (corner == 4) throw InternalError("place_along_tree: more than four corners");
      p.corners[corner++] = i;
    }
  }
  if (corner != 4 || previous >= 4 * kSideTicks) throw InternalError("place_along_tree: the walk does not fill the square's boundary");
  return p;
}

}  // namespace cutfold
