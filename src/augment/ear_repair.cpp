// Junction ears moved along the cut (ear_repair.hpp).
#include "cutfold/augment/ear_repair.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>

#include "cutfold/boundary/corners.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {

using V = SurfaceMesh::Vertex_index;
using E = SurfaceMesh::Edge_index;
using H = SurfaceMesh::Halfedge_index;

// What a cut's disc needs: the fewest corners, and its ears as (apex, one
// chord end, the other) mesh vertices.
struct Needs {
  std::size_t corners = 0;
  std::vector<std::array<std::uint32_t, 3>> ears;
  // The corners the placement would take (corners_avoiding_chords), by how
  // unequal they make the square's sides: the longest side's boundary
  // length over a quarter of the perimeter (1: the quarter points; the
  // sides are then stretched alike). Infinite when four corners do not do.
  double imbalance = HUGE_VAL;
};

Needs needs_of(const ConnectedMesh& mesh, const CutGraph& cut) {
  const Disc disc = open_along_cut(mesh, cut);
  const auto& d = disc.data();
  const std::size_t n = d.boundary.size();
  const auto chords = boundary_chords(disc);
  Needs out;
  out.corners = corners_needed(n, chords).count;
  auto vertex_at = [&](std::size_t p) { return d.surface_vertex[d.boundary[p % n]]; };
  for (const auto& [i, j] : chords) {
    if (j - i == 2) out.ears.push_back({vertex_at(i + 1), vertex_at(i), vertex_at(j)});
    else if (n - (j - i) == 2) out.ears.push_back({vertex_at(j + 1), vertex_at(j), vertex_at(i)});
  }
  if (const auto corners = corners_avoiding_chords(disc, chords)) {
    std::vector<double> along(n + 1, 0);  // boundary length from position 0
    for (std::size_t p = 0; p < n; ++p) {
      const auto& a = d.points[d.surface_vertex[d.boundary[p]]];
      const auto& b = d.points[d.surface_vertex[d.boundary[(p + 1) % n]]];
      along[p + 1] = along[p] + std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                          (a[2] - b[2]) * (a[2] - b[2]));
    }
    double longest = 0;
    for (int k = 0; k < 4; ++k) {
      const std::size_t from = (*corners)[k], to = (*corners)[(k + 1) % 4];
      longest = std::max(longest, to > from ? along[to] - along[from] : along[n] - along[from] + along[to]);
    }
    out.imbalance = along[n] > 0 ? longest / (along[n] / 4) : 1;
  }
  return out;
}

double length(const SurfaceMesh& m, V a, V b) {
  const auto& p = m.point(a);
  const auto& q = m.point(b);
  return std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q)));
}

class Repairer {
 public:
  Repairer(const ConnectedMesh& mesh, int tail) : m_(mesh.mesh()), tail_(tail) {}

  // The cut edges at v (surface boundary edges included).
  int cut_degree(const std::vector<char>& in_cut, V v) const {
    int k = 0;
    for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) k += in_cut[m_.edge(h).idx()];
    return k;
  }
  bool on_surface_boundary(V v) const { return m_.is_border(v, false); }

  // Candidate cuts for the ear at apex b with chord ends a, c: the edge
  // b-x (x = a or c) and the branch beyond it through vertices of cut
  // degree 2 (at most tail_ edges) taken out, the branch's new end joined
  // to a cut vertex near b (not b) by the shortest path off the cut.
  std::vector<std::vector<char>> candidates(const std::vector<char>& in_cut, std::uint32_t apex, std::uint32_t a,
                                            std::uint32_t c) const {
    std::vector<std::vector<char>> out;
    const V b(apex);
    for (std::uint32_t x0 : {a, c}) {
      const H h0 = m_.halfedge(b, V(x0));
      if (h0 == SurfaceMesh::null_halfedge()) continue;
      const E e0 = m_.edge(h0);
      if (!in_cut[e0.idx()] || m_.is_border(e0)) continue;
      for (int k = 1; k <= tail_; ++k) {
        std::vector<char> cut = in_cut;
        // Walk the branch from b through x0: remove k edges.
        V prev = b, cur(x0);
        cut[e0.idx()] = 0;
        bool ok = true;
        for (int s = 1; s < k && ok; ++s) {
          if (cut_degree(in_cut, cur) != 2 || on_surface_boundary(cur)) ok = false;
          V next;
          for (H h : CGAL::halfedges_around_target(m_.halfedge(cur), m_)) {
            const V w = m_.source(h);
            if (w != prev && in_cut[m_.edge(h).idx()]) next = w;
          }
          if (!ok || next == SurfaceMesh::null_vertex()) break;
          cut[m_.edge(m_.halfedge(cur, next)).idx()] = 0;  // an edge: next is cur's neighbour
          prev = cur;
          cur = next;
        }
        if (!ok) break;
        for (auto& j : rejoin(cut, cur, b)) out.push_back(std::move(j));
      }
    }
    return out;
  }

 private:
  // From `end` (on the branch, now its loose end), the shortest paths
  // through vertices off `cut` to each cut vertex within three rings of b
  // but b: one candidate per target reached.
  std::vector<std::vector<char>> rejoin(const std::vector<char>& cut, V end, V b) const {
    std::vector<char> on_cut(m_.number_of_vertices(), 0);
    for (E e : m_.edges())
      if (cut[e.idx()]) on_cut[m_.vertex(e, 0).idx()] = on_cut[m_.vertex(e, 1).idx()] = 1;
    // Targets: cut vertices within three rings of b.
    std::vector<int> ring(m_.number_of_vertices(), -1);
    std::vector<V> near{b};
    ring[b.idx()] = 0;
    for (std::size_t i = 0; i < near.size(); ++i)
      if (ring[near[i].idx()] < 3)
        for (V w : CGAL::vertices_around_target(m_.halfedge(near[i]), m_))
          if (ring[w.idx()] < 0) ring[w.idx()] = ring[near[i].idx()] + 1, near.push_back(w);
    // Dijkstra from `end` through off-cut vertices within four rings of b.
    std::vector<double> dist(m_.number_of_vertices(), HUGE_VAL);
    std::vector<V> from(m_.number_of_vertices());
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    dist[end.idx()] = 0;
    q.push({0, end.idx()});
    std::vector<V> reached;
    while (!q.empty()) {
      auto [dv, vi] = q.top();
      q.pop();
      const V v(vi);
      if (dv > dist[vi]) continue;
      if (v != end && on_cut[vi]) {
        if (v != b && ring[vi] >= 0) reached.push_back(v);
        continue;  // paths end at the first cut vertex
      }
      for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) {
        const V w = m_.source(h);
        if (cut[m_.edge(h).idx()]) continue;
        if (ring[w.idx()] < 0 && !on_cut[w.idx()]) continue;  // stay near the junction
        const double nd = dv + length(m_, v, w);
        if (nd < dist[w.idx()]) dist[w.idx()] = nd, from[w.idx()] = v, q.push({nd, w.idx()});
      }
    }
    std::vector<std::vector<char>> out;
    for (V t : reached) {
      std::vector<char> c = cut;
      for (V v = t; v != end; v = from[v.idx()]) c[m_.edge(m_.halfedge(from[v.idx()], v)).idx()] = 1;
      out.push_back(std::move(c));
    }
    return out;
  }

  const SurfaceMesh& m_;
  int tail_;
};

}  // namespace

CutGraph repair_junction_ears(const ConnectedMesh& mesh, const CutGraph& cut, EarRepair* report, int tail,
                              int budget, double max_imbalance) {
  EarRepair r;
  Needs now = needs_of(mesh, cut);
  r.corners_before = r.corners_after = now.corners;
  if (now.corners <= 4 || now.corners > 6) {
    if (report) *report = r;
    return cut;
  }
  const Repairer repairer(mesh, tail);
  CutGraph current = cut;
  bool improved = true;
  // Better: fewer corners needed while more than four are; then sides
  // nearer equal (each corner the chords no longer pin is one the
  // placement may put nearer its quarter point), by 2% at least.
  auto better = [](const Needs& a, const Needs& b) {
    if (b.corners > 4 || a.corners > 4) return a.corners < b.corners;
    return a.imbalance < b.imbalance * 0.98;
  };
  while (improved && now.imbalance > 1.05 && static_cast<int>(r.tried) < budget) {
    improved = false;
    std::optional<CutGraph> best;
    Needs best_needs = now;
    double best_length = HUGE_VAL;
    for (const auto& ear : now.ears) {
      for (auto& in_cut : repairer.candidates(current.in_cut, ear[0], ear[1], ear[2])) {
        if (static_cast<int>(r.tried) >= budget) break;
        ++r.tried;
        CutGraph c = current;
        Needs n;
        try {
          const CutGraph walked = cut_from_edges(mesh, std::move(in_cut), current.method);
          c.walk = walked.walk;
          c.in_cut = walked.in_cut;
          c.final_cut = walked.final_cut;
          c.surface_boundary = walked.surface_boundary;
          n = needs_of(mesh, c);
        } catch (const Error&) {
          continue;  // the edges do not open the surface into one disc: not a cut
        }
        if (better(n, best_needs) || (best && !better(best_needs, n) && c.final_cut.length < best_length)) {
          best_needs = n;
          best_length = c.final_cut.length;
          best = std::move(c);
        }
      }
      if (best && better(best_needs, now)) break;  // one ear at a time
    }
    if (best && better(best_needs, now)) {
      current = std::move(*best);
      now = std::move(best_needs);
      ++r.moved;
      improved = true;
    }
  }
  r.corners_after = now.corners;
  r.side_imbalance = now.imbalance;
  r.repaired = now.corners <= 4 && r.moved > 0 && now.imbalance <= max_imbalance;
  if (report) *report = r;
  return r.repaired ? current : cut;
}

}  // namespace cutfold
